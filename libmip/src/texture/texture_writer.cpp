// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/texture/texture_writer.h"

#include "io/channel_names.h"
#include "core/enum_table.h"
#include "io/description_hint.h"
#include "io/exr_reader.h"
#include "io/exr_writer.h"
#include "io/file_magic.h"
#include "io/oiio_backend.h"
#include "core/temp_file.h"
#include "io/tiff_reader.h"
#include "io/tiff_tags.h"
#include "io/tiff_writer.h"
#include "mip/core/buffer.h"
#include "mip/core/error.h"
#include "mip/core/parallel.h"
#include "mip/version.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <sstream>
#include <system_error>

namespace mip {

static_assert(file_format_table.size() == 2, "one row per FileFormat");

const FileFormatInfo& info(FileFormat format)
{
    if (const auto* row = detail::find_row(file_format_table, &FileFormatInfo::format, format))
        return *row;
    MIP_UNREACHABLE("FileFormat missing from file_format_table");
}

namespace {

bool word_in(std::string_view list, std::string_view word)
{
    std::istringstream in{std::string(list)};
    std::string w;
    while (in >> w)
        if (w == word)
            return true;
    return false;
}



// OIIO stamps the current time into every file unless told otherwise; an empty
// DateTime leaves it out, so the same input gives the same bytes. Reproducible
// builds that want a date set SOURCE_DATE_EPOCH.
std::string date_time()
{
    const char* epoch = std::getenv("SOURCE_DATE_EPOCH");
    if (!epoch || !*epoch)
        return "";
    char* end = nullptr;
    const long long seconds = std::strtoll(epoch, &end, 10);
    if (*end != '\0' || seconds < 0)
        return "";
    const std::time_t t = std::time_t(seconds);
    std::tm utc{};
    gmtime_r(&t, &utc);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y:%m:%d %H:%M:%S", &utc);
    return buf;
}


}  // namespace

std::optional<FileFormat> format_for_path(const std::string& path)
{
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char ch) { return char(std::tolower(ch)); });
    if (ext.empty())
        return std::nullopt;
    for (const FileFormatInfo& f : file_format_table)
        if (word_in(f.extensions, ext))
            return f.format;
    return std::nullopt;
}

bool supports_compression(FileFormat format, std::string_view compression)
{
    return word_in(info(format).compressions, compression);
}

PixelType storable_type(FileFormat format, PixelType wanted)
{
    return info(wanted).is_integer && !info(format).integer_types ? PixelType::Half : wanted;
}

FileFormat check_output(const std::string& path, const std::string& compression, int tile_width,
                        int tile_height)
{
    const std::optional<FileFormat> format = format_for_path(path);
    if (!format)
        throw UsageError(path + ": unknown output format (use .tx, .tif, .tiff or .exr)");
    const FileFormatInfo& fmt = info(*format);
    if (!supports_compression(*format, compression))
        throw UsageError(path + ": " + std::string(fmt.name) + " has no compression '" +
                         compression + "' (" + std::string(fmt.compressions) + ")");
    if (tile_width <= 0 || tile_height <= 0 || tile_width % fmt.tile_multiple ||
        tile_height % fmt.tile_multiple)
        throw UsageError(path + ": tile size " + std::to_string(tile_width) + "x" +
                         std::to_string(tile_height) + " is not possible in " +
                         std::string(fmt.name) + " (positive multiples of " +
                         std::to_string(fmt.tile_multiple) + ")");
    return *format;
}

namespace {

// Half's largest finite value.
constexpr float half_max = 65504.0f;

uint64_t clamp_half_range(ImageView band)
{
    uint64_t n = 0;
    for (int64_t y = 0; y < band.height; ++y) {
        float* p = band.row(y);
        for (int64_t i = 0; i < band.width * band.channels; ++i)
            if (p[i] > half_max || p[i] < -half_max) {
                p[i] = std::clamp(p[i], -half_max, half_max);
                ++n;
            }
    }
    return n;
}

}  // namespace

