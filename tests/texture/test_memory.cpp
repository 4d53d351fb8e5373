// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/texture/memory.h"

#include "mip/io/image_io.h"
#include "mip/jobs/make_texture.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <limits>

using namespace mip;

TEST(Memory, SquarePowerOfTwoPyramidClosedForm)
{
    // (4^(k+1) - 1) / 3 texels for a 2^k square pyramid.
    for (int k = 0; k <= 15; ++k) {
        const uint64_t n = uint64_t(1) << k;
        const MemoryReport r = account(pyramid_shapes(n, n, false), {4, 0, 0, BlockFormat::None});
        const uint64_t texels = ((uint64_t(1) << (2 * (k + 1))) - 1) / 3;
        EXPECT_EQ(r.levels.size(), size_t(k + 1));
        EXPECT_EQ(r.total_texels, texels) << k;
        EXPECT_EQ(r.total_bytes, 4 * texels);
        EXPECT_EQ(r.level0_bytes, 4 * n * n);
        EXPECT_NEAR(r.overhead, double(texels) / double(n * n) - 1.0, 1e-15);
    }
}

TEST(Memory, FullRipmapClosedForm)
{
    // (2^(k+1) - 1)^2 texels for a 2^k square ripmap.
    for (int k = 0; k <= 12; ++k) {
        const uint64_t n = uint64_t(1) << k;
        const MemoryReport r = account(pyramid_shapes(n, n, true), {1, 0, 0, BlockFormat::None});
        const uint64_t side = (uint64_t(2) << k) - 1;
        EXPECT_EQ(r.total_texels, side * side) << k;
        EXPECT_EQ(r.levels.size(), size_t((k + 1) * (k + 1)));
    }
}

TEST(Memory, HandCountedNonPowerOfTwo)
{
    // 5x3: 5x3, 2x1, 1x1 -> 15 + 2 + 1 texels.
    const auto shapes = pyramid_shapes(5, 3, false);
    ASSERT_EQ(shapes.size(), 3u);
    EXPECT_EQ(shapes[1].width, 2u);
    EXPECT_EQ(shapes[1].height, 1u);
    EXPECT_EQ(account(shapes, {3, 0, 0, BlockFormat::None}).total_bytes, 18u * 3u);
    // 1x7 (1xN): 1x7, 1x3, 1x1.
    EXPECT_EQ(account(pyramid_shapes(1, 7, false), {1, 0, 0, BlockFormat::None}).total_texels, 11u);
    // --levels 2 stops early.
    EXPECT_EQ(pyramid_shapes(64, 64, false, 2).size(), 2u);
}

TEST(Memory, HandCountedTiles)
{
    // A 65x65 level in 64x64 tiles occupies four tiles: 4 x 4096 texels.
    const MemoryReport r = account({{65, 65, 0, 0}}, {1, 64, 64, BlockFormat::None});
    EXPECT_EQ(r.levels[0].texels, 4225u);
    EXPECT_EQ(r.levels[0].tiles, 4u);
    EXPECT_EQ(r.levels[0].padded_bytes, 4u * 4096u);
    // 100x30 RGBA8 in 32x16 tiles: 4 x 2 tiles of 2048 bytes.
    const MemoryReport t = account({{100, 30, 0, 0}}, {4, 32, 16, BlockFormat::None});
    EXPECT_EQ(t.levels[0].tiles, 8u);
    EXPECT_EQ(t.levels[0].padded_bytes, 8u * 32u * 16u * 4u);
}

TEST(Memory, HandCountedBlocks)
{
    // BC1: 8 bytes per 4x4 block. A 2x2 level still costs a whole block.
    const MemoryReport two = account({{2, 2, 0, 0}}, {4, 0, 0, BlockFormat::BC1});
    EXPECT_EQ(two.levels[0].bytes, 2u);  // 4 texels at half a byte each
    EXPECT_EQ(two.levels[0].padded_bytes, 8u);
    // BC7 16 bytes per block; 10x6 -> 3x2 blocks.
    const MemoryReport odd = account({{10, 6, 0, 0}}, {4, 0, 0, BlockFormat::BC7});
    EXPECT_EQ(odd.levels[0].padded_bytes, 6u * 16u);
    EXPECT_EQ(odd.levels[0].bytes, 60u);
    // 4096^2 BC7 pyramid: one byte per texel, the tail padded to blocks:
    // levels 2x2 and 1x1 each take one 16-byte block (4 and 1 nominal bytes).
    const MemoryReport bc7 = account(pyramid_shapes(4096, 4096, false), {4, 0, 0, BlockFormat::BC7});
    EXPECT_EQ(bc7.total_bytes, 22369621u);
    EXPECT_EQ(bc7.total_padded_bytes, 22369621u - 4u - 1u + 16u + 16u);
    for (const BlockFormatInfo& b : block_format_table)
        EXPECT_EQ(parse_block_format(b.name), b.format);
    EXPECT_EQ(info(BlockFormat::BC4).block_bytes, 8);
    EXPECT_EQ(info(BlockFormat::BC6H).block_bytes, 16);
    EXPECT_THROW(account({{8, 8, 0, 0}}, {4, 6, 8, BlockFormat::BC1}), UsageError);
}

