// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// The block formats mipkit encodes, as one table: each row has the format's
// name, its block size, how many channels its texels take, and the codes the
// containers store it under (DDS's legacy FourCC and DXGI format, Vulkan's
// VkFormat for KTX2, the Khronos data format's colour model). A region of
// texels (8-bit codes, or half floats for bc6h) is encoded to blocks in row
// order here, whatever the format.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace mip {

// None: uncompressed texels (mipmem's accounting of them).
enum class BlockFormat { None, BC1, BC2, BC3, BC4, BC5, BC6H, BC7, ASTC4x4, ASTC8x8 };

struct BlockFormatInfo {
    BlockFormat format;
    std::string_view name;
    int block_bytes;   // per block; 0 for None
    int block_width, block_height;
    bool encoded;      // mipkit encodes it (encode_blocks takes it)
    int channels;      // per texel given to encode_blocks: 4 (RGBA), 3 (RGB), 2 or 1
    int value_bytes;   // of each of those values: 1 (8-bit codes) or 2 (half floats)
    bool colour;       // stores colour, not data (vk_srgb says whether an sRGB variant exists)
    std::string_view description;
    std::string_view fourcc;          // DDS's legacy FourCC (UNORM only); empty: DX10 only
    uint32_t dxgi_unorm, dxgi_srgb;   // DXGI_FORMAT; 0: none (ASTC: KTX2 only)
    uint32_t vk_unorm, vk_srgb;       // VkFormat; 0: none
    uint8_t df_model;                 // KHR_DF_MODEL_*
};

inline constexpr std::array<BlockFormatInfo, 10> block_format_table{{
    {BlockFormat::None, "none", 0, 1, 1, false, 0, 1, false, "uncompressed", "", 0, 0, 0, 0, 0},
    {BlockFormat::BC1, "bc1", 8, 4, 4, true, 4, 1, true, "RGB, 4 bits a texel (DXT1); no alpha", "DXT1", 71, 72, 131, 132,
     128},
    {BlockFormat::BC2, "bc2", 16, 4, 4, false, 4, 1, true, "RGBA, 8 bits a texel (DXT3), 4-bit alpha", "DXT3", 74, 75,
     135, 136, 129},
    {BlockFormat::BC3, "bc3", 16, 4, 4, true, 4, 1, true, "RGBA, 8 bits a texel (DXT5): BC1's colour and BC4's alpha",
     "DXT5", 77, 78, 137, 138, 130},
    {BlockFormat::BC4, "bc4", 8, 4, 4, true, 1, 1, false, "one channel, 4 bits a texel (ATI1)", "ATI1", 80, 0, 139, 0,
     131},
    {BlockFormat::BC5, "bc5", 16, 4, 4, true, 2, 1, false, "two channels, 8 bits a texel (ATI2): normal maps' x and y",
     "ATI2", 83, 0, 141, 0, 132},
    {BlockFormat::BC6H, "bc6h", 16, 4, 4, true, 3, 2, true,
     "HDR RGB, 8 bits a texel: unsigned half floats (BC6H_UF16; DX10 only)", "", 95, 0, 143, 0, 133},
    {BlockFormat::BC7, "bc7", 16, 4, 4, true, 4, 1, true,
     "RGB or RGBA, 8 bits a texel: eight modes, up to three subsets a block", "", 98, 99, 145, 146, 134},
    {BlockFormat::ASTC4x4, "astc4x4", 16, 4, 4, true, 4, 1, true, "ASTC, RGBA, 8 bits a texel (libastcenc; KTX2 only)",
     "", 0, 0, 157, 158, 162},
    {BlockFormat::ASTC8x8, "astc8x8", 16, 8, 8, true, 4, 1, true, "ASTC, RGBA, 2 bits a texel (libastcenc; KTX2 only)",
     "", 0, 0, 171, 172, 162},
}};

const BlockFormatInfo& info(BlockFormat format);
std::optional<BlockFormat> parse_block_format(std::string_view name);
std::string_view to_string(BlockFormat format);
// The formats mipkit encodes, "bc1, bc3, bc4, bc5".
std::string encoded_block_format_names();

// The encoders' effort when the caller gives none.
inline constexpr int bc_default_effort = 50;

// --block-quality's named settings: the encoders' effort, 0 to 100.
struct BlockQualityPreset {
    std::string_view name;
    int effort;
};
inline constexpr std::array<BlockQualityPreset, 4> block_quality_presets{{
    {"fastest", 0}, {"fast", 25}, {"normal", 50}, {"best", 100}}};

// Blocks across (and down) a level `width` (`height`) texels wide (high).
inline int64_t blocks_across(BlockFormat format, int64_t width)
{
    return (width + info(format).block_width - 1) / info(format).block_width;
}
inline int64_t blocks_down(BlockFormat format, int64_t height)
{
    return (height + info(format).block_height - 1) / info(format).block_height;
}
int64_t block_level_bytes(BlockFormat format, int64_t width, int64_t height);
// "" when tiles of tile_width x tile_height hold whole blocks of the format,
// else what is wrong ("astc8x8 needs tiles in whole 8x8 blocks, not 60x60").
std::string block_tile_problem(BlockFormat format, int64_t tile_width, int64_t tile_height);

// cols x rows texels of info(format).channels values (8-bit codes, or half
// floats' bits in native order for bc6h: info(format).value_bytes each),
// rows row_stride values apart, to blocks in row order (blocks_across(format, cols) a row) in out. A
// block past the region's right or bottom edge repeats its last column or
// row. `srgb` says the texels are sRGB-encoded colour: ASTC's sRGB profile
// decodes differently (BCn blocks do not depend on it).
void encode_blocks(BlockFormat format, const uint8_t* texels, int64_t cols, int64_t rows, int64_t row_stride,
                   int effort, uint8_t* out, bool srgb = false);
// The inverse, into cols x rows texels of info(format).channels values
// (row_stride apart); the texels past the edges are dropped.
void decode_blocks(BlockFormat format, const uint8_t* blocks, int64_t cols, int64_t rows, int64_t row_stride,
                   uint8_t* texels, bool srgb = false);

// Whether a format is ASTC (encoded and decoded by libastcenc, whole regions
// at a time).
inline bool is_astc(BlockFormat format)
{
    return format == BlockFormat::ASTC4x4 || format == BlockFormat::ASTC8x8;
}

}  // namespace mip
