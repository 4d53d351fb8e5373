// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/block/block_format.h"

#include "core/enum_table.h"
#include "block/astc.h"
#include "mip/block/bc.h"
#include "mip/core/error.h"

#include <algorithm>
#include <cstring>

namespace mip {

static_assert(block_format_table.size() == 10, "one row per BlockFormat");

const BlockFormatInfo& info(BlockFormat format)
{
    if (const auto* row = detail::find_row(block_format_table, &BlockFormatInfo::format, format))
        return *row;
    MIP_UNREACHABLE("BlockFormat missing from block_format_table");
}

std::optional<BlockFormat> parse_block_format(std::string_view name)
{
    if (const auto* row = detail::find_by_name(block_format_table, name))
        return row->format;
    return std::nullopt;
}

std::string_view to_string(BlockFormat format) { return info(format).name; }

std::string encoded_block_format_names()
{
    std::string out;
    for (const BlockFormatInfo& f : block_format_table)
        if (f.encoded)
            out += (out.empty() ? "" : ", ") + std::string(f.name);
    return out;
}

int64_t block_level_bytes(BlockFormat format, int64_t width, int64_t height)
{
    return blocks_across(format, width) * blocks_down(format, height) * info(format).block_bytes;
}

std::string block_tile_problem(BlockFormat format, int64_t tile_width, int64_t tile_height)
{
    const BlockFormatInfo& f = info(format);
    if (tile_width % f.block_width == 0 && tile_height % f.block_height == 0)
        return "";
    return std::string(f.name) + " needs tiles in whole " + std::to_string(f.block_width) + "x" +
           std::to_string(f.block_height) + " blocks, not " + std::to_string(tile_width) + "x" +
           std::to_string(tile_height);
}

namespace {

void encode_one(BlockFormat format, const uint8_t* texels, int effort, uint8_t* out)
{
    uint16_t halves[48];
    switch (format) {
    case BlockFormat::BC1: encode_bc1(texels, out, effort); return;
    case BlockFormat::BC3: encode_bc3(texels, out, effort); return;
    case BlockFormat::BC4: encode_bc4(texels, out, effort); return;
    case BlockFormat::BC5: encode_bc5(texels, out, effort); return;
    case BlockFormat::BC6H:
        std::memcpy(halves, texels, sizeof halves);
        encode_bc6h(halves, out, effort);
        return;
    case BlockFormat::BC7: encode_bc7(texels, out, effort); return;
    case BlockFormat::None:
    case BlockFormat::BC2:
    case BlockFormat::ASTC4x4:
    case BlockFormat::ASTC8x8: break;
    }
    MIP_UNREACHABLE("BlockFormat without an encoder");
}

void decode_one(BlockFormat format, const uint8_t* block, uint8_t* texels)
{
    uint16_t halves[48];
    switch (format) {
    case BlockFormat::BC1: decode_bc1(block, texels); return;
    case BlockFormat::BC3: decode_bc3(block, texels); return;
    case BlockFormat::BC4: decode_bc4(block, texels); return;
    case BlockFormat::BC5: decode_bc5(block, texels); return;
    case BlockFormat::BC6H:
        decode_bc6h(block, halves);
        std::memcpy(texels, halves, sizeof halves);
        return;
    case BlockFormat::BC7: decode_bc7(block, texels); return;
    case BlockFormat::None:
    case BlockFormat::BC2:
    case BlockFormat::ASTC4x4:
    case BlockFormat::ASTC8x8: break;
    }
    MIP_UNREACHABLE("BlockFormat without a decoder");
}

}  // namespace

void encode_blocks(BlockFormat format, const uint8_t* texels, int64_t cols, int64_t rows, int64_t row_stride,
                   int effort, uint8_t* out, bool srgb)
{
    if (is_astc(format))
        return detail::encode_astc(format, texels, cols, rows, row_stride, effort, out, srgb);
    const BlockFormatInfo& f = info(format);
    const int n = f.channels * f.value_bytes;  // bytes a texel
    uint8_t block[16 * 6];
    for (int64_t by = 0; by < rows; by += 4)
        for (int64_t bx = 0; bx < cols; bx += 4) {
            for (int y = 0; y < 4; ++y) {
                const uint8_t* row = texels + std::min<int64_t>(by + y, rows - 1) * row_stride * f.value_bytes;
                for (int x = 0; x < 4; ++x)
                    std::copy_n(row + std::min<int64_t>(bx + x, cols - 1) * n, n, block + (y * 4 + x) * n);
            }
            encode_one(format, block, effort, out);
            out += f.block_bytes;
        }
}

void decode_blocks(BlockFormat format, const uint8_t* blocks, int64_t cols, int64_t rows, int64_t row_stride,
                   uint8_t* texels, bool srgb)
{
    if (is_astc(format))
        return detail::decode_astc(format, blocks, cols, rows, row_stride, texels, srgb);
    const BlockFormatInfo& f = info(format);
    const int n = f.channels * f.value_bytes;  // bytes a texel
    uint8_t block[16 * 6];
    for (int64_t by = 0; by < rows; by += 4)
        for (int64_t bx = 0; bx < cols; bx += 4) {
            decode_one(format, blocks, block);
            blocks += f.block_bytes;
            for (int64_t y = by; y < std::min<int64_t>(by + 4, rows); ++y)
                for (int64_t x = bx; x < std::min<int64_t>(bx + 4, cols); ++x)
                    std::copy_n(block + ((y - by) * 4 + (x - bx)) * n, n,
                                texels + y * row_stride * f.value_bytes + x * n);
        }
}

}  // namespace mip
