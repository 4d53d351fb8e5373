// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/resample/axis_weights.h"
#include "mip/core/error.h"

#include "reference.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

using namespace mip;

namespace {

const std::vector<std::pair<int64_t, int64_t>> sizes = {
    {1, 1}, {2, 1}, {3, 1}, {5, 2}, {7, 3}, {4, 2}, {9, 4}, {500, 250}, {513, 256},
    {3, 7}, {4, 9}, {1, 5}, {10, 10}, {65536, 1}, {1000, 3},
};

}  // namespace

TEST(AxisWeights, UnwrappedWeightsSumToOneAndStayInsideTheSupport)
{
    for (const FilterInfo& f : filter_table)
        for (auto [n, m] : sizes) {
            const double r = double(n) / double(m), s = std::max(1.0, r);
            for (int64_t i = 0; i < m; i += std::max<int64_t>(1, m / 7)) {
                double sum = 0;
                const double c = (double(i) + 0.5) * r;
                for (const KernelTap& t : kernel_taps(n, m, i, f.kind)) {
                    sum += t.weight;
                    const double d = std::abs(double(t.index) + 0.5 - c);
                    if (f.kind == FilterKind::Box)
                        EXPECT_LT(d, 0.5 * s + 0.5) << f.name;
                    else
                        EXPECT_LT(d, f.radius * s) << f.name << " " << n << "->" << m;
                }
                EXPECT_NEAR(sum, 1.0, 1e-12) << f.name << " " << n << "->" << m << " i=" << i;
            }
        }
}

TEST(AxisWeights, PlansMatchTheIndependentReference)
{
    for (const FilterInfo& f : filter_table)
        for (const WrapInfo& w : wrap_table)
            for (auto [n, m] : sizes) {
                if (n > 2000)
                    continue;
                const AxisWeights plan(n, m, f.kind, w.mode);
                for (int64_t i = 0; i < m; ++i) {
                    std::map<int64_t, double> mine, theirs;
                    for (int64_t k = plan.begin(i); k < plan.end(i); ++k) {
                        ASSERT_GE(plan.indices()[k], 0);
                        ASSERT_LT(plan.indices()[k], n);
                        mine[plan.indices()[k]] += plan.weights()[k];
                    }
                    for (auto [j, wt] : ref::weights(n, m, i, std::string(f.name), std::string(w.name)))
                        theirs[j] += wt;
                    ASSERT_EQ(mine.size(), theirs.size()) << f.name << " " << w.name << " " << n << "->" << m;
                    for (auto [j, wt] : theirs)
                        EXPECT_NEAR(mine[j], wt, 2e-7) << f.name << " " << w.name << " j=" << j;
                }
            }
}

TEST(AxisWeights, NonBlackWrapsKeepUnitSum)
{
    for (const FilterInfo& f : filter_table)
        for (WrapMode w : {WrapMode::Clamp, WrapMode::Periodic, WrapMode::Mirror})
            for (auto [n, m] : sizes) {
                const AxisWeights plan(n, m, f.kind, w);
                for (int64_t i = 0; i < m; ++i) {
                    double sum = 0;
                    for (int64_t k = plan.begin(i); k < plan.end(i); ++k)
                        sum += plan.weights()[k];
                    EXPECT_NEAR(sum, 1.0, 1e-5) << f.name;
                }
            }
}

TEST(AxisWeights, BoxIsExactAreaAtOddSizes)
{
    // 3 -> 1: every texel a third (maketx takes one bilinear tap: the centre).
    const AxisWeights three(3, 1, FilterKind::Box, WrapMode::Clamp);
    ASSERT_EQ(three.end(0) - three.begin(0), 3);
    for (int k = 0; k < 3; ++k)
        EXPECT_FLOAT_EQ(three.weights()[k], 1.0f / 3.0f);
    // 5 -> 2: output 0 covers [0, 2.5): pixels 0, 1 whole and half of pixel 2.
    const AxisWeights five(5, 2, FilterKind::Box, WrapMode::Clamp);
    ASSERT_EQ(five.end(0) - five.begin(0), 3);
    EXPECT_FLOAT_EQ(five.weights()[0], 0.4f);
    EXPECT_FLOAT_EQ(five.weights()[1], 0.4f);
    EXPECT_FLOAT_EQ(five.weights()[2], 0.2f);
    EXPECT_EQ(five.indices()[2], 2);
}

