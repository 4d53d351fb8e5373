// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// Reading an image: a file, or standard input copied to one, through the
// direct readers (TIFF, PNG, OpenEXR, JPEG, Targa, BMP, PSD, HDR) or else the
// OpenImageIO module; every failure one line naming the input. Codecs report
// through their own handlers, per call: the process's streams are left alone.

#include "io/loaded_image.h"

#include "core/temp_file.h"
#include "io/error_text.h"
#include "io/exr_header_check.h"
#include "io/exr_reader.h"
#include "io/file_magic.h"
#include "io/jpeg_reader.h"
#include "io/oiio_backend.h"
#include "io/pending_rows.h"
#include "io/png_reader.h"
#include "io/raster_readers.h"
#include "io/stored_extent.h"
#include "io/tiff_reader.h"
#include "mip/core/error.h"
#include "mip/core/parallel.h"
#include "mip/io/memory_cap.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>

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

LoadedImage read_file(const std::string& path, const LoadOptions& options);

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

LoadedImage read_image(const std::string& path, const LoadOptions& options)
{
    if (path != "-")
        return read_file(path, options);
    const StdinCopy copy;
    LoadOptions once = options;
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

LoadedImage read_file(const std::string& path, const LoadOptions& options)
{
    check_readable(path);
    return one_line_errors(path, [&] {
        // A TIFF or OpenEXR cut after the level or directory read here is
        // refused all the same.
        detail::check_stored_extent(path);
        std::optional<LoadedImage> direct = detail::read_direct(path, options);
        return direct ? std::move(*direct) : detail::oiio_backend().read_image(path, options);
    });
}

}  // namespace

std::optional<LoadedImage> detail::read_direct(const std::string& path, const LoadOptions& options)
{
    switch (sniff_format(path)) {
    case Magic::Tiff: return read_tiff(path, options);
    case Magic::Png: return read_png(path, options);
    case Magic::OpenExr: return read_exr(path, options);
    case Magic::Jpeg: return read_jpeg(path, options);
    case Magic::Bmp: return read_bmp(path, options);
    case Magic::Psd: return read_psd(path, options);
    case Magic::Hdr: return read_hdr(path, options);
    case Magic::Targa: return read_targa(path, options);
    case Magic::Other: break;
    }
    return std::nullopt;
}

LoadedImage load_stored(const std::string& path, const LoadOptions& options, bool hash)
{
    LoadOptions read = options;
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

TextureHeader read_texture_header(const std::string& path, int64_t max_bytes)
{
    check_readable(path);
    return one_line_errors(path, [&] {
        detail::check_exr_headers(path);
        // The header is trusted only for a file that holds its pixels: a
        // texture's tiles are checked against its length, any other image is
        // read whole, as mkmip would read it. A file that cannot be a tiled
        // texture is read first, so that mipkit's readers' checks come before
        // OpenImageIO opens it (its JPEG reader over-reads a hostile IPTC block).
        const detail::Magic kind = detail::sniff_format(path);
        const bool may_be_tiled = kind == detail::Magic::Tiff || kind == detail::Magic::OpenExr;
        LoadOptions whole;
        whole.max_bytes = memory_cap(max_bytes);
        whole.threads = 1;
        if (!may_be_tiled)
            (void)read_file(path, whole);
        TextureHeader h;
        // libpng through OIIO prints its complaints; mipkit's reader keeps them.
        std::optional<TextureHeader> png;
        if (kind == detail::Magic::Png)
            png = detail::read_png_header(path);
        if (png) {
            std::error_code ec;
            png->file_bytes = std::filesystem::file_size(path, ec);
            h = *png;
        } else {
            h = detail::oiio_backend().read_texture_header(path);
        }
        if (h.tile_width > 0)
            detail::check_stored_extent(path);
        else if (may_be_tiled)
            (void)read_file(path, whole);
        return h;
    });
}

}  // namespace mip
