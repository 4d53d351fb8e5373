// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// A BC7 block's partitions ranked for the partitioned modes, each score
// worked out once per block for every mode that asks (modes 1 and 3 share
// the 2-subset partitions, 0 and 2 the 3-subset ones): first by how spread
// out their subsets are, then the least spread few by how far they lie off
// their principal axes. Both scores come from exact integer sums of the
// texels and of their products, summed by table for any subset.

#include <array>
#include <cstdint>

namespace mip::detail {

// The sums of a set of texels' channels and of their products, exact and
// packed: the four sums 16 bits each (16 x 255 fits), the ten products
// (the upper triangle, row by row) three to a word, 21 bits each. Sums of
// disjoint sets add field by field, and a subset's come off its set's.
struct Bc7Moments {
    uint64_t w[5] = {};  // w[0]: the sums; w[1..4]: the products

    static Bc7Moments of(const float v[4]);
    Bc7Moments operator+(const Bc7Moments& m) const
    {
        Bc7Moments r;
        for (int i = 0; i < 5; ++i)
            r.w[i] = w[i] + m.w[i];
        return r;
    }
    Bc7Moments operator-(const Bc7Moments& m) const
    {
        Bc7Moments r;
        for (int i = 0; i < 5; ++i)
            r.w[i] = w[i] - m.w[i];
        return r;
    }
    int64_t sum(int c) const { return int64_t((w[0] >> (16 * c)) & 0xffff); }
    int64_t product(int k) const { return int64_t((w[1 + k / 3] >> (21 * (k % 3))) & 0x1fffff); }
};

class Bc7PartitionRanking {
public:
    // texels: RGBA, 0..255 integers; channels: 3 (opaque: RGB) or 4.
    Bc7PartitionRanking(const float texels[16][4], int channels);

    // The `count` best partitions of `subsets` (2 or 3) subsets among the
    // first `available`, best first, into out; returns how many.
    int rank(int subsets, int available, int count, int* out);

    // Scores the first `partitions` (16 or 64) of `subsets` subsets now, if
    // not yet: rank scores only the first 16 when asked for no more, and a
    // caller that will ask for 64 later saves scoring 16 twice.
    void score(int subsets, int partitions)
    {
        if (spread_count_[subsets == 3] < partitions)
            spread(subsets, partitions);
    }

private:
    Bc7Moments moments(unsigned mask) const
    {
        return table_[0][mask & 15] + table_[1][(mask >> 4) & 15] + table_[2][(mask >> 8) & 15] +
               table_[3][mask >> 12];
    }
    uint64_t sums(unsigned mask) const  // moments(mask).w[0]
    {
        return sums_[0][mask & 15] + sums_[1][(mask >> 4) & 15] + sums_[2][(mask >> 8) & 15] + sums_[3][mask >> 12];
    }
    void spread(int subsets, int partitions);
    void off_line_scores(int subsets, const int* partitions, int count);

    Bc7Moments table_[4][16];  // the moments of each nibble's texel subsets
    uint64_t sums_[4][16];     // their w[0]
    Bc7Moments all_;
    int channels_;
    int spread_count_[2] = {};  // how many partitions order_ holds
    std::array<uint8_t, 64> order_[2] = {};  // the partitions by spread, least first
    std::array<float, 64> off_line_[2];  // -1: not yet worked out
};

}  // namespace mip::detail
