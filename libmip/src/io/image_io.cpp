// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/io/image_io.h"

#include "io/error_text.h"
#include "io/exr_header_check.h"
#include "io/pending_rows.h"

#include "io/exr_reader.h"
#include "io/exr_writer.h"
#include "io/file_magic.h"
#include "io/oiio_backend.h"
#include "io/jpeg_reader.h"
#include "io/png_reader.h"
#include "io/stb_reader.h"
#include "io/png_writer.h"
#include "core/temp_file.h"
#include "io/tiff_image_writer.h"
#include "io/tiff_reader.h"
#include "mip/core/error.h"
#include "mip/core/parallel.h"

#include <Imath/half.h>

#include <cstdio>
#include <fcntl.h>
#include <algorithm>
#include <cmath>
#include <array>
#include <cctype>
#include <sstream>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <optional>
#include <unistd.h>
#include <fstream>
#include <iostream>
#include <system_error>

namespace mip {

namespace {

// Reasons OIIO would report vaguely, said plainly.
void check_readable(const std::string& path)
{
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (ec || !fs::exists(st))
        throw Error(path + ": no such file");
    if (fs::is_directory(st))
        throw Error(path + ": is a directory, not an image");
    std::ifstream probe(path, std::ios::binary);
    if (!probe)
        throw Error(path + ": cannot open for reading (permission denied?)");
    if (fs::file_size(path, ec) == 0 && !ec)
        throw Error(path + ": file is empty");
}

// Points stderr at /dev/null while any instance lives. Concurrent reads (batch
// jobs) share one redirection: the first in saves stderr, the last out restores it.
class SilencedStderr {
public:
    explicit SilencedStderr(bool active) : m_active(active)
    {
        if (!m_active)
            return;
        std::lock_guard lock(mutex());
        if (users()++ > 0)
            return;
        std::fflush(stderr);
        saved() = dup(STDERR_FILENO);
        const int null = open("/dev/null", O_WRONLY);
        if (saved() < 0 || null < 0 || dup2(null, STDERR_FILENO) < 0) {
            if (saved() >= 0)
                close(saved());
            saved() = -1;
        }
        if (null >= 0)
            close(null);
    }
    ~SilencedStderr()
    {
        if (!m_active)
            return;
        std::lock_guard lock(mutex());
        if (--users() > 0 || saved() < 0)
            return;
        std::fflush(stderr);
        dup2(saved(), STDERR_FILENO);
        close(saved());
        saved() = -1;
    }
    SilencedStderr(const SilencedStderr&) = delete;
    SilencedStderr& operator=(const SilencedStderr&) = delete;

private:
    static std::mutex& mutex()
    {
        static std::mutex m;
        return m;
    }
    static int& users()
    {
        static int n = 0;
        return n;
    }
    static int& saved()
    {
        static int fd = -1;
        return fd;
    }
    bool m_active;
};

// Standard input copied to a private temporary file (OIIO recognises the format
// from the content), removed when done.
class StdinCopy {
public:
    StdinCopy() : m_path(detail::private_temp_file(""))
    {
        std::ofstream out(m_path, std::ios::binary);
        std::streamsize bytes = 0;
        char buffer[1 << 16];
        while (std::cin.read(buffer, sizeof buffer) || std::cin.gcount() > 0) {
            out.write(buffer, std::cin.gcount());
            bytes += std::cin.gcount();
        }
        out.close();
        if (!out) {
            const std::string why = std::strerror(errno);
            detail::remove_quietly(m_path);
            throw Error("-: cannot copy standard input to a temporary file in $TMPDIR: " + why);
        }
        if (bytes == 0) {
            detail::remove_quietly(m_path);
            throw Error("-: standard input is empty");
        }
    }
    ~StdinCopy() { detail::remove_quietly(m_path); }
    StdinCopy(const StdinCopy&) = delete;
    StdinCopy& operator=(const StdinCopy&) = delete;
    const std::string& path() const { return m_path; }

private:
    std::string m_path;
};

LoadedImage read_file(const std::string& path, const ReadOptions& options);

// Runs a read; what a codec or OpenImageIO throws besides mip::Error (OIIO
// 2.4's GIF reader throws std::length_error for some files) becomes the one
// line "PATH: ...".
template <class F>
auto one_line_errors(const std::string& path, F&& read)
{
    try {
        return read();
    } catch (const Error&) {
        throw;
    } catch (const std::bad_alloc&) {
        throw Error(path + ": out of memory");
    } catch (const std::exception& e) {
        throw Error(path + ": cannot read as an image: " + detail::first_line(e.what()));
    }
}

}  // namespace

LoadedImage read_image(const std::string& path, const ReadOptions& options)
{
    if (path != "-")
        return read_file(path, options);
    const StdinCopy copy;
    ReadOptions once = options;
    once.background = false;  // the copy goes away on return; errors name "-"
    once.lazy = false;
    try {
        return read_file(copy.path(), once);
    } catch (const Error& e) {
        // Name the input as the user did.
        std::string what = e.what();
        if (what.rfind(copy.path(), 0) == 0)
            what = "-" + what.substr(copy.path().size());
        throw Error(what);
    }
}

namespace {

LoadedImage read_file(const std::string& path, const ReadOptions& options)
{
    check_readable(path);
    const SilencedStderr quiet(options.silence_codec_messages);
    return one_line_errors(path, [&] {
        std::optional<LoadedImage> direct = detail::read_direct(path, options);
        return direct ? std::move(*direct) : detail::oiio_backend().read_image(path, options);
    });
}

}  // namespace

std::optional<LoadedImage> detail::read_direct(const std::string& path, const ReadOptions& options)
{
    switch (sniff_format(path)) {
    case Magic::Tiff: return read_tiff(path, options);
    case Magic::Png: return read_png(path, options);
    case Magic::OpenExr: return read_exr(path, options);
    case Magic::Jpeg: return read_jpeg(path, options);
    case Magic::Bmp: return read_stb(path, StbFormat::Bmp, options);
    case Magic::Psd: return read_stb(path, StbFormat::Psd, options);
    case Magic::Hdr: return read_stb(path, StbFormat::Hdr, options);
    case Magic::Targa: return read_stb(path, StbFormat::Targa, options);
    case Magic::Other: break;
    }
    return std::nullopt;
}

namespace {

struct OutputFormat {
    std::string_view name;  // as given to --format
    std::string_view extensions;
    bool integers;  // stores uint8/uint16
    bool floats;    // stores half/float
    PixelType fallback;  // written when the wanted type cannot be stored
    bool associated;     // the format's alpha convention: premultiplied or straight
    bool one_stream;     // compressed as one serial stream as the rows arrive
};

constexpr std::array<OutputFormat, 5> output_formats{{
    {"png", ".png", true, false, PixelType::UInt16, false, true},
    {"tif", ".tif .tiff .tx", true, true, PixelType::UInt16, true, false},
    {"exr", ".exr", false, true, PixelType::Half, true, false},
    {"jpg", ".jpg .jpeg", true, false, PixelType::UInt8, false, false},
    {"hdr", ".hdr", false, true, PixelType::Float, false, false},
}};

const OutputFormat* find_output_format(const std::string& path, const std::string& format)
{
    std::string ext;
    if (!format.empty()) {
        ext = "." + format;
    } else {
        ext = std::filesystem::path(path).extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    }
    for (const OutputFormat& f : output_formats) {
        if ("." + std::string(f.name) == ext)
            return &f;
        std::istringstream words{std::string(f.extensions)};
        std::string w;
        while (words >> w)
            if (w == ext)
                return &f;
    }
    return nullptr;
}

}  // namespace

std::string output_format_names()
{
    std::string out;
    for (const OutputFormat& f : output_formats)
        out += std::string(out.empty() ? "" : ", ") + std::string(f.name);
    return out;
}

PixelType storable_image_type(const std::string& path, const std::string& format, PixelType wanted)
{
    const OutputFormat* f = find_output_format(path, format);
    if (!f)
        throw UsageError((format.empty() ? path : format) + ": unknown output format (" +
                         output_format_names() + ")");
    const bool integer = info(wanted).is_integer;
    return (integer ? f->integers : f->floats) ? wanted : f->fallback;
}

bool output_alpha_associated(const std::string& path, const std::string& format)
{
    const OutputFormat* f = find_output_format(path, format);
    return f && f->associated;
}

bool output_written_as_one_stream(const std::string& path, const std::string& format)
{
    const OutputFormat* f = find_output_format(path, format);
    return f && f->one_stream;
}

namespace {

// The checks write_image and write_encoded_image share: the format, and that it
// stores the type.
const OutputFormat& checked_output_format(const std::string& path, const ImageWriteOptions& options)
{
    const OutputFormat* f = find_output_format(path, options.format);
    if (path == "-" && options.format.empty())
        throw UsageError("-o -: give the format of standard output with --format (" + output_format_names() + ")");
    if (!f)
        throw UsageError((options.format.empty() ? path : options.format) + ": unknown output format (" +
                         output_format_names() + ")");
    const bool integer = info(options.data_type).is_integer;
    if ((integer && !f->integers) || (!integer && !f->floats))
        throw UsageError(std::string(path == "-" ? "-" : path) + ": " + std::string(f->name) + " cannot store " +
                         std::string(to_string(options.data_type)));
    return *f;
}

}  // namespace

void write_image(const std::string& path, ConstImageView linear, const ColorConfig& colors,
                 const ImageWriteOptions& options)
{
    checked_output_format(path, options);
    ByteBuffer buffer(size_t(linear.width * linear.height * linear.channels) * info(options.data_type).bytes);
    colors.encode(linear, options.alpha_channel, options.colorspace, options.data_type, buffer.data(),
                  options.threads);
    write_encoded_image(path, linear.width, linear.height, linear.channels, buffer.data(), options);
}

void write_encoded_image(const std::string& path, int64_t width, int64_t height, int channels, const void* encoded,
                         const ImageWriteOptions& options)
{
    const OutputFormat& f = checked_output_format(path, options);
    const std::string ext = "." + std::string(f.name);
    const std::string temp = path == "-" ? detail::private_temp_file(ext) : detail::sibling_temp_path(path);
    const std::string shown = path == "-" ? std::string("-") : path;
    const auto* pixels = static_cast<const unsigned char*>(encoded);
    detail::PlainImageSpec spec;
    spec.width = width;
    spec.height = height;
    spec.channels = channels;
    spec.data_type = options.data_type;
    if (options.channel_names.size() == size_t(channels))
        spec.channel_names = options.channel_names;
    spec.alpha_channel = options.alpha_channel;
    spec.alpha_associated = options.alpha_associated;
    spec.colorspace_tag = options.colorspace.tag();
    spec.compression = options.compression;
    spec.extension = ext;
    spec.threads = options.threads;
    spec.rows_ready = options.rows_ready;

    std::optional<std::string> why;
    try {
        if (f.name == "tif")
            why = detail::write_tiff_image(temp, spec, pixels);
        else if (f.name == "exr")
            why = detail::write_exr_image(temp, spec, pixels, options.threads);
        else if (f.name == "png" && options.compression.empty())
            why = detail::write_png_image(temp, spec, pixels);
        if (!why)
            why = spec.ready(height) ? detail::oiio_backend().write_image(temp, spec, pixels)
                                     : std::string("the rows to write never came");
    } catch (const Error&) {
        detail::remove_quietly(temp);
        throw;
    }
    if (!why->empty()) {
        detail::remove_quietly(temp);
        throw Error(shown + ": cannot write: " + *why);
    }
    if (path != "-") {
        detail::commit_temp(temp, path);
        return;
    }
    // Standard output: only a finished file is copied out.
    std::ifstream in(temp, std::ios::binary);
    std::cout << in.rdbuf();
    std::cout.flush();
    in.close();
    detail::remove_quietly(temp);
    if (!std::cout)
        throw Error("-: cannot write to standard output");
}

RowDecoder::RowDecoder(const LoadedImage& image, const ColorConfig& colors, const ColorSpace& space, bool premultiply,
                       bool zero_nonfinite)
    : m_image(image), m_colors(colors), m_space(space), m_premultiply(premultiply), m_zero_nonfinite(zero_nonfinite)
{
}

int64_t RowDecoder::width() const { return m_image.width; }
int64_t RowDecoder::height() const { return m_image.height; }
int RowDecoder::channels() const { return m_image.channels; }

void RowDecoder::decode(int64_t y0, ImageView out, int threads) const
{
    MIP_ASSERT(out.width == m_image.width && out.channels == m_image.channels && out.pixel_stride == out.channels);
    MIP_ASSERT(y0 >= 0 && y0 + out.height <= m_image.height);
    if (m_image.arrival)
        m_image.arrival->wait(y0 + out.height);
    const size_t row_values = size_t(m_image.width) * size_t(m_image.channels);
    const size_t row_bytes = row_values * info(m_image.stored_type).bytes;
    // Row y0 as stored: in the LoadedImage, or read from the file.
    if (m_image.lazy) {
        // This thread's rows; the buffer stays for its next call.
        thread_local ByteBuffer rows;
        if (rows.size() < size_t(out.height) * row_bytes)
            rows.resize(size_t(out.height) * row_bytes);
        m_image.lazy->read(y0, out.height, rows.data());
        decode_stored(rows.data(), out, threads);
    } else if (!m_image.stored.empty()) {
        decode_stored(m_image.stored.data() + size_t(y0) * row_bytes, out, threads);
    } else {
        for (int64_t y = 0; y < out.height; ++y)
            std::copy_n(m_image.pixels.row(y0 + y), row_values, out.row(y));
        m_colors.to_linear(out, m_image.alpha_channel, m_space, m_image.stored_type, threads);
        finish_rows(out, threads);
    }
}

void RowDecoder::decode_stored(const unsigned char* first, ImageView out, int threads) const
{
    MIP_ASSERT(out.width == m_image.width && out.channels == m_image.channels && out.pixel_stride == out.channels);
    MIP_ASSERT(m_image.stored_type != PixelType::Float);
    const int alpha = m_image.alpha_channel;
    const size_t row_values = size_t(m_image.width) * size_t(m_image.channels);
    if (m_image.stored_type == PixelType::Half) {
        const half* in = reinterpret_cast<const half*>(first);
        parallel_for(out.height, threads, [&](int64_t a, int64_t b) {
            for (int64_t y = a; y < b; ++y) {
                const half* r = in + size_t(y) * row_values;
                float* o = out.row(y);
                for (size_t i = 0; i < row_values; ++i)
                    o[i] = float(r[i]);
            }
        });
        m_colors.to_linear(out, alpha, m_space, m_image.stored_type, threads);
    } else {
        m_colors.decode_codes(first, m_image.stored_type == PixelType::UInt8 ? 8 : 16, out, alpha, m_space, threads);
    }
    finish_rows(out, threads);
}

void RowDecoder::finish_rows(ImageView out, int threads) const
{
    const size_t row_values = size_t(m_image.width) * size_t(m_image.channels);
    if (m_zero_nonfinite)
        parallel_for(out.height, threads, [&](int64_t a, int64_t b) {
            for (int64_t y = a; y < b; ++y) {
                float* o = out.row(y);
                for (size_t i = 0; i < row_values; ++i)
                    if (!std::isfinite(o[i]))
                        o[i] = 0.0f;
            }
        });
    if (m_premultiply)
        premultiply(out, m_image.alpha_channel, threads);
}

LoadedImage load_stored(const std::string& path, const ReadOptions& options, bool hash)
{
    ReadOptions read = options;
    read.keep_stored = true;
    LoadedImage file = read_image(path, read);
    if (hash) {
        finish_loading(file);
        file.content = content_digest(file, options.threads);
    }
    return file;
}

Digest content_digest(const LoadedImage& file, int threads)
{
    MIP_ASSERT(!file.arrival && !file.lazy);
    // The content key: the stored values and what they mean (shape, type).
    const void* data = file.stored.empty() ? static_cast<const void*>(file.pixels.data()) : file.stored.data();
    const size_t bytes = file.stored.empty() ? file.pixels.size() * sizeof(float) : file.stored.size();
    return content_digest(file, digest(data, bytes, threads));
}

Digest content_digest(const LoadedImage& file, const Digest& values)
{
    return digest(values.hex() + " " + std::to_string(file.width) + "x" + std::to_string(file.height) + "x" +
                  std::to_string(file.channels) + " " + std::string(to_string(file.stored_type)) +
                  " alpha=" + std::to_string(file.alpha_channel) +
                  (file.alpha_associated ? " associated" : " straight") + " tag=" + file.colorspace_tag);
}

void finish_loading(LoadedImage& file, int threads)
{
    if (file.lazy) {
        const size_t row_bytes = size_t(file.width) * size_t(file.channels) * info(file.stored_type).bytes;
        ByteBuffer rows(row_bytes * size_t(file.height));
        // Each thread a run of rows (a strip across two runs is decoded twice).
        parallel_for(file.height, threads, [&](int64_t y0, int64_t y1) {
            file.lazy->read(y0, y1 - y0, rows.data() + size_t(y0) * row_bytes);
        });
        file.stored = std::move(rows);
        file.lazy.reset();
    }
    if (!file.arrival)
        return;
    file.arrival->wait(file.height);
    file.arrival.reset();
}

ColorSpace choose_colorspace(const LoadedImage& file, const ColorConfig& colors, const std::string& colorspace)
{
    if (!colorspace.empty())
        return colors.resolve(colorspace);
    if (std::optional<ColorSpace> tagged = colors.from_tag(file.colorspace_tag))
        return *tagged;
    // Untagged: integer files are sRGB-encoded, half and float files linear.
    return colors.resolve(info(file.stored_type).is_integer ? "srgb" : "linear");
}

namespace {

// What a LinearImage says of the values decoded from `file`, but the pixels.
LinearImage linear_description(const LoadedImage& file, const ColorSpace& space)
{
    LinearImage out;
    out.space = space;
    out.stored_type = file.stored_type;
    out.alpha_channel = file.alpha_channel;
    out.was_associated = file.alpha_associated;
    out.channel_names = file.channel_names;
    out.content = file.content;
    out.premultiplied = out.alpha_channel >= 0 && space.kind != TransferKind::Raw;
    return out;
}

}  // namespace

LinearImage decode_linear(LoadedImage&& file, const ColorConfig& colors, const ColorSpace& space, int threads)
{
    LinearImage out = linear_description(file, space);
    const RowDecoder decoder(file, colors, space, out.premultiplied && !file.alpha_associated, false);
    out.pixels = Image::uninitialized(file.width, file.height, file.channels);
    decoder.decode(0, out.pixels.view(), threads);
    file = LoadedImage();  // release the stored copy
    return out;
}

namespace {

// A file's description of values in memory, without the values: they stay
// where the caller has them.
LoadedImage described(const PixelsInMemory& pixels)
{
    if (pixels.width <= 0 || pixels.height <= 0 || pixels.channels <= 0 || !pixels.values)
        throw UsageError("an image needs a width, a height and channels");
    if (pixels.alpha_channel >= pixels.channels)
        throw UsageError("alpha channel " + std::to_string(pixels.alpha_channel) + " of an image of " +
                         std::to_string(pixels.channels) + " channels");
    LoadedImage file;
    file.stored_type = pixels.type;
    file.alpha_channel = pixels.alpha_channel;
    file.alpha_associated = pixels.alpha_associated;
    file.width = pixels.width;
    file.height = pixels.height;
    file.channels = pixels.channels;
    return file;
}

}  // namespace

ColorSpace choose_colorspace(const PixelsInMemory& pixels, const ColorConfig& colors, const std::string& colorspace)
{
    if (!colorspace.empty())
        colors.resolve(colorspace);
    return choose_colorspace(described(pixels), colors, colorspace);
}

bool decodes_to_itself(const PixelsInMemory& pixels, const ColorSpace& space)
{
    return pixels.type == PixelType::Float &&
           (space.kind == TransferKind::Raw ||
            (space.kind == TransferKind::Linear && (pixels.alpha_channel < 0 || pixels.alpha_associated)));
}

LinearImage decode_linear(const PixelsInMemory& pixels, const ColorConfig& colors, const std::string& colorspace,
                          int threads)
{
    const ColorSpace space = choose_colorspace(pixels, colors, colorspace);
    const LoadedImage file = described(pixels);
    LinearImage out = linear_description(file, space);
    const bool premultiply_now = out.premultiplied && !pixels.alpha_associated;
    out.pixels = Image::uninitialized(pixels.width, pixels.height, pixels.channels);
    if (pixels.type == PixelType::Float) {
        const float* values = static_cast<const float*>(pixels.values);
        std::copy_n(values, out.pixels.size(), out.pixels.data());
        colors.to_linear(out.pixels.view(), out.alpha_channel, space, PixelType::Float, threads);
        if (premultiply_now)
            premultiply(out.pixels.view(), out.alpha_channel, threads);
    } else {
        const RowDecoder decoder(file, colors, space, premultiply_now, false);
        decoder.decode_stored(static_cast<const unsigned char*>(pixels.values), out.pixels.view(), threads);
    }
    return out;
}

LinearImage load_linear(const std::string& path, const ColorConfig& colors, const std::string& colorspace,
                        const ReadOptions& options)
{
    // An unknown name is a usage error even before the input is read.
    if (!colorspace.empty())
        colors.resolve(colorspace);
    LoadedImage file = load_stored(path, options);
    const ColorSpace space = choose_colorspace(file, colors, colorspace);
    return decode_linear(std::move(file), colors, space, options.threads);
}

TextureHeader read_texture_header(const std::string& path, bool silence_codec_messages)
{
    check_readable(path);
    const SilencedStderr quiet(silence_codec_messages);
    return one_line_errors(path, [&] {
        detail::check_exr_headers(path);
        return detail::oiio_backend().read_texture_header(path);
    });
}

}  // namespace mip
