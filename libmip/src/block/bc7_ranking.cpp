// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "block/bc7_ranking.h"

#include "block/bc7_tables.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace mip::detail {

namespace {

// Each partition's texels of subsets 1 and 2, one bit each.
const std::array<std::array<uint16_t, 3>, 128>& subset_masks()
{
    static const auto masks = [] {
        std::array<std::array<uint16_t, 3>, 128> m{};  // [subsets == 3][partition][subset]
        for (int three = 0; three < 2; ++three)
            for (int p = 0; p < 64; ++p)
                for (int t = 0; t < 16; ++t)
                    m[size_t(three * 64 + p)][size_t(bc7_subset(three ? 3 : 2, p, t))] |= uint16_t(1u << t);
        return m;
    }();
    return masks;
}

// How far n texels lie off their best line: their scatter's trace less its
// largest eigenvalue (power iteration from the axis of the largest spread),
// worked out on n times the scatter, whose entries are exact integers.
template <int channels>
float off_line(const Bc7Moments& m, int n)
{
    if (n < 2)
        return 0;
    float c[4][4];
    float trace = 0;
    for (int a = 0, k = 0; a < 4; ++a)
        for (int b = a; b < 4; ++b, ++k) {
            c[a][b] = c[b][a] = float(n * m.product(k) - m.sum(a) * m.sum(b));
            if (a == b && a < channels)
                trace += c[a][a];
        }
    int start = 0;
    for (int a = 1; a < channels; ++a)
        if (c[a][a] > c[start][start])
            start = a;
    float axis[4] = {c[start][0], c[start][1], c[start][2], c[start][3]}, lambda = 0;
    for (int it = 0; it < 2; ++it) {
        float next[4] = {}, norm = 0;
        for (int a = 0; a < channels; ++a) {
            for (int b = 0; b < channels; ++b)
                next[a] += c[a][b] * axis[b];
            norm += next[a] * next[a];
        }
        if (norm <= 0)
            return trace / float(n);
        norm = std::sqrt(norm);
        float rayleigh = 0, len = 0;
        for (int a = 0; a < channels; ++a) {
            rayleigh += axis[a] * next[a];
            len += axis[a] * axis[a];
            axis[a] = next[a] / norm;
        }
        lambda = len > 0 ? rayleigh / len : 0;
    }
    return std::max(0.0f, trace - lambda) / float(n);
}

int popcount16(unsigned m)
{
    static constexpr uint8_t nibble[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};
    return nibble[m & 15] + nibble[(m >> 4) & 15] + nibble[(m >> 8) & 15] + nibble[m >> 12];
}

}  // namespace

Bc7Moments Bc7Moments::of(const float v[4])
{
    Bc7Moments m;
    for (int a = 0, k = 0; a < 4; ++a) {
        m.w[0] |= uint64_t(v[a]) << (16 * a);
        for (int b = a; b < 4; ++b, ++k)
            m.w[1 + k / 3] |= uint64_t(v[a] * v[b]) << (21 * (k % 3));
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
    }
    all_ = moments(0xffff);
    for (auto& scores : off_line_)
        scores.fill(-1.0f);
}

Bc7Moments Bc7PartitionRanking::moments(unsigned mask) const
{
    return table_[0][mask & 15] + table_[1][(mask >> 4) & 15] + table_[2][(mask >> 8) & 15] + table_[3][mask >> 12];
}

uint64_t Bc7PartitionRanking::sums(unsigned mask) const
{
    return table_[0][mask & 15].w[0] + table_[1][(mask >> 4) & 15].w[0] + table_[2][(mask >> 8) & 15].w[0] +
           table_[3][mask >> 12].w[0];
}

int Bc7PartitionRanking::rank(int subsets, int available, int count, int* out)
{
    const int three = subsets == 3;
    if (!have_spread_[three])
        spread(subsets);
    count = std::min(count, available);
    const int shortlist = std::min(available, subsets == 3 ? count + 2 : 2 * count + 4);
    std::array<uint64_t, 64> key{};
    for (int p = 0; p < available; ++p)
        key[size_t(p)] = spread_[three][size_t(p)] << 6 | unsigned(p);
    std::nth_element(key.begin(), key.begin() + shortlist - 1, key.begin() + available);
    std::sort(key.begin(), key.begin() + shortlist);
    for (int i = 0; i < shortlist; ++i) {
        const int p = int(key[size_t(i)] & 63);
        uint32_t bits;
        const float score = off_line_score(subsets, p);
        std::memcpy(&bits, &score, 4);  // non-negative: the bits order as the values
        key[size_t(i)] = uint64_t(bits) << 6 | unsigned(p);
    }
    std::sort(key.begin(), key.begin() + shortlist);
    for (int i = 0; i < count; ++i)
        out[i] = int(key[size_t(i)] & 63);
    return count;
}

// The subsets' scatter traces summed, times 720720 (the least common
// multiple of 1 to 16) less a constant: the total of the texels'
// squared norms less the sum over subsets of |sum|² / n, exact.
void Bc7PartitionRanking::spread(int subsets)
{
    static constexpr int64_t lcm = 720720;
    static constexpr int64_t share[17] = {0,        lcm,      lcm / 2,  lcm / 3,  lcm / 4,  lcm / 5,
                                          lcm / 6,  lcm / 7,  lcm / 8,  lcm / 9,  lcm / 10, lcm / 11,
                                          lcm / 12, lcm / 13, lcm / 14, lcm / 15, lcm / 16};
    const int three = subsets == 3;
    int64_t norms = 0;
    for (int c = 0; c < channels_; ++c)
        norms += all_.product(c == 0 ? 0 : c == 1 ? 4 : c == 2 ? 7 : 9);
    const uint64_t kept = channels_ == 4 ? ~uint64_t(0) : (uint64_t(1) << (16 * channels_)) - 1;
    const auto norm = [kept](uint64_t sum) {
        sum &= kept;
        int64_t n = 0;
        for (int c = 0; c < 4; ++c) {
            const int64_t v = int64_t((sum >> (16 * c)) & 0xffff);
            n += v * v;
        }
        return n;
    };
    for (int p = 0; p < 64; ++p) {
        const auto& mask = subset_masks()[size_t(three * 64 + p)];
        uint64_t sum0 = all_.w[0];
        int n0 = 16;
        int64_t score = norms * lcm;
        for (int k = 1; k < subsets; ++k) {
            const uint64_t sum = sums(mask[size_t(k)]);
            const int n = popcount16(mask[size_t(k)]);
            score -= norm(sum) * share[n];
            sum0 -= sum;
            n0 -= n;
        }
        spread_[three][size_t(p)] = uint64_t(score - norm(sum0) * share[n0]);
    }
    have_spread_[three] = true;
}

float Bc7PartitionRanking::off_line_score(int subsets, int p)
{
    const int three = subsets == 3;
    float& score = off_line_[three][size_t(p)];
    if (score >= 0)
        return score;
    const auto& mask = subset_masks()[size_t(three * 64 + p)];
    Bc7Moments m[3] = {all_};
    int n[3] = {16, 0, 0};
    for (int k = 1; k < subsets; ++k) {
        m[k] = moments(mask[size_t(k)]);
        n[k] = popcount16(mask[size_t(k)]);
        m[0] = m[0] - m[k];
        n[0] -= n[k];
    }
    score = 0;
    for (int k = 0; k < subsets; ++k)
        score += channels_ == 3 ? off_line<3>(m[k], n[k]) : off_line<4>(m[k], n[k]);
    return score;
}

}  // namespace mip::detail
