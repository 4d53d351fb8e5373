// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/texture_writer.h"

#include "internal/enum_table.h"
#include "internal/temp_file.h"
#include "mip/error.h"
#include "mip/parallel.h"

#include <OpenImageIO/imageio.h>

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

OIIO::TypeDesc oiio_type(PixelType t)
{
    switch (t) {
    case PixelType::UInt8: return OIIO::TypeDesc::UINT8;
    case PixelType::UInt16: return OIIO::TypeDesc::UINT16;
    case PixelType::Half: return OIIO::TypeDesc::HALF;
    case PixelType::Float: return OIIO::TypeDesc::FLOAT;
    }
    MIP_UNREACHABLE("unhandled PixelType");
}

std::vector<std::string> default_channel_names(int channels, int alpha_channel)
{
    static const char* rgba[] = {"R", "G", "B", "A"};
    std::vector<std::string> names;
    for (int c = 0; c < channels; ++c) {
        if (c == alpha_channel)
            names.emplace_back("A");
        else if (channels <= 2 && c == 0)
            names.emplace_back("Y");
        else if (c < 4)
            names.emplace_back(rgba[c]);
        else
            names.emplace_back("channel" + std::to_string(c));
    }
    return names;
}

// The mean of level 0 in linear light, encoded like the stored values, as OIIO's
// "oiio:AverageColor" string. Averaging the encoded values instead (maketx) gives
// a colour the texture does not average to.
std::string average_color(const Image& level0, const ColorConfig& colors,
                          const TextureWriteOptions& options)
{
    const int channels = level0.channels();
    std::vector<double> sum(size_t(channels), 0.0);
    for (int64_t y = 0; y < level0.height(); ++y) {
        std::vector<double> row(size_t(channels), 0.0);
        const float* p = level0.row(y);
        for (int64_t x = 0; x < level0.width(); ++x)
            for (int c = 0; c < channels; ++c)
                row[size_t(c)] += p[x * channels + c];
        for (int c = 0; c < channels; ++c)
            sum[size_t(c)] += row[size_t(c)];
    }
    Image mean(1, 1, channels);
    const double n = double(level0.width()) * double(level0.height());
    for (int c = 0; c < channels; ++c)
        mean.at(0, 0, c) = float(sum[size_t(c)] / n);
    colors.from_linear(mean.view(), options.alpha_channel, options.colorspace, 1);
    std::string out;
    for (int c = 0; c < channels; ++c) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%s%.9g", c ? "," : "", double(mean.at(0, 0, c)));
        out += buf;
    }
    return out;
}

// Writes one level tile by tile. Tiles that reach past the level's edge are
// copied into a zeroed tile first: OIIO would otherwise compress whatever its own
// buffer held in the padding, and the same input would not give the same bytes.
bool write_level_tiles(OIIO::ImageOutput& out, const unsigned char* pixels, int64_t width,
                       int64_t height, size_t pixel_bytes, const TextureWriteOptions& options)
{
    const int64_t tw = options.tile_width, th = options.tile_height;
    const OIIO::TypeDesc type = oiio_type(options.data_type);
    const OIIO::stride_t xstride = OIIO::stride_t(pixel_bytes);
    const OIIO::stride_t ystride = OIIO::stride_t(size_t(width) * pixel_bytes);
    std::vector<unsigned char> edge(size_t(tw * th) * pixel_bytes);
    for (int64_t y0 = 0; y0 < height; y0 += th)
        for (int64_t x0 = 0; x0 < width; x0 += tw) {
            const unsigned char* first = pixels + size_t(y0 * width + x0) * pixel_bytes;
            const int64_t w = std::min(tw, width - x0), h = std::min(th, height - y0);
            bool ok;
            if (w == tw && h == th) {
                ok = out.write_tile(int(x0), int(y0), 0, type, first, xstride, ystride);
            } else {
                std::fill(edge.begin(), edge.end(), 0);
                for (int64_t y = 0; y < h; ++y)
                    std::copy_n(first + size_t(y) * size_t(ystride), size_t(w) * pixel_bytes,
                                edge.data() + size_t(y * tw) * pixel_bytes);
                ok = out.write_tile(int(x0), int(y0), 0, type, edge.data(), xstride,
                                    OIIO::stride_t(size_t(tw) * pixel_bytes));
            }
            if (!ok)
                return false;
        }
    return true;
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

// Encodes one level into `out`, a band of tile rows at a time: the band is copied,
// clamped (counted) and encoded, so no full-size copy of the level is made.
uint64_t encode_level(const Image& level, const ColorConfig& colors, const TextureWriteOptions& options,
                      unsigned char* out)
{
    const int64_t band_rows = std::max<int64_t>(options.tile_height, 16);
    const size_t row_bytes = size_t(level.width() * level.channels()) * info(options.data_type).bytes;
    uint64_t clamped = 0;
    Image band(level.width(), std::min(band_rows, level.height()), level.channels());
    for (int64_t y0 = 0; y0 < level.height(); y0 += band_rows) {
        const int64_t rows = std::min(band_rows, level.height() - y0);
        std::copy_n(level.row(y0), size_t(rows * level.width() * level.channels()), band.data());
        ImageView view = band.view();
        view.height = rows;
        if (options.clamp_to_range)
            clamped += clamp_to_color_range(view, options.alpha_channel, options.threads);
        if (options.data_type == PixelType::Half)
            clamped += clamp_half_range(view);
        colors.encode(view, options.alpha_channel, options.colorspace, options.data_type,
                      out + size_t(y0) * row_bytes, options.threads);
    }
    return clamped;
}

}  // namespace