std::string read_recorded(const std::string& path, const std::string& key)
{
    // mipkit's own files are read without OIIO; others (maketx's, say) through it.
    std::optional<std::string> value;
    switch (detail::sniff_format(path)) {
    case detail::Magic::Tiff:
        if (const std::optional<std::string> text = detail::read_tiff_description(path))
            return detail::description_hint(*text, key);
        break;
    case detail::Magic::OpenExr: value = detail::read_exr_string_attribute(path, key); break;
    case detail::Magic::Png:
    case detail::Magic::Jpeg:
    case detail::Magic::Bmp:
    case detail::Magic::Psd:
    case detail::Magic::Hdr:
    case detail::Magic::Targa:
    case detail::Magic::Other: break;
    }
    if (value)
        return *value;
    try {
        return detail::oiio_backend().read_recorded(path, key);
    } catch (const Error&) {
        return "";
    }
}

struct TextureFile::Impl {
    std::string path;
    const ColorConfig& colors;
    TextureWriteOptions options;
    FileFormat format;
    int channels;
    bool mipmapped;
    std::string temp;
    std::unique_ptr<detail::TiffTextureWriter> tiff;    // TIFF: tiles compressed in parallel
    std::unique_ptr<detail::ExrTextureWriter> exr;      // OpenEXR: bands of tiles to OpenEXR
    std::vector<std::string> names;
    std::string average;
    std::string stamp;
    int level = 0;
    bool finished = false;
    TextureWriteStats stats;
    ByteBuffer encoded;  // write_band's, reused

    Impl(const std::string& p, const ColorConfig& c, const TextureWriteOptions& o) : path(p), colors(c), options(o) {}

    // oiio:AverageColor: the mean of level 0 in linear light, encoded like the
    // stored values. Averaging encoded values instead (maketx) gives a colour the
    // texture does not average to.
    void set_average(const std::vector<double>& level0_mean)
    {
        Image mean(1, 1, channels);
        for (int c = 0; c < channels && size_t(c) < level0_mean.size(); ++c)
            mean.at(0, 0, c) = float(level0_mean[size_t(c)]);
        colors.from_linear(mean.view(), options.alpha_channel, options.colorspace, 1);
        average.clear();
        for (int c = 0; c < channels; ++c) {
            char buf[32];
            std::snprintf(buf, sizeof buf, "%s%.9g", c ? "," : "", double(mean.at(0, 0, c)));
            average += buf;
        }
    }

    // Linear values as the file stores them: clamped to the colour range (but
    // level 0 of a half or float file) and to half's (counted, in place), then
    // encoded into out. Returns the count.
    uint64_t clamp_and_encode(ImageView view, unsigned char* out, int threads) const
    {
        uint64_t clamped = 0;
        const bool floats = !info(options.data_type).is_integer;
        if (options.clamp_to_range && !(floats && level == 0))
            clamped += clamp_to_color_range(view, options.alpha_channel, threads, floats ? options.range : ColorRange{});
        if (options.data_type == PixelType::Half)
            clamped += clamp_half_range(view);
        colors.encode(view, options.alpha_channel, options.colorspace, options.data_type, out, threads);
        return clamped;
    }

    // The "wrapmodes" every writer records, as OIIO's TextureSystem reads them.
    std::string wrap_modes() const
    {
        return std::string(to_string(options.wrap_s)) + "," + std::string(to_string(options.wrap_t));
    }

    void open_exr(int64_t width, int64_t height)
    {
        detail::ExrTextureOptions e;
        e.data_type = options.data_type;
        e.channel_names = names;
        e.tile_width = options.tile_width;
        e.tile_height = options.tile_height;
        e.compression = options.compression;
        e.mipmapped = mipmapped;
        e.wrap_modes = wrap_modes();
        e.date_time = stamp;
        e.attributes = attributes();
        e.attributes.emplace_back("Software", software());
        e.threads = options.threads;
        exr = std::make_unique<detail::ExrTextureWriter>(temp, path, e, width, height);
    }

