// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// What the block containers (DDS, KTX2) share: each tile of a level encoded
// to blocks on the writer's threads (its texels mapped to the format's
// channels first, and its error measured by decoding them again), the tiles'
// blocks placed in the level's block order on the caller's thread, and every
// level kept until the container writes its file. The bytes depend only on
// the levels' texels, never on the thread count.

#include "io/tile_queue.h"
#include "mip/block/block_format.h"
#include "mip/core/buffer.h"
#include "mip/texture/texture_writer.h"
#include "texture/texture_container.h"

#include <string>
#include <utility>
#include <vector>

namespace mip::detail {

// The efforts --target-psnr tries, in order.
inline const std::vector<int> target_ladder{0, 10, 25, 50, 75, 100};

struct BlockLevel {
    int64_t width = 0, height = 0;
    ByteBuffer blocks;  // block_level_bytes(format, width, height)
};

class BlockLevels {
public:
    // Throws mip::Error (naming shown_path) when the texture's channels do
    // not fit the format.
    BlockLevels(const ContainerOptions& options, const std::string& shown_path);
    BlockFormat format() const { return m_format; }
    TileCodec codec();
    void begin_level(int level, int64_t width, int64_t height);
    void end_level(int level);
    const std::vector<BlockLevel>& levels() const { return m_levels; }
    std::vector<BlockLevelStats> stats() const { return m_stats; }

private:
    void to_block_texels(const TileJob& job, uint8_t* out) const;
    int counted_channels() const;  // the format's channels that come from the texture
    void measure(TileJob& job, const uint8_t* texels, const uint8_t* blocks) const;

    BlockFormat m_format;
    int m_effort;
    int m_channels;     // the texture's
    int m_alpha;        // the texture's alpha channel, or -1
    int64_t m_tile_width;
    bool m_srgb;        // sRGB colour (ASTC's profile)
    double m_target;    // PSNR each tile must reach (the ladder's efforts in turn); 0: none
    float m_coverage;   // alpha-test threshold whose coverage is measured; 0: none
    std::array<float, 256> m_linear;  // a colour code's linear value
    std::vector<BlockLevel> m_levels;
    std::vector<BlockLevelStats> m_stats;
};

// Little-endian fields appended to a file's header.
void put32(std::vector<uint8_t>& out, uint32_t v);
void put64(std::vector<uint8_t>& out, uint64_t v);

// Writes the parts one after another to path (a temporary); throws
// mip::Error "SHOWN: cannot write: REASON".
void write_parts(const std::string& path, const std::string& shown_path,
                 const std::vector<std::pair<const uint8_t*, size_t>>& parts);

// Why a texture of these channels cannot be stored as `format` (options'
// alpha and normal_map say what they are), or "".
std::string block_channels_problem(BlockFormat format, int channels, int alpha_channel, bool normal_map);

}  // namespace mip::detail
