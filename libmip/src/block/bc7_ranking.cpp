// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "block/bc7_ranking.h"

#include "block/bc7_tables.h"
#include "block/lanes.h"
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

// Eight partitions to an instruction (lanes.h).
#pragma GCC diagnostic ignored "-Wpsabi"

// The moments of eight sets of texels, one to a lane, unpacked.
struct MomentLanes {
    alignas(32) int32_t sum[4][8];
    alignas(32) int32_t product[10][8];
    alignas(32) int32_t n[8];

    void set(int lane, const Bc7Moments& m, int count)
    {
        for (int c = 0; c < 4; ++c)
            sum[c][lane] = int32_t(m.sum(c));
        for (int k = 0; k < 10; ++k)
            product[k][lane] = int32_t(m.product(k));
        n[lane] = count;
    }
};

// How far each lane's n texels lie off their best line: their scatter's
// trace less its largest eigenvalue (two steps of power iteration from the
// row of the largest variance), worked out on n times the scatter, whose
// entries are exact integers (below 2^24). Each lane's arithmetic is what
// one set's alone would be.
template <int channels>
f32x8 off_line(const MomentLanes& m)
{
    const i32x8 n = lanes(m.n);
    i32x8 s[4];
    for (int a = 0; a < channels; ++a)
        s[a] = lanes(m.sum[a]);
    f32x8 c[4][4];
    f32x8 trace = {};
    for (int a = 0, k = 0; a < 4; ++a)
        for (int b = a; b < 4; ++b, ++k)
            if (b < channels) {
                c[a][b] = c[b][a] = __builtin_convertvector(n * lanes(m.product[k]) - s[a] * s[b], f32x8);
                if (a == b)
                    trace += c[a][a];
            }
    f32x8 diag = c[0][0];  // the largest variance, at the first row of it
    i32x8 start = {};
    for (int a = 1; a < channels; ++a) {
        const i32x8 more = c[a][a] > diag;
        diag = more ? c[a][a] : diag;
        start = more ? a : start;
    }
    // Two steps from that row (scaled to at most 1: no step overflows),
    // the eigenvalue as the Rayleigh quotient at the first: x1.x2 / x1.x1.
    // x1's entry at start is the sum of that row's squares over the
    // variance, at least the variance: den > 0 where the variance is.
    const f32x8 scale = 1.0f / diag;
    f32x8 x0[4], x1[4] = {}, x2[4] = {};
    for (int a = 0; a < channels; ++a) {
        f32x8 row = c[0][a];
        for (int r = 1; r < channels; ++r)
            row = start == r ? c[r][a] : row;
        x0[a] = row * scale;
    }
    for (int a = 0; a < channels; ++a)
        for (int b = 0; b < channels; ++b)
            x1[a] += c[a][b] * x0[b];
    for (int a = 0; a < channels; ++a)
        for (int b = 0; b < channels; ++b)
            x2[a] += c[a][b] * x1[b];
    f32x8 num = {}, den = {};
    for (int a = 0; a < channels; ++a) {
        num += x1[a] * x2[a];
        den += x1[a] * x1[a];
    }
    f32x8 off = trace - num / den;
    off = off > 0.0f ? off : 0.0f;
    off = off / __builtin_convertvector(n, f32x8);
    return (n >= 2) & (diag > 0.0f) ? off : 0.0f;  // else every texel alike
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

MIP_ROW_CLONES int Bc7PartitionRanking::rank(int subsets, int available, int count, int* out)
{
    const int three = subsets == 3;
    score(subsets, available <= 16 ? 16 : 64);
    count = std::min(count, available);
    // The least spread 3 count + 3 of 2-subset partitions (count + 2 of 3)
    // ranked again: the second score takes off more error per unit of time
    // than another partition fitted (bench/README.md).
    const int shortlist = std::min(available, subsets == 3 ? count + 2 : 3 * count + 3);
    int listed[64], unscored[64] = {}, fresh = 0;
    for (int i = 0, n = 0; n < shortlist; ++i) {
        const int p = order_[three][size_t(i)];
        if (p >= available)
            continue;
        listed[n++] = p;
        if (off_line_[three][size_t(p)] < 0)
            unscored[fresh++] = p;
    }
    off_line_scores(subsets, unscored, fresh);
    int64_t key[64];  // signed: AVX2 compares those four to an instruction
    for (int i = 0; i < shortlist; ++i) {
        uint32_t bits;
        std::memcpy(&bits, &off_line_[three][size_t(listed[i])], 4);  // non-negative: the bits order as the values
        key[i] = int64_t(bits) << 6 | listed[i];
    }
    int ordered[64];
    for (int i = 0; i < shortlist; ++i) {  // in order by counting, as in spread
        int below = 0;
        for (int j = 0; j < shortlist; ++j)
            below += key[j] < key[i];
        ordered[below] = int(key[i] & 63);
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

// The off-line scores of the listed partitions, eight at a time: each the
// sum of its subsets' in order.
MIP_ROW_CLONES __attribute__((flatten)) void Bc7PartitionRanking::off_line_scores(int subsets, const int* partitions, int count)
{
    const int three = subsets == 3;
    for (int first = 0; first < count; first += 8) {
        const int n = std::min(8, count - first);
        MomentLanes m[3] = {};  // lanes past n: no texels, score 0
        for (int l = 0; l < n; ++l) {
            const SubsetMasks& sm = subset_masks()[size_t(three * 64 + partitions[first + l])];
            Bc7Moments rest = all_;
            for (int k = 1; k < subsets; ++k) {
                const Bc7Moments mk = moments(sm.mask[k]);
                m[k].set(l, mk, sm.count[k]);
                rest = rest - mk;
            }
            m[0].set(l, rest, sm.count[0]);
        }
        f32x8 score = {};
        for (int k = 0; k < subsets; ++k)
            score += channels_ == 3 ? off_line<3>(m[k]) : off_line<4>(m[k]);
        for (int l = 0; l < n; ++l)
            off_line_[three][size_t(partitions[first + l])] = score[l];
    }
}

}  // namespace mip::detail
