// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// A tile cache over one tiled, MIP-mapped texture file (a mkmip .tx or .exr,
// or a .dds or .ktx2 of blocks, decoded 64x64 texels at a time as a GPU
// would decode them): tiles are read through OpenImageIO only when a lookup first touches them,
// decoded once to linear float (the file's colour space, through the exact
// tables for 8- and 16-bit codes), and kept until the memory bound says
// otherwise.
//
// Concurrency and determinism: texel() may be called from many threads at once;
// a resident tile is found without a lock. Eviction happens only in collect(),
// which the caller invokes between passes while no thread is sampling (texstrip
// calls it after every band of rows). A tile's age is the pass that last used
// it, so which tiles are evicted, and so tiles_read, depends only on what the
// passes touch, not on the thread count or the scheduling. The bound is checked
// at collect(): one pass may hold more than it while it runs.
//
// bytes_read counts what OpenImageIO read from the file (headers, offset tables
// and the compressed tiles), through a counting I/O proxy.

#include "mip/color/color.h"
#include "mip/core/wrap.h"

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace mip {

struct TileCacheStats {
    uint64_t tiles_read = 0;     // tile reads, counting re-reads after eviction
    uint64_t tiles_in_file = 0;  // all levels
    uint64_t bytes_read = 0;     // from the file, as stored
    uint64_t peak_resident_bytes = 0;  // decoded tiles held at once, at most
    uint64_t evictions = 0;
};

// One level's share of the tiles some render touched.
struct LevelTiles {
    int level = 0;
    int64_t width = 0, height = 0;
    uint64_t tiles = 0;    // in the file
    uint64_t touched = 0;  // read at least once
};

class TileCache {
public:
    // Opens `path` (headers only; a DDS or KTX2 file's blocks are read whole,
    // refused first when its level 0 at float is over max_memory, 0 for the
    // default cap). Throws mip::Error("PATH: ...") for a file that is not a
    // tiled image OIIO can read, or whose colour space is unknown. max_bytes
    // bounds the decoded tiles kept.
    TileCache(const std::string& path, const ColorConfig& colors, uint64_t max_bytes, int64_t max_memory = 0);
    ~TileCache();
    TileCache(const TileCache&) = delete;
    TileCache& operator=(const TileCache&) = delete;

    const std::string& path() const { return m_path; }
    int levels() const { return int(m_levels.size()); }
    int64_t width(int l) const { return m_levels[size_t(l)].width; }
    int64_t height(int l) const { return m_levels[size_t(l)].height; }
    int channels() const { return m_channels; }
    int alpha_channel() const { return m_alpha_channel; }
    int64_t tile_width() const { return m_tile_width; }
    int64_t tile_height() const { return m_tile_height; }
    // From the file's "wrapmodes" attribute; periodic when it has none.
    WrapMode wrap_s() const { return m_wrap_s; }
    WrapMode wrap_t() const { return m_wrap_t; }
    const ColorSpace& colorspace() const { return m_space; }
    // Bytes of one tile as the file stores its texels (all channels): what a
    // renderer's cache holds per tile in the file's own type.
    uint64_t stored_tile_bytes() const;

    // Texel (x, y) of level l, linear float, channels() values. x, y in range.
    const float* texel(int l, int64_t x, int64_t y) const
    {
        const Level& lv = m_levels[size_t(l)];
        const int64_t tx = x / m_tile_width, ty = y / m_tile_height;
        Slot& slot = lv.slots[size_t(ty * lv.tiles_x + tx)];
        const float* data = slot.data.load(std::memory_order_acquire);
        if (!data)
            data = load(l, tx, ty);
        if (slot.last_used.load(std::memory_order_relaxed) != m_pass)
            slot.last_used.store(m_pass, std::memory_order_relaxed);
        return data + ((y - ty * m_tile_height) * m_tile_width + (x - tx * m_tile_width)) * m_channels;
    }

    // Between passes, with no thread inside texel(): evicts the least recently
    // used tiles (oldest pass first, then level and position) until the decoded
    // tiles fit the bound, and starts the next pass.
    void collect();

    TileCacheStats stats() const;
    // Marks, in `seen` (one flag per tile of the file, level by level, rows of
    // tiles top to bottom), every tile this cache has read.
    void mark_read(std::vector<bool>& seen) const;
    // `seen` (as mark_read leaves it, possibly for several caches of this file)
    // counted level by level.
    std::vector<LevelTiles> tiles_by_level(const std::vector<bool>& seen) const;

private:
    struct Slot {
        std::atomic<const float*> data{nullptr};
        std::atomic<uint64_t> last_used{0};
    };
    struct Level {
        int64_t width = 0, height = 0;
        int64_t tiles_x = 0, tiles_y = 0;
        std::unique_ptr<Slot[]> slots;
        std::vector<std::unique_ptr<float[]>> owned;  // by slot index
        std::vector<bool> ever_read;                  // by slot index
    };
    struct Reader;

    const float* load(int l, int64_t tx, int64_t ty) const;
    void open_blocks(const std::string& path, int64_t max_memory);
    void add_level(int64_t width, int64_t height);
    void set_wraps(const std::string& path, const std::string& wraps);
    bool decode_block_tile(int l, int x, int xend, int y, int yend, void* out) const;

    std::string m_path;
    const ColorConfig& m_colors;
    ColorSpace m_space;
    uint64_t m_max_bytes;
    int m_channels = 0;
    int m_alpha_channel = -1;
    int64_t m_tile_width = 0, m_tile_height = 0;
    WrapMode m_wrap_s = WrapMode::Periodic, m_wrap_t = WrapMode::Periodic;
    mutable std::vector<Level> m_levels;
    uint64_t m_pass = 1;

    mutable std::mutex m_mutex;  // guards the reader, owned tiles and counters
    std::unique_ptr<Reader> m_reader;
    mutable uint64_t m_tiles_read = 0, m_resident = 0, m_peak = 0, m_evictions = 0;
};

}  // namespace mip
