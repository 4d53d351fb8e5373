// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Exact memory accounting of MIP pyramids and ripmaps: texels, bytes, tiles and
// the bytes whole tiles (or whole 4x4 compression blocks) really occupy. All
// arithmetic is checked 64-bit: an overflow throws mip::Error, it never wraps.
//
// Level sizes are mkmip's: max(1, floor(n/2)) per axis down to 1x1. A ripmap has
// every pair (max(1, w >> i), max(1, h >> j)). Overhead is total bytes / level-0
// bytes - 1 (1/3 for a square power-of-two pyramid in the limit, untiled).

#include "mip/block/block_format.h"
#include "mip/core/error.h"
#include "mip/core/json.h"
#include "mip/core/pixel_type.h"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mip {

// Throws mip::Error("... overflows ...") instead of wrapping.
uint64_t checked_add(uint64_t a, uint64_t b);
uint64_t checked_mul(uint64_t a, uint64_t b);


struct LevelShape {
    uint64_t width = 0;
    uint64_t height = 0;
    int level_x = 0;  // ripmap indices; both equal the MIP level for pyramids
    int level_y = 0;
};

struct StorageOptions {
    uint64_t pixel_bytes = 4;   // bytes per texel (all channels), uncompressed
    uint64_t tile_width = 0;    // 0: untiled
    uint64_t tile_height = 0;
    BlockFormat block = BlockFormat::None;  // replaces pixel_bytes when set
};

struct LevelCost {
    LevelShape shape;
    uint64_t texels = 0;
    uint64_t bytes = 0;         // texels x pixel bytes; for blocks, texels x block bytes / 16
    uint64_t tiles = 0;         // 0 when untiled
    uint64_t padded_bytes = 0;  // whole tiles, or whole blocks
};

struct MemoryReport {
    std::vector<LevelCost> levels;
    uint64_t level0_bytes = 0;
    uint64_t total_texels = 0;
    uint64_t total_bytes = 0;
    uint64_t total_tiles = 0;
    uint64_t total_padded_bytes = 0;
    double overhead = 0;  // total_bytes / level0_bytes - 1
};

// Level shapes of a pyramid (ripmap: all pairs), at most max_levels per axis
// (0: down to 1). Throws mip::UsageError for empty sizes.
std::vector<LevelShape> pyramid_shapes(uint64_t width, uint64_t height, bool ripmap, int max_levels = 0);

// The cost of storing the given levels. Throws mip::UsageError for tiles that do
// not hold whole blocks, mip::Error on overflow.
MemoryReport account(const std::vector<LevelShape>& levels, const StorageOptions& storage);

// A texture of a size (mipmem --size): its pyramid (or ripmap) of `channels`
// channels of `data_type` per texel, stored as `storage` says (its pixel_bytes
// is replaced by channels x the type's size).
struct TextureShape {
    uint64_t width = 0, height = 0;
    int channels = 4;
    PixelType data_type = PixelType::UInt8;
    bool ripmap = false;
    int max_levels = 0;  // per axis; 0: down to 1
};
// Throws mip::UsageError for empty sizes or channels, mip::Error("WxH: ...") on overflow.
MemoryReport account(const TextureShape& texture, StorageOptions storage);

// {"levels": [{"level", "width", "height", "texels", "bytes", "tiles",
// "padded_bytes"} ...], "level0_bytes", "total_bytes", "total_padded_bytes",
// "overhead"}; ripmap levels also carry "level_x" and "level_y".
Json to_json(const MemoryReport& report, bool ripmap);

// The human table: one row per level (size, texels, bytes, tiles, padded bytes,
// cumulative share of the total bytes) and the totals.
std::string format_table(const MemoryReport& report, bool ripmap);

}  // namespace mip
