// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "io/exr_writer.h"

#include "io/channel_names.h"
#include "io/exr_threads.h"

#include "mip/core/error.h"
#include "mip/core/parallel.h"

#include <algorithm>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfCompression.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfTiledOutputFile.h>

#include <array>
#include <exception>

namespace mip::detail {

namespace {

constexpr std::array<std::pair<std::string_view, Imf::Compression>, 10> compressions{{
    {"none", Imf::NO_COMPRESSION},
    {"rle", Imf::RLE_COMPRESSION},
    {"zips", Imf::ZIPS_COMPRESSION},
    {"zip", Imf::ZIP_COMPRESSION},
    {"piz", Imf::PIZ_COMPRESSION},
    {"pxr24", Imf::PXR24_COMPRESSION},
    {"b44", Imf::B44_COMPRESSION},
    {"b44a", Imf::B44A_COMPRESSION},
    {"dwaa", Imf::DWAA_COMPRESSION},
    {"dwab", Imf::DWAB_COMPRESSION},
}};

const Imf::Compression* find_compression(const std::string& name)
{
    for (const auto& [n, c] : compressions)
        if (n == name)
            return &c;
    return nullptr;
}

}  // namespace

bool exr_compression_known(const std::string& name) { return find_compression(name) != nullptr; }

std::optional<std::string> write_exr_image(const std::string& path, const PlainImageSpec& spec,
                                           const unsigned char* pixels, int threads)
{
    const Imf::Compression* compression = find_compression(spec.compression.empty() ? "zip" : spec.compression);
    if (!compression || (spec.data_type != PixelType::Half && spec.data_type != PixelType::Float))
        return std::nullopt;
    const std::vector<std::string> names = spec.channel_names.size() == size_t(spec.channels)
                                               ? spec.channel_names
                                               : default_channel_names(spec.channels, spec.alpha_channel);
    try {
        const Imf::PixelType type = spec.data_type == PixelType::Float ? Imf::FLOAT : Imf::HALF;
        Imf::Header header(int(spec.width), int(spec.height));
        header.compression() = *compression;
        for (const std::string& n : names)
            header.channels().insert(n, Imf::Channel(type));
        if (!spec.colorspace_tag.empty() && spec.colorspace_tag != "Linear")
            header.insert("oiio:ColorSpace", Imf::StringAttribute(spec.colorspace_tag));
        const size_t sample = info(spec.data_type).bytes;
        const size_t xstride = sample * size_t(spec.channels), ystride = xstride * size_t(spec.width);
        Imf::FrameBuffer frame;
        for (size_t c = 0; c < names.size(); ++c)
            frame.insert(names[c], Imf::Slice(type, const_cast<char*>(reinterpret_cast<const char*>(pixels)) + c * sample,
                                              xstride, ystride));
        const int n = resolve_threads(threads);
        use_exr_threads(n);
        Imf::OutputFile file(path.c_str(), header, n > 1 ? n : 0);
        file.setFrameBuffer(frame);
        // A band at a time as the rows arrive, whole line buffers of every
        // compression (1, 16 or 32 scanlines): the same file as one call.
        constexpr int64_t band = 64;
        for (int64_t y = 0; y < spec.height; y += band) {
            const int64_t rows = std::min(band, spec.height - y);
            if (!spec.ready(y + rows))
                return std::string("the rows to write never came");
            file.writePixels(int(rows));
        }
    } catch (const std::exception& e) {
        return std::string(e.what());
    }
    return std::string();
}

struct ExrTextureWriter::Impl {
    std::string shown;
    ExrTextureOptions options;
    std::unique_ptr<Imf::TiledOutputFile> file;
    size_t pixel_bytes = 0;

    [[noreturn]] void fail(const std::string& what, const std::exception& e) const
    {
        throw Error(shown + ": " + what + ": " + e.what());
    }
};

ExrTextureWriter::ExrTextureWriter(const std::string& path, const std::string& shown_path,
                                   const ExrTextureOptions& options, int64_t width, int64_t height)
    : m(std::make_unique<Impl>())
{
    m->shown = shown_path;
    m->options = options;
    const Imf::PixelType type = options.data_type == PixelType::Float ? Imf::FLOAT : Imf::HALF;
    m->pixel_bytes = options.channel_names.size() * info(options.data_type).bytes;
    const Imf::Compression* compression = find_compression(options.compression);
    if (!compression)
        throw Error(shown_path + ": OpenEXR has no compression '" + options.compression + "'");
    try {
        Imf::Header header(static_cast<int>(width), static_cast<int>(height));
        header.compression() = *compression;
        header.setTileDescription(Imf::TileDescription(unsigned(options.tile_width), unsigned(options.tile_height),
                                                       options.mipmapped ? Imf::MIPMAP_LEVELS : Imf::ONE_LEVEL,
                                                       Imf::ROUND_DOWN));
        for (const std::string& name : options.channel_names)
            header.channels().insert(name, Imf::Channel(type));
        header.insert("textureformat", Imf::StringAttribute("Plain Texture"));
        header.insert("wrapmodes", Imf::StringAttribute(options.wrap_modes));
        if (!options.date_time.empty())
            header.insert("capDate", Imf::StringAttribute(options.date_time));
        for (const auto& [key, value] : options.attributes)
            header.insert(key, Imf::StringAttribute(value));
        const int threads = resolve_threads(options.threads);
        use_exr_threads(threads);
        m->file = std::make_unique<Imf::TiledOutputFile>(path.c_str(), header, threads > 1 ? threads : 0);
    } catch (const std::exception& e) {
        m->fail("cannot create output", e);
    }
}

ExrTextureWriter::~ExrTextureWriter() = default;

void ExrTextureWriter::write_band(int level, const unsigned char* pixels, int64_t y0, int64_t rows)
{
    const ExrTextureOptions& o = m->options;
    const Imf::PixelType type = o.data_type == PixelType::Float ? Imf::FLOAT : Imf::HALF;
    const size_t sample = info(o.data_type).bytes;
    try {
        Imf::TiledOutputFile& f = *m->file;
        const int64_t width = f.levelWidth(level);
        const size_t xstride = m->pixel_bytes, ystride = size_t(width) * m->pixel_bytes;
        // OpenEXR addresses pixel (x, y) of the level as base + x xs + y ys.
        const char* base = reinterpret_cast<const char*>(pixels) - ptrdiff_t(y0) * ptrdiff_t(ystride);
        Imf::FrameBuffer frame;
        for (size_t c = 0; c < o.channel_names.size(); ++c)
            frame.insert(o.channel_names[c],
                         Imf::Slice(type, const_cast<char*>(base) + c * sample, xstride, ystride));
        f.setFrameBuffer(frame);
        const int ty0 = int(y0 / o.tile_height), ty1 = int((y0 + rows - 1) / o.tile_height);
        f.writeTiles(0, f.numXTiles(level) - 1, ty0, ty1, level);
    } catch (const std::exception& e) {
        m->fail("cannot write MIP level " + std::to_string(level), e);
    }
}

void ExrTextureWriter::close()
{
    try {
        m->file.reset();
    } catch (const std::exception& e) {
        m->fail("cannot finish writing", e);
    }
}

}  // namespace mip::detail