TEST(AxisWeights, WrapIndices)
{
    EXPECT_EQ(wrap_index(WrapMode::Clamp, -3, 5), 0);
    EXPECT_EQ(wrap_index(WrapMode::Clamp, 7, 5), 4);
    EXPECT_EQ(wrap_index(WrapMode::Periodic, -1, 5), 4);
    EXPECT_EQ(wrap_index(WrapMode::Periodic, 12, 5), 2);
    EXPECT_EQ(wrap_index(WrapMode::Mirror, -1, 3), 0);
    EXPECT_EQ(wrap_index(WrapMode::Mirror, -2, 3), 1);
    EXPECT_EQ(wrap_index(WrapMode::Mirror, 3, 3), 2);
    EXPECT_EQ(wrap_index(WrapMode::Mirror, 4, 3), 1);
    EXPECT_EQ(wrap_index(WrapMode::Mirror, 6, 3), 0);  // 2n - 6 - 1 = -1 -> 0
    EXPECT_EQ(wrap_index(WrapMode::Mirror, -7, 1), 0);
    EXPECT_EQ(wrap_index(WrapMode::Black, -1, 3), -1);
    EXPECT_EQ(wrap_index(WrapMode::Black, 3, 3), -1);
}

TEST(AxisWeights, BlackDropsOutsideTapsWithoutRenormalising)
{
    // Triangle 4 -> 2: output 0 (centre 1) has taps -1..2 with 0.125 0.375 0.375 0.125.
    const AxisWeights plan(4, 2, FilterKind::Triangle, WrapMode::Black);
    double sum = 0;
    for (int64_t k = plan.begin(0); k < plan.end(0); ++k)
        sum += plan.weights()[k];
    EXPECT_NEAR(sum, 0.875, 1e-7);
}

TEST(AxisWeights, EmptySizesAreRejected)
{
    EXPECT_THROW(AxisWeights(0, 1, FilterKind::Box, WrapMode::Clamp), Error);
    EXPECT_THROW(AxisWeights(4, 0, FilterKind::Box, WrapMode::Clamp), Error);
}

// run_starts: the first input of each output whose taps read consecutive
// inputs, else -1, by the definition; and where a 2:1 Lanczos-3 plan has them.
TEST(AxisWeights, RunStartsMarkConsecutiveTaps)
{
    for (WrapMode wrap : {WrapMode::Clamp, WrapMode::Periodic, WrapMode::Mirror, WrapMode::Black})
        for (auto [n, m] : std::vector<std::pair<int64_t, int64_t>>{{16, 8}, {64, 23}, {23, 64}, {5, 1}, {1, 1}}) {
            const AxisWeights w(n, m, FilterKind::Lanczos3, wrap);
            for (int64_t i = 0; i < m; ++i) {
                bool consecutive = w.begin(i) < w.end(i);
                for (int64_t k = w.begin(i); k < w.end(i); ++k)
                    consecutive = consecutive && w.indices()[k] == w.indices()[w.begin(i)] + (k - w.begin(i));
                EXPECT_EQ(w.run_starts()[i], consecutive ? w.indices()[w.begin(i)] : -1)
                    << n << " -> " << m << " output " << i;
            }
        }
    // 16 -> 8: output i reads 2i - 5 .. 2i + 6. With mirror, outputs 0-2 reach
    // below 0 and 6-7 past 15; 3-5 read 1-12, 3-14 and 5-16 (16 mirrored).
    const AxisWeights mirror(16, 8, FilterKind::Lanczos3, WrapMode::Mirror);
    const std::vector<int32_t> expected{-1, -1, -1, 1, 3, -1, -1, -1};
    EXPECT_EQ(std::vector<int32_t>(mirror.run_starts(), mirror.run_starts() + 8), expected);
    // Black drops the outside taps: what is left is consecutive everywhere.
    const AxisWeights black(16, 8, FilterKind::Lanczos3, WrapMode::Black);
    for (int64_t i = 0; i < 8; ++i)
        EXPECT_EQ(black.run_starts()[i], std::max<int32_t>(0, int32_t(2 * i - 5))) << i;
    EXPECT_EQ(AxisWeights::identity(3).run_starts()[2], 2);
}
