// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "block/bc7_ranking.h"

#include "block/bc7_tables.h"
#include "core/cpu_dispatch.h"

#include <algorithm>
#include <bit>
#include <cstring>

namespace mip::detail {

namespace {

// Each partition's texels of subsets 1 and 2, one bit each, and how many
// texels each subset holds.
struct SubsetMasks {
    uint16_t mask[3];
    int8_t count[3];
};

const std::array<SubsetMasks, 128>& subset_masks()
{
    static const auto masks = [] {
        std::array<SubsetMasks, 128> m{};  // [subsets == 3][partition]
        for (int three = 0; three < 2; ++three)
            for (int p = 0; p < 64; ++p)
                for (int t = 0; t < 16; ++t) {
                    SubsetMasks& sm = m[size_t(three * 64 + p)];
                    const int k = bc7_subset(three ? 3 : 2, p, t);
                    sm.mask[k] = uint16_t(sm.mask[k] | 1u << t);
                    ++sm.count[k];
                }
        return m;
    }();
    return masks;
}

// 720720 (the least common multiple of 1 to 16) over each subset's count,
// by partition: [subsets == 3][subset][partition].
constexpr int64_t lcm = 720720;

const std::array<std::array<std::array<uint32_t, 64>, 3>, 2>& subset_shares()
{
    static const auto shares = [] {
        std::array<std::array<std::array<uint32_t, 64>, 3>, 2> s{};
        for (int three = 0; three < 2; ++three)
            for (int p = 0; p < 64; ++p)
                for (int k = 0; k < 2 + three; ++k)
                    s[size_t(three)][size_t(k)][size_t(p)] =
                        uint32_t(lcm / subset_masks()[size_t(three * 64 + p)].count[k]);
        return s;
    }();
    return shares;
}

// How far n texels lie off their best line: their scatter's trace less its
// largest eigenvalue (two steps of power iteration from the row of the
// largest variance), worked out on n times the scatter, whose entries are
// exact integers.
template <int channels>
float off_line(const Bc7Moments& m, int n)
{
    if (n < 2)
        return 0;
    float c[4][4] = {};
    float trace = 0;
    for (int a = 0, k = 0; a < 4; ++a)
        for (int b = a; b < 4; ++b, ++k)
            if (b < channels) {
                c[a][b] = c[b][a] = float(n * m.product(k) - m.sum(a) * m.sum(b));
                if (a == b)
                    trace += c[a][a];
            }
    int start = 0;
    for (int a = 1; a < channels; ++a)
        if (c[a][a] > c[start][start])
            start = a;
    if (c[start][start] <= 0)  // every texel alike
        return 0;
    // Two steps from that row (scaled to at most 1: no step overflows),
    // the eigenvalue as the Rayleigh quotient at the first: x1.x2 / x1.x1.
    const float scale = 1.0f / c[start][start];
    float x0[4], x1[4] = {}, x2[4] = {};
    for (int a = 0; a < channels; ++a)
        x0[a] = c[start][a] * scale;
    for (int a = 0; a < channels; ++a)
        for (int b = 0; b < channels; ++b)
            x1[a] += c[a][b] * x0[b];
    for (int a = 0; a < channels; ++a)
        for (int b = 0; b < channels; ++b)
            x2[a] += c[a][b] * x1[b];
    float num = 0, den = 0;
    for (int a = 0; a < channels; ++a) {
        num += x1[a] * x2[a];
        den += x1[a] * x1[a];
    }
    // den > 0: x1's entry at start is the sum of that row's squares over
    // c[start][start], at least c[start][start].
    const float lambda = num / den;
    return std::max(0.0f, trace - lambda) / float(n);
}

}  // namespace

Bc7Moments Bc7Moments::of(const float v[4])
{
    Bc7Moments m;
    const uint64_t x[4] = {uint64_t(v[0]), uint64_t(v[1]), uint64_t(v[2]), uint64_t(v[3])};
    for (int a = 0, k = 0; a < 4; ++a) {
        m.w[0] |= x[a] << (16 * a);
        for (int b = a; b < 4; ++b, ++k)
            m.w[1 + k / 3] |= x[a] * x[b] << (21 * (k % 3));
    }
    return m;
}

Bc7PartitionRanking::Bc7PartitionRanking(const float texels[16][4], int channels) : channels_(channels)
{
    for (int nib = 0; nib < 4; ++nib) {
        for (int bit = 0; bit < 4; ++bit)
            table_[nib][1 << bit] = Bc7Moments::of(texels[4 * nib + bit]);
        for (int b = 3; b < 16; ++b)
            if (b & (b - 1))
                table_[nib][b] = table_[nib][b & (b - 1)] + table_[nib][b & -b];
        for (int b = 0; b < 16; ++b)
            sums_[nib][b] = table_[nib][b].w[0];
    }
    all_ = moments(0xffff);
    for (auto& scores : off_line_)
        scores.fill(-1.0f);
}

int Bc7PartitionRanking::rank(int subsets, int available, int count, int* out)
{
    const int three = subsets == 3;
    score(subsets, available <= 16 ? 16 : 64);
    count = std::min(count, available);
    // The least spread 3 count + 3 of 2-subset partitions (count + 2 of 3)
    // ranked again: the second score takes off more error per unit of time
    // than another partition fitted (bench/README.md).
    const int shortlist = std::min(available, subsets == 3 ? count + 2 : 3 * count + 3);
    std::array<uint64_t, 64> key{};
    for (int i = 0, n = 0; n < shortlist; ++i) {
        const int p = order_[three][size_t(i)];
        if (p >= available)
            continue;
        uint32_t bits;
        const float score = off_line_score(subsets, p);
        std::memcpy(&bits, &score, 4);  // non-negative: the bits order as the values
        key[size_t(n++)] = uint64_t(bits) << 6 | unsigned(p);
    }
    int ordered[64];
    for (int i = 0; i < shortlist; ++i) {  // in order by counting, as in spread
        int below = 0;
        for (int j = 0; j < shortlist; ++j)
            below += key[size_t(j)] < key[size_t(i)];
        ordered[below] = int(key[size_t(i)] & 63);
    }
    std::copy_n(ordered, count, out);
    return count;
}

// The subsets' scatter traces summed, times 720720 (the least common
// multiple of 1 to 16) less a constant: the total of the texels'
// squared norms less the sum over subsets of |sum|² / n, exact. The
// partitions are put in order by counting, for each, the keys below its
// own (no branch on the data): keys of 31 bits, the score's top 25 bits
// (of the block's largest; exact where it fits) above the partition's 6.
// Only the first `partitions` (16: all mode 0 has, or 64) are scored.
MIP_ROW_CLONES void Bc7PartitionRanking::spread(int subsets, int partitions)
{
    const int three = subsets == 3;
    int64_t norms = 0;
    for (int c = 0; c < channels_; ++c)
        norms += all_.product(c == 0 ? 0 : c == 1 ? 4 : c == 2 ? 7 : 9);
    const uint64_t kept = channels_ == 4 ? ~uint64_t(0) : (uint64_t(1) << (16 * channels_)) - 1;
    // The subsets' sums, gathered by table; then their squared norms and
    // the scores in loops over the partitions, several to an instruction
    // (the norms are below 2^27 and the shares 2^20: 32-bit products).
    uint64_t sum[3][64];
    for (int p = 0; p < partitions; ++p) {
        const SubsetMasks& sm = subset_masks()[size_t(three * 64 + p)];
        uint64_t rest = all_.w[0] & kept;
        for (int k = 1; k < subsets; ++k) {
            sum[k][p] = sums(sm.mask[k]) & kept;
            rest -= sum[k][p];  // field by field: no field borrows
        }
        sum[0][p] = rest;
    }
    uint64_t score[64];
    for (int p = 0; p < partitions; ++p)
        score[p] = uint64_t(norms * lcm);
    for (int k = 0; k < subsets; ++k) {
        const uint32_t* share = subset_shares()[size_t(three)][size_t(k)].data();
        for (int p = 0; p < partitions; ++p) {
            const uint64_t x = sum[k][p];
            uint32_t n = 0;
            for (int c = 0; c < 4; ++c) {
                const uint32_t v = uint32_t(x >> (16 * c)) & 0xffff;
                n += v * v;
            }
            score[p] -= uint64_t(n) * uint64_t(share[p]);
        }
    }
    uint64_t largest = 0;
    for (int p = 0; p < partitions; ++p)
        largest = std::max(largest, score[p]);
    const int shift = std::max(0, int(std::bit_width(largest)) - 25);
    int32_t key[64];
    for (int p = 0; p < partitions; ++p)
        key[p] = int32_t((score[p] >> shift) << 6 | unsigned(p));
    for (int p = 0; p < partitions; ++p) {
        int below = 0;
        for (int q = 0; q < partitions; ++q)
            below += key[q] < key[p];
        order_[three][size_t(below)] = uint8_t(p);
    }
    spread_count_[three] = partitions;
}

float Bc7PartitionRanking::off_line_score(int subsets, int p)
{
    const int three = subsets == 3;
    float& score = off_line_[three][size_t(p)];
    if (score >= 0)
        return score;
    const SubsetMasks& sm = subset_masks()[size_t(three * 64 + p)];
    Bc7Moments m[3] = {all_};
    for (int k = 1; k < subsets; ++k) {
        m[k] = moments(sm.mask[k]);
        m[0] = m[0] - m[k];
    }
    score = 0;
    for (int k = 0; k < subsets; ++k)
        score += channels_ == 3 ? off_line<3>(m[k], sm.count[k]) : off_line<4>(m[k], sm.count[k]);
    return score;
}

}  // namespace mip::detail