TEST(Memory, OverflowIsAnErrorNotAWrap)
{
    EXPECT_THROW(account(pyramid_shapes(uint64_t(1) << 32, uint64_t(1) << 32, false), {16, 0, 0, BlockFormat::None}),
                 Error);
    EXPECT_THROW(checked_mul(std::numeric_limits<uint64_t>::max(), 2), Error);
    EXPECT_THROW(checked_add(std::numeric_limits<uint64_t>::max(), 1), Error);
    EXPECT_EQ(checked_mul(uint64_t(1) << 31, uint64_t(1) << 32), uint64_t(1) << 63);
    EXPECT_THROW(pyramid_shapes(0, 4, false), UsageError);
}

TEST(Memory, FilesWrittenByMkmip)
{
    namespace fs = std::filesystem;
    fs::create_directories(testutil::scratch_dir());
    MakeTextureOptions job;
    job.input = testutil::data_dir() + "/photo_500.png";
    job.output = testutil::scratch_dir() + "/mem.tx";
    job.tile_width = 64;
    job.tile_height = 32;
    make_texture(job);
    const TextureHeader h = read_texture_header(job.output);
    EXPECT_EQ(h.channels, 3);
    EXPECT_EQ(h.pixel_bytes, 3u);
    EXPECT_EQ(h.tile_width, 64u);
    EXPECT_EQ(h.tile_height, 32u);
    ASSERT_EQ(h.level_sizes.size(), 9u);
    EXPECT_EQ(h.file_bytes, fs::file_size(job.output));
    std::vector<LevelShape> shapes;
    for (auto [w, hh] : h.level_sizes)
        shapes.push_back({w, hh, 0, 0});
    const MemoryReport r = account(shapes, {h.pixel_bytes, h.tile_width, h.tile_height, BlockFormat::None});
    // Hand count: 500,250,125,62,31,15,7,3,1 squared texels.
    EXPECT_EQ(r.total_texels, 250000u + 62500u + 15625u + 3844u + 961u + 225u + 49u + 9u + 1u);
    // Tiles: ceil(w/64) x ceil(w/32) per level: 8x16, 4x8, 2x4, 1x2, then 1 each.
    EXPECT_EQ(r.total_tiles, 128u + 32u + 8u + 2u + 5u);
    EXPECT_EQ(r.total_padded_bytes, r.total_tiles * 64u * 32u * 3u);
    EXPECT_THROW(read_texture_header(testutil::data_dir() + "/README.md"), Error);
}

TEST(Memory, JsonHasTheDocumentedKeys)
{
    const MemoryReport r = account(pyramid_shapes(8, 4, false), {4, 0, 0, BlockFormat::None});
    const Json j = parse_json(to_json(r, false).dump(2));
    ASSERT_EQ(j.at("levels").size(), 4u);
    const Json& l1 = j.at("levels")[1];
    for (const char* key : {"level", "width", "height", "texels", "bytes", "tiles", "padded_bytes"})
        EXPECT_TRUE(l1.contains(key)) << key;
    EXPECT_EQ(l1.at("width").get<int64_t>(), 4);
    EXPECT_EQ(l1.at("height").get<int64_t>(), 2);
    EXPECT_EQ(j.at("level0_bytes").get<int64_t>(), 128);
    EXPECT_EQ(j.at("total_bytes").get<int64_t>(), 128 + 32 + 8 + 4);
    EXPECT_EQ(j.at("total_padded_bytes").get<int64_t>(), 172);
    EXPECT_DOUBLE_EQ(j.at("overhead").get<double>(), 172.0 / 128.0 - 1.0);
}
