// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// UDIM sets filtered as one surface: a set cut from one image has that
// image's levels, cut the same way; tiles converted one by one do not; a
// tile's levels change only where the reach says its texels go.

#include "mip/core/error.h"
#include "mip/texture/pyramid.h"
#include "mip/texture/udim.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace mip;

namespace {

// Tile (u, v) of a whole image of cols x rows tiles of size t: v counts up
// from the bottom row, as UDIMs do.
Image cut(const Image& whole, int u, int v, int rows, int64_t tw, int64_t th)
{
    Image tile(tw, th, whole.channels());
    const int64_t x0 = u * tw, y0 = (rows - 1 - v) * th;
    for (int64_t y = 0; y < th; ++y)
        for (int64_t x = 0; x < tw; ++x)
            for (int c = 0; c < whole.channels(); ++c)
                tile.at(x, y, c) = whole.at(x0 + x, y0 + y, c);
    return tile;
}

double largest_difference(const Image& a, const Image& b)
{
    EXPECT_EQ(a.size(), b.size());
    double worst = 0;
    for (size_t i = 0; i < std::min(a.size(), b.size()); ++i)
        worst = std::max(worst, double(std::abs(a.data()[i] - b.data()[i])));
    return worst;
}

}  // namespace

TEST(Udim, NumbersAndNames)
{
    EXPECT_EQ(udim_column(1001), 0);
    EXPECT_EQ(udim_row(1001), 0);
    EXPECT_EQ(udim_column(1010), 9);
    EXPECT_EQ(udim_row(1011), 1);
    EXPECT_EQ(udim_column(1000), std::nullopt);
    EXPECT_EQ(udim_in_name("/a/1999/tex.1002.png"), 1002);
    EXPECT_EQ(udim_in_name("tex_1013.exr"), 1013);
    EXPECT_EQ(udim_in_name("tex.10021.png"), std::nullopt);
    EXPECT_EQ(udim_in_name("tex.0999.png"), std::nullopt);
    EXPECT_EQ(udim_in_name("2024.tex.1003.tif"), 1003);  // the last one
}

TEST(Udim, ASetCutFromOneImageHasItsLevels)
{
    // 3 x 2 tiles of 32x32 cut from a 96x64 image: every level of every tile
    // is the same region of the whole image's level, for filters wider than
    // a texel and every wrap of the set's outer edges.
    const int cols = 3, rows = 2, t = 32;
    const Image whole = testutil::random_image(cols * t, rows * t, 3, 7, 0.0f, 4.0f);
    for (FilterKind filter : {FilterKind::Lanczos3, FilterKind::Mitchell, FilterKind::Box})
        for (WrapMode wrap : {WrapMode::Clamp, WrapMode::Periodic, WrapMode::Black, WrapMode::Mirror}) {
            PyramidOptions options;
            options.filter = filter;
            options.wrap_s = options.wrap_t = wrap;
            options.threads = 2;
            const std::vector<Image> reference = build_pyramid(Image(whole), options);
            std::vector<Image> keep;
            std::vector<UdimTile> tiles;
            for (int v = 0; v < rows; ++v)
                for (int u = 0; u < cols; ++u)
                    keep.push_back(cut(whole, u, v, rows, t, t));
            for (size_t i = 0; i < keep.size(); ++i)
                tiles.push_back({int(1001 + i % cols + 10 * (i / cols)), keep[i].view()});
            const std::vector<std::vector<Image>> set = build_udim_pyramids(tiles, options);
            ASSERT_EQ(set.size(), tiles.size());
            for (size_t i = 0; i < tiles.size(); ++i) {
                ASSERT_EQ(set[i].size(), level_sizes(t, t).size() - 1);
                for (size_t k = 0; k < set[i].size(); ++k) {
                    const Image& level = set[i][k];
                    const Image expected =
                        cut(reference[k + 1], int(i % cols), int(i / cols), rows, level.width(), level.height());
                    EXPECT_LT(largest_difference(level, expected), 1e-6)
                        << to_string(filter) << " " << to_string(wrap) << " tile " << tiles[i].udim << " level "
                        << k + 1;
                }
            }
        }
}

TEST(Udim, TilesConvertedOneByOneOpenSeams)
{
    // The same tiles, each filtered alone with clamp (maketx's way): they
    // differ from the whole image's levels along every shared edge.
    const int cols = 2, rows = 1, t = 32;
    const Image whole = testutil::random_image(cols * t, rows * t, 1, 3, 0.0f, 1.0f);
    PyramidOptions options;
    options.filter = FilterKind::Lanczos3;
    const std::vector<Image> reference = build_pyramid(Image(whole), options);
    const std::vector<Image> alone = build_pyramid(cut(whole, 0, 0, rows, t, t), options);
    EXPECT_GT(largest_difference(alone[1], cut(reference[1], 0, 0, rows, t / 2, t / 2)), 1e-3);
}

TEST(Udim, ATilesChangeReachesNoFurtherThanTheReach)
{
    // A row of eight tiles of 16x16 and a second row above; change tile 1001:
    // the tiles within udim_reach may change, every other one keeps every bit.
    const int t = 16;
    for (FilterKind filter : {FilterKind::Lanczos3, FilterKind::Mitchell, FilterKind::Box}) {
        PyramidOptions options;
        options.filter = filter;
        std::vector<Image> keep;
        std::vector<int> udims;
        for (int v = 0; v < 2; ++v)
            for (int u = 0; u < 8; ++u) {
                keep.push_back(testutil::random_image(t, t, 1, uint32_t(100 + 8 * v + u)));
                udims.push_back(1001 + u + 10 * v);
            }
        const auto build = [&] {
            std::vector<UdimTile> tiles;
            for (size_t i = 0; i < keep.size(); ++i)
                tiles.push_back({udims[i], keep[i].view()});
            return build_udim_pyramids(tiles, options);
        };
        const auto before = build();
        keep[0].at(3, 5, 0) += 10.0f;
        const auto after = build();
        const UdimReach reach = udim_reach(t, t, options);
        if (filter == FilterKind::Box) {
            EXPECT_EQ(reach.columns, 0);
        }
        for (size_t i = 0; i < keep.size(); ++i) {
            const int du = *udim_column(udims[i]), dv = *udim_row(udims[i]);
            bool same = true;
            for (size_t k = 0; k < before[i].size(); ++k)
                same = same && largest_difference(before[i][k], after[i][k]) == 0;
            if (du > reach.columns || dv > reach.rows) {
                EXPECT_TRUE(same) << to_string(filter) << " tile " << udims[i] << " beyond the reach " << reach.columns;
            }
            if (i == 0 || (filter != FilterKind::Box && du <= 1 && dv <= 1)) {
                EXPECT_FALSE(same) << to_string(filter) << " tile " << udims[i];
            }
        }
    }
}

TEST(Udim, ABadSetIsRefused)
{
    const Image a(8, 8, 3), b(8, 4, 3);
    EXPECT_THROW(build_udim_pyramids({{1001, a.view()}, {1002, b.view()}}, {}), UsageError);
    EXPECT_THROW(build_udim_pyramids({{1001, a.view()}, {1001, a.view()}}, {}), UsageError);
    EXPECT_THROW(build_udim_pyramids({{999, a.view()}}, {}), UsageError);
}