    // Created with level 0, whose size decides between classic TIFF and BigTIFF.
    void open_tiff(int64_t width, int64_t height)
    {
        detail::TiffTextureOptions t;
        t.data_type = options.data_type;
        t.channels = channels;
        t.alpha_channel = options.alpha_channel;
        t.alpha_associated = options.alpha_associated;
        t.tile_width = options.tile_width;
        t.tile_height = options.tile_height;
        t.compression = *detail::tiff_compression(options.compression);
        t.description = description();
        // As OIIO's own writer does: sRGB is Exif ColorSpace 1 (OIIO's TIFF files
        // record no other colour space; mipkit:options names it).
        t.exif_srgb = options.colorspace.tag() == "sRGB";
        t.date_time = stamp;
        t.software = software();
        t.wrap_modes = wrap_modes();
        t.threads = options.threads;
        // BigTIFF only when classic TIFF's 4 GiB of offsets might not do: the
        // pyramid uncompressed, padded to tiles, with room to spare.
        const double raw = 1.5 * double(width + options.tile_width) * double(height + options.tile_height) *
                           double(channels) * double(info(options.data_type).bytes);
        tiff = std::make_unique<detail::TiffTextureWriter>(temp, path, t, raw > 3.5e9);
    }

    // The hints OIIO's TIFF reader recovers from ImageDescription, and ours.
    std::vector<std::pair<std::string, std::string>> attributes() const
    {
        std::vector<std::pair<std::string, std::string>> a{{"oiio:AverageColor", average},
                                                           {"oiio:ColorSpace", options.colorspace.tag()}};
        if (!options.constant_color.empty())
            a.emplace_back("oiio:ConstantColor", options.constant_color);
        a.insert(a.end(), options.metadata.begin(), options.metadata.end());
        return a;
    }

    // OpenImageIO drops oiio:SHA-1 and oiio:ConstantColor from a texture whose
    // Software does not start with "maketx" or "OpenImageIO"
    // (check_texture_metadata_sanity): the prefix says the file follows
    // maketx's conventions, so its TextureSystem keeps them.
    static std::string software() { return "maketx-compatible mipkit " MIP_VERSION_STRING; }

    std::string description() const
    {
        std::string text;
        for (const auto& [key, value] : attributes())
            text += (text.empty() ? "" : " ") + key + "=" + value;
        return text;
    }

};

TextureFile::TextureFile(const std::string& path, const ColorConfig& colors, const TextureWriteOptions& options,
                         int channels, const std::vector<double>& level0_mean, bool mipmapped)
    : m(std::make_unique<Impl>(path, colors, options))
{
    m->format = check_output(path, options.compression, options.tile_width, options.tile_height);
    const FileFormatInfo& fmt = info(m->format);
    if (info(options.data_type).is_integer && !fmt.integer_types)
        throw UsageError(path + ": " + std::string(fmt.name) + " cannot store " +
                         std::string(to_string(options.data_type)) + " (use half or float)");
    m->channels = channels;
    m->mipmapped = mipmapped;
    m->names = options.channel_names.size() == size_t(channels) ? options.channel_names
                                                                : detail::default_channel_names(channels, options.alpha_channel);
    // Without a mean, set_level0_mean gives it before level 0 ends (TIFF only).
    MIP_ASSERT(!level0_mean.empty() || m->format == FileFormat::Tiff);
    if (!level0_mean.empty())
        m->set_average(level0_mean);
    m->stamp = date_time();
    m->temp = detail::sibling_temp_path(path);
}

TextureFile::~TextureFile()
{
    if (m && !m->finished) {
        m->tiff.reset();
        m->exr.reset();
        detail::remove_quietly(m->temp);
    }
}

void TextureFile::write_level(ConstImageView level)
{
    if (m->format == FileFormat::Tiff) {
        write_tiles(level);
        return;
    }
    Image band = Image::uninitialized(level.width, std::min<int64_t>(m->options.tile_height, level.height),
                                      m->channels);
    write_bands(level.width, level.height, [&](int64_t y0, int64_t rows) {
        ImageView view = band.view();
        view.height = rows;
        for (int64_t y = 0; y < rows; ++y)
            std::copy_n(level.row(y0 + y), size_t(level.width * level.channels), view.row(y));
        return view;
    });
}

void TextureFile::begin_level(int64_t width, int64_t height)
{
    MIP_ASSERT(!m->finished);
    if (m->level == 0 && m->format == FileFormat::Tiff)
        m->open_tiff(width, height);
    if (m->level == 0 && m->format == FileFormat::OpenEXR)
        m->open_exr(width, height);
    if (m->tiff)
        m->tiff->begin_level(width, height);
}