std::string read_recorded(const std::string& path, const std::string& key)
{
    auto in = OIIO::ImageInput::open(path);
    if (!in)
        return "";
    const OIIO::ImageSpec& spec = in->spec();
    std::string value = spec.get_string_attribute(key);
    if (!value.empty())
        return value;
    std::istringstream words(spec.get_string_attribute("ImageDescription"));
    std::string word;
    const std::string prefix = key + "=";
    while (words >> word)
        if (word.rfind(prefix, 0) == 0)
            return word.substr(prefix.size());
    return "";
}

TextureWriteStats write_texture(const std::string& path, const std::vector<Image>& levels,
                                const ColorConfig& colors, const TextureWriteOptions& options)
{
    MIP_ASSERT(!levels.empty());
    const FileFormat format = check_output(path, options.compression, options.tile_width,
                                           options.tile_height);
    const FileFormatInfo& fmt = info(format);
    if (info(options.data_type).is_integer && !fmt.integer_types)
        throw UsageError(path + ": " + std::string(fmt.name) + " cannot store " +
                         std::string(to_string(options.data_type)) + " (use half or float)");

    const std::string temp = detail::sibling_temp_path(path);
    auto out = OIIO::ImageOutput::create(std::string(fmt.oiio_name));
    if (!out)
        throw Error(path + ": OpenImageIO cannot write " + std::string(fmt.name) + " files");
    // OIIO's TIFF writer does not claim supports("mipmap"): its MIP levels are
    // further directories (subimages), which its reader takes as MIP levels of a
    // "Plain Texture". OpenEXR has real MIP levels.
    const auto append_mode = out->supports("mipmap") ? OIIO::ImageOutput::AppendMIPLevel
                                                     : OIIO::ImageOutput::AppendSubimage;
    out->threads(resolve_threads(options.threads));

    const int channels = levels[0].channels();
    const std::vector<std::string> names =
        options.channel_names.size() == size_t(channels)
            ? options.channel_names
            : default_channel_names(channels, options.alpha_channel);
    const std::string wrapmodes =
        std::string(to_string(options.wrap_s)) + "," + std::string(to_string(options.wrap_t));
    const std::string average = average_color(levels[0], colors, options);
    const std::string stamp = date_time();

    auto fail = [&](const std::string& what) {
        std::string why = out->geterror();
        out.reset();
        detail::remove_quietly(temp);
        const size_t nl = why.find('\n');
        throw Error(path + ": " + what + (why.empty() ? "" : ": " + why.substr(0, nl)));
    };

    const size_t value_bytes = info(options.data_type).bytes;
    std::vector<unsigned char> buffer;
    TextureWriteStats stats;
    for (size_t level = 0; level < levels.size(); ++level) {
        const Image& image = levels[level];
        OIIO::ImageSpec spec(int(image.width()), int(image.height()), channels,
                             oiio_type(options.data_type));
        spec.tile_width = options.tile_width;
        spec.tile_height = options.tile_height;
        spec.tile_depth = 1;
        spec.channelnames = names;
        spec.alpha_channel = options.alpha_channel;
        spec.attribute("compression", options.compression);
        spec.attribute("planarconfig", "contig");
        spec.attribute("textureformat", "Plain Texture");
        spec.attribute("DateTime", stamp);
        spec.attribute("wrapmodes", wrapmodes);
        spec.attribute("oiio:ColorSpace", options.colorspace.tag());
        std::vector<std::pair<std::string, std::string>> attributes{{"oiio:AverageColor", average}};
        if (!options.constant_color.empty())
            attributes.emplace_back("oiio:ConstantColor", options.constant_color);
        attributes.insert(attributes.end(), options.metadata.begin(), options.metadata.end());
        if (out->supports("arbitrary_metadata")) {
            for (const auto& [key, value] : attributes)
                spec.attribute(key, value);
        } else {  // TIFF: OIIO's reader recovers oiio:* hints from the description
            std::string description;
            for (const auto& [key, value] : attributes)
                description += (description.empty() ? "" : " ") + key + "=" + value;
            spec.attribute("ImageDescription", description);
        }
        if (options.alpha_channel >= 0)
            spec.attribute("oiio:UnassociatedAlpha", options.alpha_associated ? 0 : 1);
        if (format == FileFormat::OpenEXR) {
            spec.attribute("openexr:levelmode", levels.size() > 1 ? 1 : 0);  // MIPMAP_LEVELS
            spec.attribute("openexr:roundingmode", 0);                       // ROUND_DOWN
        }
        const auto mode = level == 0 ? OIIO::ImageOutput::Create : append_mode;
        if (!out->open(temp, spec, mode))
            fail(level == 0 ? "cannot create output" : "cannot add MIP level " + std::to_string(level));

        buffer.resize(size_t(image.width() * image.height() * channels) * value_bytes);
        stats.clamped += encode_level(image, colors, options, buffer.data());
        if (!write_level_tiles(*out, buffer.data(), image.width(), image.height(),
                               channels * value_bytes, options))
            fail("cannot write MIP level " + std::to_string(level));
    }
    if (!out->close())
        fail("cannot finish writing");
    out.reset();

    detail::commit_temp(temp, path);
    return stats;
}

}  // namespace mip
