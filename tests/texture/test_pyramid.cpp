// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/texture/pyramid.h"

#include "reference.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace mip;

TEST(Pyramid, LevelSizesRoundDownToOne)
{
    using S = std::vector<std::pair<int64_t, int64_t>>;
    EXPECT_EQ(level_sizes(1, 1), (S{{1, 1}}));
    EXPECT_EQ(level_sizes(8, 2), (S{{8, 2}, {4, 1}, {2, 1}, {1, 1}}));
    EXPECT_EQ(level_sizes(1, 7), (S{{1, 7}, {1, 3}, {1, 1}}));
    EXPECT_EQ(level_sizes(500, 300),
              (S{{500, 300}, {250, 150}, {125, 75}, {62, 37}, {31, 18}, {15, 9}, {7, 4}, {3, 2}, {1, 1}}));
    EXPECT_EQ(level_sizes(65536, 1).size(), 17u);
}

TEST(Pyramid, TopIsOneByOneForEveryShape)
{
    for (auto [w, h] : std::vector<std::pair<int64_t, int64_t>>{{1, 1}, {1, 9}, {13, 1}, {7, 5}, {64, 64}, {100, 3}})
        for (const FilterInfo& f : filter_table) {
            const std::vector<Image> levels = build_pyramid(testutil::random_image(w, h, 3, 1), testutil::pyramid_options(f.kind));
            EXPECT_EQ(levels.back().width(), 1);
            EXPECT_EQ(levels.back().height(), 1);
            EXPECT_EQ(levels.size(), level_sizes(w, h).size());
            for (const Image& l : levels)
                for (size_t i = 0; i < l.size(); ++i)
                    ASSERT_TRUE(std::isfinite(l.data()[i]));
        }
}

TEST(Pyramid, ConstantStaysConstantInEveryLevel)
{
    for (const FilterInfo& f : filter_table)
        for (WrapMode w : {WrapMode::Clamp, WrapMode::Periodic, WrapMode::Mirror}) {
            Image img(37, 21, 1);
            for (size_t i = 0; i < img.size(); ++i)
                img.data()[i] = 0.3f;
            for (const Image& l : build_pyramid(std::move(img), testutil::pyramid_options(f.kind, w, w, 2)))
                for (size_t i = 0; i < l.size(); ++i)
                    ASSERT_NEAR(l.data()[i], 0.3f, 1e-6) << f.name;
        }
}

TEST(Pyramid, BoxAtOddSizesIsTheTrueAverage)
{
    // 3x3 -> 1x1 is the mean of all nine texels (maketx returns the centre one).
    Image img(3, 3, 1);
    double sum = 0;
    for (int64_t y = 0; y < 3; ++y)
        for (int64_t x = 0; x < 3; ++x) {
            img.at(x, y, 0) = float(x * 3 + y * y);
            sum += double(x * 3 + y * y);
        }
    const std::vector<Image> levels = build_pyramid(std::move(img), {});
    ASSERT_EQ(levels.size(), 2u);
    EXPECT_NEAR(levels[1].at(0, 0, 0), sum / 9.0, 1e-5);
}

TEST(Pyramid, BoxMeanSurvivesEveryLevelAtPowerOfTwoSizes)
{
    Image img = testutil::random_image(64, 16, 1, 2);
    double mean = 0;
    for (size_t i = 0; i < img.size(); ++i)
        mean += img.data()[i];
    mean /= double(img.size());
    for (const Image& l : build_pyramid(std::move(img), {})) {
        double m = 0;
        for (size_t i = 0; i < l.size(); ++i)
            m += l.data()[i];
        EXPECT_NEAR(m / double(l.size()), mean, 1e-6);
    }
}

TEST(Pyramid, PeriodicWrapCommutesWithCircularShift)
{
    // A tiling texture shifted by 2^k texels has level k shifted by one texel, at
    // every filter, when the pyramid wraps periodically: no seams at the borders.
    // With clamp it does not (that is maketx's seam).
    const int64_t n = 32, shift = 4;  // level 2 moves by one texel
    const Image base = testutil::random_image(n, n, 1, 42);
    Image shifted(n, n, 1);
    for (int64_t y = 0; y < n; ++y)
        for (int64_t x = 0; x < n; ++x)
            shifted.at((x + shift) % n, y, 0) = base.at(x, y, 0);
    for (const FilterInfo& f : filter_table) {
        const auto a = build_pyramid(base, testutil::pyramid_options(f.kind, WrapMode::Periodic, WrapMode::Periodic, 2));
        const auto b = build_pyramid(shifted, testutil::pyramid_options(f.kind, WrapMode::Periodic, WrapMode::Periodic, 2));
        const Image& la = a[2];
        const Image& lb = b[2];
        for (int64_t y = 0; y < la.height(); ++y) {
            for (int64_t x = 0; x < la.width(); ++x) {
                ASSERT_NEAR(lb.at((x + 1) % la.width(), y, 0), la.at(x, y, 0), 1e-5) << f.name;
            }
        }
        const auto c = build_pyramid(base, testutil::pyramid_options(f.kind, WrapMode::Clamp, WrapMode::Clamp, 2));
        const auto d = build_pyramid(shifted, testutil::pyramid_options(f.kind, WrapMode::Clamp, WrapMode::Clamp, 2));
        double worst = 0;
        for (int64_t y = 0; y < c[2].height(); ++y)
            for (int64_t x = 0; x < c[2].width(); ++x)
                worst = std::max(worst, double(std::abs(d[2].at((x + 1) % 8, y, 0) - c[2].at(x, y, 0))));
        if (f.kind != FilterKind::Box) {  // box at 2:1 never reaches across the border
            EXPECT_GT(worst, 1e-3) << f.name;
        }
    }
}

TEST(Pyramid, MatchesTheDoubleReferenceOnOddShapes)
{
    for (const FilterInfo& f : filter_table)
        for (const WrapInfo& w : wrap_table) {
            const Image img = testutil::random_image(23, 6, 2, 77);
            const auto mine = build_pyramid(img, testutil::pyramid_options(f.kind, w.mode, WrapMode::Mirror, 2));
            const auto theirs = ref::pyramid(testutil::to_ref(img), std::string(f.name), std::string(w.name), "mirror");
            ASSERT_EQ(mine.size(), theirs.size());
            for (size_t l = 0; l < mine.size(); ++l)
                for (size_t i = 0; i < mine[l].size(); ++i)
                    ASSERT_NEAR(mine[l].data()[i], theirs[l].px[i], 1e-5) << f.name << " " << w.name << " level " << l;
        }
}
