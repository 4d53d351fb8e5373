// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// BC7's partition ranking (libmip/src/block/bc7_ranking.h) on blocks whose
// answer is known: texels along a short line within each subset of one
// partition, each subset's line in its own direction and far from the
// others', lie on lines under that partition alone (any other puts texels
// of two lines in one subset), so it must come first: among all 64 and, for
// 3 subsets, among mode 0's first 16; and subsets on parallel lines, which
// the spread alone would lose to partitions that group texels by value,
// come first by the second score, how far subsets lie off their axes.
#include "block/bc7_ranking.h"
#include "block/bc7_tables.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

namespace {

using mip::detail::bc7_subset;
using mip::detail::Bc7PartitionRanking;

// A block of partition p: subset k's texels at base[k] + step * direction k
// (steps 0, 1, 2, 3, 0, ... in texel order: at least two points on every
// line of two texels or more; 8 codes a step), noise of up to +-noise
// added; alpha 255 unless with_alpha (then alpha is a fourth channel like
// the others).
void lines_by_subset(int subsets, int p, int noise, bool with_alpha, std::mt19937& rng, float texels[16][4])
{
    static constexpr float base[3][4] = {{40, 40, 40, 60}, {200, 70, 130, 200}, {110, 200, 20, 120}};
    static constexpr float direction[3][4] = {{8, 0, 0, 3}, {0, 8, 0, -6}, {0, 0, 8, 4}};
    std::uniform_int_distribution<int> jitter(-noise, noise);
    int count[3] = {};
    for (int t = 0; t < 16; ++t) {
        const int k = bc7_subset(subsets, p, t);
        const float step = float(count[k]++ % 4);
        for (int c = 0; c < 4; ++c) {
            const float v = base[k][c] + step * direction[k][c] + float(jitter(rng));
            texels[t][c] = c == 3 && !with_alpha ? 255.0f : std::clamp(v, 0.0f, 255.0f);
        }
    }
}

}  // namespace

TEST(BlockBc7Ranking, EachPartitionOfSubsetsOnLinesRanksFirst)
{
    std::mt19937 rng(11);
    for (int subsets : {2, 3})
        for (bool with_alpha : {false, true})
            for (int noise : {0, 1})
                for (int p = 0; p < 64; ++p) {
                    float texels[16][4];
                    lines_by_subset(subsets, p, noise, with_alpha, rng, texels);
                    Bc7PartitionRanking ranking(texels, with_alpha ? 4 : 3);
                    int order[64];
                    ASSERT_EQ(ranking.rank(subsets, 64, 3, order), 3);
                    EXPECT_EQ(order[0], p) << subsets << " subsets, noise " << noise << ", alpha " << with_alpha;
                    EXPECT_NE(order[1], p);
                    if (subsets == 3 && p < 16) {  // mode 0's partitions, from the same scores
                        ASSERT_EQ(ranking.rank(3, 16, 1, order), 1);
                        EXPECT_EQ(order[0], p);
                        // and from mode 0's 16 scored alone (mode 0 without mode 2)
                        Bc7PartitionRanking alone(texels, with_alpha ? 4 : 3);
                        ASSERT_EQ(alone.rank(3, 16, 1, order), 1);
                        EXPECT_EQ(order[0], p) << "16 scored alone, noise " << noise << ", alpha " << with_alpha;
                    }
                }
}

// More asked for than there are: every partition once.
TEST(BlockBc7Ranking, AskingForAllGivesEachOnce)
{
    std::mt19937 rng(12);
    float texels[16][4];
    for (auto& t : texels)
        for (float& v : t)
            v = float(rng() % 256);
    Bc7PartitionRanking ranking(texels, 4);
    for (int available : {16, 64}) {
        int order[64];
        ASSERT_EQ(ranking.rank(3, available, 100, order), available);
        std::vector<int> seen(size_t(available), 0);
        for (int i = 0; i < available; ++i) {
            ASSERT_GE(order[i], 0);
            ASSERT_LT(order[i], available);
            ++seen[size_t(order[i])];
        }
        for (int s : seen)
            EXPECT_EQ(s, 1);
    }
}

// Where spread alone would choose wrong: each subset of partition p on its
// own line, the lines parallel (along R, 60 codes a step) and 30 codes
// apart in G, so a partition that groups texels by R has less spread than
// p but mixes two lines in a subset. Ranked among all 64 by how far their
// subsets lie off their axes, p alone lies on lines and comes first.
TEST(BlockBc7Ranking, SubsetsOnParallelLinesWinOverLessSpreadOnes)
{
    for (int subsets : {2, 3})
        for (int p = 0; p < 64; ++p) {
            float texels[16][4];
            int count[3] = {};
            for (int t = 0; t < 16; ++t) {
                const int k = bc7_subset(subsets, p, t);
                const float v[4] = {20.0f + 60.0f * float(count[k]++ % 4), 100.0f + 30.0f * float(k), 100, 255};
                std::copy_n(v, 4, texels[t]);
            }
            Bc7PartitionRanking ranking(texels, 3);
            int order[64];
            ASSERT_EQ(ranking.rank(subsets, 64, 64, order), 64);
            EXPECT_EQ(order[0], p) << subsets << " subsets";
        }
}
