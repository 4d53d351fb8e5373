// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "texture/texture_file.h"

#include "core/temp_file.h"
#include "io/channel_names.h"
#include "texture/texture_container.h"
#include "io/tile_queue.h"
#include "mip/core/error.h"
#include "mip/version.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>

namespace mip::detail {

namespace {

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

// OpenImageIO drops oiio:SHA-1 and oiio:ConstantColor from a texture whose
// Software does not start with "maketx" or "OpenImageIO"
// (check_texture_metadata_sanity): the prefix says the file follows maketx's
// conventions, so its TextureSystem keeps them.
constexpr const char* software = "maketx-compatible mipkit " MIP_VERSION_STRING;

}  // namespace

struct TextureFile::Impl {
    std::string path;
    const ColorConfig& colors;
    TextureWriteOptions options;
    FileFormat format;
    int channels;
    bool mipmapped;
    std::string temp;
    std::unique_ptr<TextureContainer> container;
    std::unique_ptr<TileQueue> tiles;
    std::vector<std::string> names;
    std::string average;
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

    // The hints OIIO's readers recover, and ours.
    Attributes attributes() const
    {
        Attributes a{{"oiio:AverageColor", average}, {"oiio:ColorSpace", options.colorspace.tag()}};
        if (!options.constant_color.empty())
            a.emplace_back("oiio:ConstantColor", options.constant_color);
        a.insert(a.end(), options.metadata.begin(), options.metadata.end());
        return a;
    }

    // Created with level 0, whose size some containers need (TIFF decides
    // between classic TIFF and BigTIFF on it).
    void open(int64_t width, int64_t height)
    {
        ContainerOptions c;
        c.data_type = options.data_type;
        c.channels = channels;
        c.channel_names = names;
        c.alpha_channel = options.alpha_channel;
        c.alpha_associated = options.alpha_associated;
        c.tile_width = options.tile_width;
        c.tile_height = options.tile_height;
        c.compression = options.compression;
        c.mipmapped = mipmapped;
        c.texture_format = options.texture_format;
        c.user_attributes = options.attributes;
        c.wrap_modes = std::string(to_string(options.wrap_s)) + "," + std::string(to_string(options.wrap_t));
        c.date_time = date_time();
        c.software = software;
        c.colorspace_tag = options.colorspace.tag();
        c.attributes = attributes();
        c.block_format = options.block_format;
        c.block_effort = options.block_effort;
        c.block_target_psnr = options.block_target_psnr;
        c.coverage_threshold = options.coverage_threshold;
        c.normal_map = options.normal_map;
        c.srgb = options.colorspace.kind == TransferKind::SRGB;
        if (info(format).blocks) {
            uint8_t codes[256 * 3];
            for (int k = 0; k < 256 * 3; ++k)
                codes[k] = uint8_t(k / 3);
            Image linear(256, 1, 3);
            colors.decode_codes(codes, 8, linear.view(), -1, options.colorspace, 1);
            for (int k = 0; k < 256; ++k)
                c.code_to_linear[size_t(k)] = linear.at(k, 0, 0);
        }
        container = open_container(format, temp, path, c, width, height);
        tiles = std::make_unique<TileQueue>(options.tile_width, options.tile_height,
                                            size_t(channels) * info(options.data_type).bytes, options.threads,
                                            container->codec());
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
    if (fmt.blocks && !m->options.block_format)
        m->options.block_format =
            default_block_format(channels, options.alpha_channel, options.normal_map, options.data_type);
    if (fmt.blocks && options.data_type != block_value_type(*m->options.block_format))
        throw UsageError(path + ": " + std::string(to_string(*m->options.block_format)) + " blocks hold " +
                         std::string(to_string(block_value_type(*m->options.block_format))) + " values, not " +
                         std::string(to_string(options.data_type)));
    m->channels = channels;
    m->mipmapped = mipmapped;

    m->names = options.channel_names.size() == size_t(channels)
                   ? options.channel_names
                   : default_channel_names(channels, options.alpha_channel);
    // A block format without an sRGB variant (bc4, bc5) is read as linear by
    // every GPU: sRGB colour goes into it linear.
    if (fmt.blocks && !info(*m->options.block_format).vk_srgb &&
        m->options.colorspace.kind == TransferKind::SRGB)
        m->options.colorspace = colors.resolve("linear");
    MIP_ASSERT(!level0_mean.empty() || fmt.late_metadata);
    if (!level0_mean.empty())
        m->set_average(level0_mean);
    m->temp = sibling_temp_path(path);
}

TextureFile::~TextureFile()
{
    if (m && !m->finished) {
        m->tiles.reset();
        m->container.reset();
        remove_quietly(m->temp);
    }
}

const ColorSpace& TextureFile::colorspace() const { return m->options.colorspace; }

bool TextureFile::late_metadata() const { return info(m->format).late_metadata; }

void TextureFile::begin_level(int64_t width, int64_t height)
{
    MIP_ASSERT(!m->finished);
    if (m->level == 0)
        m->open(width, height);
    m->container->begin_level(m->level, width, height);
    m->tiles->begin_level(m->level, width, height);
}

void TextureFile::set_level0_metadata(const std::vector<double>& level0_mean,
                                      const std::vector<std::pair<std::string, std::string>>& metadata)
{
    MIP_ASSERT(late_metadata() && m->level == 0 && !m->finished);
    m->set_average(level0_mean);
    m->options.metadata = metadata;
    if (m->container)
        m->container->set_attributes(m->attributes());
}

void TextureFile::write_encoded_band(const unsigned char* encoded, int64_t y0, int64_t rows)
{
    m->tiles->write_band(encoded, y0, rows);
}

bool TextureFile::help_compress() { return m->tiles && m->tiles->help(); }

void TextureFile::end_level()
{
    m->tiles->end_level();
    m->container->end_level(m->level);
    ++m->level;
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

void TextureFile::write_level(ConstImageView level)
{
    MIP_ASSERT(level.channels == m->channels && level.pixel_stride == level.channels);
    begin_level(level.width, level.height);
    // Each tile's part of the level clamped (counted), encoded and compressed by
    // one thread, from a copy the size of a tile: the level itself is left as
    // it is, and no band of encoded rows goes from one core's cache to another's.
    const int channels = m->channels;
    const TileSource source = [&](int64_t x0, int64_t y0, int64_t cols, int64_t rows, unsigned char* out) {
        thread_local std::vector<float> part;
        part.resize(size_t(cols * rows) * size_t(channels));
        for (int64_t y = 0; y < rows; ++y)
            std::copy_n(level.row(y0 + y) + x0 * level.pixel_stride, size_t(cols * channels),
                        part.data() + size_t(y * cols * channels));
        return m->clamp_and_encode({part.data(), cols, rows, channels, channels, cols * channels}, out, 1);
    };
    m->stats.clamped += m->tiles->write_tiles(source);
    end_level();
}

TextureWriteStats TextureFile::finish()
{
    MIP_ASSERT(!m->finished);
    m->finished = true;
    try {
        m->tiles.reset();
        m->container->close();
        m->stats.block_levels = m->container->block_stats();
        m->stats.block_format = m->options.block_format;
        m->container.reset();
    } catch (const Error&) {
        m->container.reset();
        remove_quietly(m->temp);
        throw;
    }
    commit_temp(m->temp, m->path);
    return m->stats;
}

}  // namespace mip::detail