void TextureFile::set_level0_metadata(const std::vector<double>& level0_mean,
                                      const std::vector<std::pair<std::string, std::string>>& metadata)
{
    MIP_ASSERT(m->format == FileFormat::Tiff && m->level == 0 && !m->finished);
    m->set_average(level0_mean);
    m->options.metadata = metadata;
    if (m->tiff)
        m->tiff->set_description(m->description());
}

void TextureFile::write_encoded_band(const unsigned char* encoded, int64_t y0, int64_t rows)
{
    if (m->tiff)
        m->tiff->write_band(encoded, y0, rows);
    else
        m->exr->write_band(m->level, encoded, y0, rows);
}

bool TextureFile::help_compress() { return m->tiff && m->tiff->help(); }

void TextureFile::end_level()
{
    if (m->tiff)
        m->tiff->end_level();
    ++m->level;
}

void TextureFile::write_level_in_place(ImageView level)
{
    MIP_ASSERT(level.pixel_stride == level.channels && level.row_stride == level.width * level.channels);
    if (m->format == FileFormat::Tiff) {
        write_tiles(level);
        return;
    }
    write_bands(level.width, level.height, [&](int64_t y0, int64_t rows) {
        ImageView view = level;
        view.data = level.row(y0);
        view.height = rows;
        return view;
    });
}

void TextureFile::write_bands(int64_t width, int64_t height, const std::function<ImageView(int64_t, int64_t)>& band)
{
    begin_level(width, height);
    // A band of tile rows at a time: clamped (counted), encoded, written.
    const int64_t th = m->options.tile_height;
    for (int64_t y0 = 0; y0 < height; y0 += th)
        write_band(band(y0, std::min(th, height - y0)), y0, m->options.threads);
    end_level();
}

void TextureFile::write_band(ImageView rows, int64_t y0, int threads)
{
    MIP_ASSERT(rows.channels == m->channels);
    const size_t bytes = size_t(rows.width) * size_t(rows.height) * size_t(m->channels) *
                         info(m->options.data_type).bytes;
    if (m->encoded.size() < bytes)
        m->encoded.resize(bytes);
    m->stats.clamped += m->clamp_and_encode(rows, m->encoded.data(), threads);
    write_encoded_band(m->encoded.data(), y0, rows.height);
}

void TextureFile::write_tiles(ConstImageView level)
{
    MIP_ASSERT(level.channels == m->channels && level.pixel_stride == level.channels);
    begin_level(level.width, level.height);
    // Each tile's part of the level clamped (counted), encoded and compressed by
    // one thread, from a copy the size of a tile: the level itself is left as
    // it is, and no band of encoded rows goes from one core's cache to another's.
    const int channels = m->channels;
    const detail::TiffTextureWriter::TileSource source = [&](int64_t x0, int64_t y0, int64_t cols, int64_t rows,
                                                             unsigned char* out) {
        thread_local std::vector<float> part;
        part.resize(size_t(cols * rows) * size_t(channels));
        for (int64_t y = 0; y < rows; ++y)
            std::copy_n(level.row(y0 + y) + x0 * level.pixel_stride, size_t(cols * channels),
                        part.data() + size_t(y * cols * channels));
        return m->clamp_and_encode({part.data(), cols, rows, channels, channels, cols * channels}, out, 1);
    };
    m->stats.clamped += m->tiff->write_tiles(source);
    end_level();
}

FileFormat TextureFile::format() const { return m->format; }

TextureWriteStats TextureFile::finish()
{
    MIP_ASSERT(!m->finished);
    // mipkit's own writers throw from close(); the temporary file goes with them.
    const auto close_own = [&](auto& writer) {
        try {
            writer->close();
        } catch (const Error&) {
            writer.reset();
            detail::remove_quietly(m->temp);
            m->finished = true;
            throw;
        }
        writer.reset();
    };
    if (m->tiff)
        close_own(m->tiff);
    else
        close_own(m->exr);
    m->finished = true;
    detail::commit_temp(m->temp, m->path);
    return m->stats;
}

TextureWriteStats write_texture(const std::string& path, const std::vector<Image>& levels,
                                const ColorConfig& colors, const TextureWriteOptions& options)
{
    MIP_ASSERT(!levels.empty());
    TextureFile file(path, colors, options, levels[0].channels(), mean_linear(levels[0].view()), levels.size() > 1);
    for (const Image& level : levels)
        file.write_level(level.view());
    return file.finish();
}

}  // namespace mip
