// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/strip/tile_cache.h"

#include "mip/strip/sampler.h"
#include "mip/texture/block_texture.h"
#include "mip/texture/pyramid.h"

#include "mip/core/error.h"
#include "io/exr_header_check.h"
#include "io/error_text.h"
#include "io/oiio_type.h"
#include "io/stored_extent.h"
#include "mip/core/pixel_type.h"

#include <Imath/half.h>
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <tuple>

namespace mip {

namespace {

using detail::first_line;

// Counts every byte OpenImageIO reads from the file.
class CountingFile final : public OIIO::Filesystem::IOFile {
public:
    explicit CountingFile(const std::string& path) : IOFile(path, OIIO::Filesystem::IOProxy::Read) {}
    size_t read(void* buf, size_t size) override
    {
        const size_t n = IOFile::read(buf, size);
        m_bytes += n;
        return n;
    }
    size_t pread(void* buf, size_t size, int64_t offset) override
    {
        const size_t n = IOFile::pread(buf, size, offset);
        m_bytes += n;
        return n;
    }
    uint64_t bytes() const { return m_bytes.load(); }

private:
    std::atomic<uint64_t> m_bytes{0};
};

}  // namespace

struct TileCache::Reader {
    std::unique_ptr<CountingFile> file;
    std::unique_ptr<OIIO::ImageInput> input;
    OIIO::TypeDesc stored;
    std::vector<unsigned char> buffer;
    // A DDS or KTX2 file: its blocks, decoded a tile at a time.
    std::optional<BlockTexture> blocks;
    uint64_t block_bytes_read = 0;
};

// Blocks are decoded in tiles of this size (whole blocks of every format).
constexpr int64_t block_tile = 64;

void TileCache::open_blocks(const std::string& path, int64_t max_memory)
{
    m_reader->blocks = read_block_texture(path, max_memory);
    const BlockTexture& t = *m_reader->blocks;
    const BlockFormatInfo& f = info(t.format);
    if (!f.encoded)  // BC2 (DXT2/DXT3): read, but no decoder to sample it
        throw Error(path + ": " + std::string(f.name) + " blocks: mipkit has no decoder for them");
    m_channels = f.channels;
    m_alpha_channel = f.channels == 4 ? 3 : -1;
    m_tile_width = m_tile_height = block_tile;
    m_reader->stored = f.value_bytes == 2 ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::UINT8;
    std::string tag = t.srgb ? "srgb" : "linear", wraps;
    for (const auto& [key, value] : t.metadata) {
        if (key == "wrapmodes")
            wraps = value;
        if (key == "oiio:ColorSpace" && t.srgb == (value == "sRGB"))
            tag = value;
    }
    if (auto space = m_colors.from_tag(tag)) {
        m_space = *space;
    } else {
        try {  // a name of the configuration's
            m_space = m_colors.resolve(tag);
        } catch (const UsageError&) {  // the file's, not the user's, and printed as it may be
            throw Error(path + ": unknown colour space '" + detail::printable(tag) + "'");
        }
    }
    if (!wraps.empty())
        set_wraps(path, wraps);
    for (const StoredBlockLevel& s : t.levels)
        add_level(s.width, s.height);
}

// A level of width x height, no tile of it read yet.
void TileCache::add_level(int64_t width, int64_t height)
{
    Level lv;
    lv.width = width;
    lv.height = height;
    lv.tiles_x = (width + m_tile_width - 1) / m_tile_width;
    lv.tiles_y = (height + m_tile_height - 1) / m_tile_height;
    const size_t n = size_t(lv.tiles_x * lv.tiles_y);
    lv.slots = std::make_unique<Slot[]>(n);
    lv.owned.resize(n);
    lv.ever_read.resize(n);
    m_levels.push_back(std::move(lv));
}

void TileCache::set_wraps(const std::string& path, const std::string& wraps)
{
    const size_t comma = wraps.find(',');
    const auto ws = parse_wrap(wraps.substr(0, comma));
    const auto wt = parse_wrap(comma == std::string::npos ? wraps : wraps.substr(comma + 1));
    if (!ws || !wt)
        throw Error(path + ": unknown wrapmodes '" + detail::printable(wraps) + "'");
    m_wrap_s = *ws;
    m_wrap_t = *wt;
}

// A tile of blocks decoded into `out`: the blocks under it copied out of
// the level's rows, decoded as the format's 8-bit codes, or for half formats
// (bc6h) as floats (the edge tile's blocks past the level are not read).
bool TileCache::decode_block_tile(int l, int x, int xend, int y, int yend, void* out) const
{
    const BlockTexture& t = *m_reader->blocks;
    const StoredBlockLevel& level = t.levels[size_t(l)];
    const BlockFormatInfo& f = info(t.format);
    const int64_t cols = xend - x, rows = yend - y;
    const int64_t across = blocks_across(t.format, cols), down = blocks_down(t.format, rows);
    const int64_t level_row = blocks_across(t.format, level.width) * f.block_bytes;
    std::vector<uint8_t> tile_blocks(size_t(across * down * f.block_bytes));
    for (int64_t by = 0; by < down; ++by)
        std::copy_n(level.blocks.data() + (y / f.block_height + by) * level_row + x / f.block_width * f.block_bytes,
                    size_t(across * f.block_bytes), tile_blocks.data() + by * across * f.block_bytes);
    m_reader->block_bytes_read += tile_blocks.size();
    if (f.value_bytes == 1) {
        decode_blocks(t.format, tile_blocks.data(), cols, rows, m_tile_width * m_channels, static_cast<uint8_t*>(out),
                      t.srgb);
        return true;
    }
    std::vector<uint16_t> halves(size_t(m_tile_width * m_tile_height * m_channels));
    decode_blocks(t.format, tile_blocks.data(), cols, rows, m_tile_width * m_channels,
                  reinterpret_cast<uint8_t*>(halves.data()), t.srgb);
    float* values = static_cast<float*>(out);
    for (size_t i = 0; i < halves.size(); ++i) {
        half h;
        h.setBits(halves[i]);
        values[i] = float(h);
    }
    return true;
}

TileCache::TileCache(const std::string& path, const ColorConfig& colors, uint64_t max_bytes, int64_t max_memory)
    : m_path(path), m_colors(colors), m_max_bytes(max_bytes), m_reader(std::make_unique<Reader>())
{
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        throw Error(path + ": no such file");
    if (const auto format = format_for_path(path); format && info(*format).blocks) {
        open_blocks(path, max_memory);
        return;
    }
    detail::check_exr_headers(path);
    detail::check_stored_extent(path);
    m_reader->file = std::make_unique<CountingFile>(path);
    if (!m_reader->file->opened())
        throw Error(path + ": cannot open for reading");
    m_reader->input = OIIO::ImageInput::open(path, nullptr, m_reader->file.get());
    if (!m_reader->input)
        throw Error(path + ": not a texture OIIO can read: " + first_line(OIIO::geterror()));
    OIIO::ImageInput& in = *m_reader->input;
    const OIIO::ImageSpec spec0 = in.spec_dimensions(0, 0);
    const OIIO::ImageSpec& full = in.spec();
    if (spec0.tile_width <= 0 || spec0.tile_height <= 0)
        throw Error(path + ": not tiled (make a texture with mkmip first)");
    if (spec0.tile_depth > 1 || spec0.depth > 1)
        throw Error(path + ": volume textures are not supported");
    m_channels = spec0.nchannels;
    if (m_channels > sampler_max_channels)
        throw Error(path + ": " + std::to_string(m_channels) + " channels; texstrip samples at most " +
                    std::to_string(sampler_max_channels));
    m_alpha_channel = full.alpha_channel;
    m_tile_width = spec0.tile_width;
    m_tile_height = spec0.tile_height;
    m_reader->stored = spec0.format;

    const std::string wraps = full.get_string_attribute("wrapmodes");
    if (!wraps.empty())
        set_wraps(path, wraps);
    const PixelType type = detail::nearest_pixel_type(spec0.format);
    const std::string tag = full.get_string_attribute("oiio:ColorSpace");
    if (tag.empty())
        m_space = colors.resolve(info(type).is_integer ? "srgb" : "linear");
    else if (auto space = colors.from_tag(tag))
        m_space = *space;
    else
        throw Error(path + ": unknown colour space '" + detail::printable(tag) + "'");

    // Each level halves the one before (rounded down or up) to 1x1. OIIO 2.4
    // gives a single-level tiled TIFF's level 0 again for every level after
    // it: a level the size of the one before ends the pyramid.
    const auto halves = [](int64_t before, int64_t now) { return now == next_level_size(before) ||
                                                                 now == (before + 1) / 2; };
    for (int l = 0;; ++l) {
        const OIIO::ImageSpec s = in.spec_dimensions(0, l);
        if (s.width <= 0 || s.height <= 0)
            break;
        if (l > 0) {
            const Level& before = m_levels.back();
            if ((s.width == before.width && s.height == before.height) || (before.width == 1 && before.height == 1))
                break;
            if (!halves(before.width, s.width) || !halves(before.height, s.height))
                throw Error(path + ": level " + std::to_string(l) + " is " + std::to_string(s.width) + "x" +
                            std::to_string(s.height) + ", not half of level " + std::to_string(l - 1) + " (" +
                            std::to_string(before.width) + "x" + std::to_string(before.height) + ")");
        }
        if (s.tile_width != m_tile_width || s.tile_height != m_tile_height || s.nchannels != m_channels)
            throw Error(path + ": level " + std::to_string(l) + " has a different tile size or channel count");
        add_level(s.width, s.height);
    }
    if (m_levels.empty())
        throw Error(path + ": has no image");
}

TileCache::~TileCache() = default;

const float* TileCache::load(int l, int64_t tx, int64_t ty) const
{
    std::lock_guard lock(m_mutex);
    Level& lv = m_levels[size_t(l)];
    const size_t index = size_t(ty * lv.tiles_x + tx);
    if (const float* ready = lv.slots[index].data.load(std::memory_order_acquire))
        return ready;  // another thread read it first
    Reader& r = *m_reader;
    const int64_t texels = m_tile_width * m_tile_height;
    auto tile = std::make_unique<float[]>(size_t(texels * m_channels));
    const ImageView view{tile.get(), m_tile_width, m_tile_height, m_channels, m_channels, m_tile_width * m_channels};
    const int x = int(tx * m_tile_width), y = int(ty * m_tile_height);
    const int xend = int(std::min(lv.width, int64_t(x) + m_tile_width));
    const int yend = int(std::min(lv.height, int64_t(y) + m_tile_height));
    // Edge tiles land in the top-left of a whole tile; the rest is never read.
    const auto read = [&](OIIO::TypeDesc want, void* data) {
        if (r.blocks)
            return decode_block_tile(l, x, xend, y, yend, data);
        const OIIO::stride_t xstride = OIIO::stride_t(want.size()) * m_channels;
        return r.input->read_tiles(0, l, x, xend, y, yend, 0, 1, 0, m_channels, want, data, xstride,
                                   xstride * m_tile_width);
    };
    const PixelType type = detail::nearest_pixel_type(r.stored);
    bool ok;
    if (type == PixelType::UInt8 || type == PixelType::UInt16) {
        const int bits = type == PixelType::UInt8 ? 8 : 16;
        r.buffer.resize(size_t(texels * m_channels * (bits / 8)));
        const OIIO::TypeDesc want = bits == 8 ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::UINT16;
        ok = read(want, r.buffer.data());
        if (ok)
            m_colors.decode_codes(r.buffer.data(), bits, view, m_alpha_channel, m_space, 1);
    } else {
        ok = read(OIIO::TypeDesc::FLOAT, tile.get());
        if (ok)
            m_colors.to_linear(view, m_alpha_channel, m_space, type, 1);
    }
    if (!ok)
        throw Error(m_path + ": cannot read tile (" + std::to_string(x) + ", " + std::to_string(y) + ") of level " +
                    std::to_string(l) + ": " + (r.input ? first_line(r.input->geterror()) : std::string()));
    const float* data = tile.get();
    lv.owned[index] = std::move(tile);
    lv.ever_read[index] = true;
    lv.slots[index].data.store(data, std::memory_order_release);
    ++m_tiles_read;
    m_resident += uint64_t(texels * m_channels) * sizeof(float);
    m_peak = std::max(m_peak, m_resident);
    return data;
}

void TileCache::collect()
{
    std::lock_guard lock(m_mutex);
    if (m_resident > m_max_bytes) {
        // (pass last used, level, index), oldest first: an order that depends
        // only on what the passes touched.
        std::vector<std::tuple<uint64_t, int, size_t>> resident;
        for (size_t l = 0; l < m_levels.size(); ++l)
            for (size_t i = 0; i < m_levels[l].owned.size(); ++i)
                if (m_levels[l].owned[i])
                    resident.emplace_back(m_levels[l].slots[i].last_used.load(std::memory_order_relaxed), int(l), i);
        std::sort(resident.begin(), resident.end());
        const uint64_t tile_bytes = uint64_t(m_tile_width * m_tile_height * m_channels) * sizeof(float);
        for (const auto& [used, l, i] : resident) {
            if (m_resident <= m_max_bytes)
                break;
            Level& lv = m_levels[size_t(l)];
            lv.slots[i].data.store(nullptr, std::memory_order_relaxed);
            lv.owned[i].reset();
            m_resident -= tile_bytes;
            ++m_evictions;
        }
    }
    ++m_pass;
}

TileCacheStats TileCache::stats() const
{
    std::lock_guard lock(m_mutex);
    TileCacheStats s;
    s.tiles_read = m_tiles_read;
    for (const Level& lv : m_levels)
        s.tiles_in_file += uint64_t(lv.tiles_x * lv.tiles_y);
    s.bytes_read = m_reader->blocks ? m_reader->block_bytes_read : m_reader->file->bytes();
    s.peak_resident_bytes = m_peak;
    s.evictions = m_evictions;
    return s;
}

void TileCache::mark_read(std::vector<bool>& seen) const
{
    std::lock_guard lock(m_mutex);
    size_t i = 0;
    for (const Level& lv : m_levels)
        for (bool read : lv.ever_read) {
            if (i >= seen.size())
                seen.resize(i + 1);
            if (read)
                seen[i] = true;
            ++i;
        }
}

uint64_t TileCache::stored_tile_bytes() const
{
    if (m_reader->blocks) {
        const BlockFormatInfo& f = info(m_reader->blocks->format);
        return uint64_t(m_tile_width / f.block_width * (m_tile_height / f.block_height) * f.block_bytes);
    }
    return uint64_t(m_tile_width * m_tile_height * m_channels) * uint64_t(m_reader->stored.size());
}

std::vector<LevelTiles> TileCache::tiles_by_level(const std::vector<bool>& seen) const
{
    std::vector<LevelTiles> out;
    size_t i = 0;
    for (size_t l = 0; l < m_levels.size(); ++l) {
        const Level& lv = m_levels[l];
        LevelTiles t;
        t.level = int(l);
        t.width = lv.width;
        t.height = lv.height;
        t.tiles = uint64_t(lv.tiles_x * lv.tiles_y);
        for (uint64_t k = 0; k < t.tiles; ++k, ++i)
            t.touched += i < seen.size() && seen[i];
        out.push_back(t);
    }
    return out;
}

}  // namespace mip
