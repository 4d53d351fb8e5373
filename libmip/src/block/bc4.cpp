// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// BC4 (one channel) and BC5 (two BC4 blocks).
#include "mip/block/bc.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace mip {

namespace {

// The 8 palette entries of endpoints (r0, r1), as decode_bc4 gives them.
std::array<int, 8> palette(int r0, int r1)
{
    std::array<int, 8> p{r0, r1, 0, 0, 0, 0, 0, 0};
    if (r0 > r1) {
        for (int k = 2; k < 8; ++k)
            p[size_t(k)] = ((8 - k) * r0 + (k - 1) * r1 + 1) / 7;
    } else {
        for (int k = 2; k < 6; ++k)
            p[size_t(k)] = ((6 - k) * r0 + (k - 1) * r1 + 1) / 5;
        p[6] = 0;
        p[7] = 255;
    }
    return p;
}

// Each value's nearest entry (the lowest index of equals), and the squared error.
int fit(const uint8_t v[16], const std::array<int, 8>& p, uint8_t index[16])
{
    int total = 0;
    for (int i = 0; i < 16; ++i) {
        int best = 1 << 30, at = 0;
        for (int k = 0; k < 8; ++k) {
            const int d = int(v[i]) - p[size_t(k)];
            if (d * d < best) {
                best = d * d;
                at = k;
            }
        }
        index[i] = uint8_t(at);
        total += best;
    }
    return total;
}

// Least squares: the endpoints (r0, r1) that best reproduce the values from
// their entries (entries 6 and 7 of the six-entry mode are fixed, left out);
// empty when the entries do not fix both.
bool refit(const uint8_t v[16], const uint8_t index[16], bool eight, double& r0, double& r1)
{
    double aa = 0, ab = 0, bb = 0, av = 0, bv = 0;
    for (int i = 0; i < 16; ++i) {
        const int k = index[i];
        if (!eight && k >= 6)
            continue;
        const double a = k == 0 ? 1.0 : k == 1 ? 0.0 : eight ? (8 - k) / 7.0 : (6 - k) / 5.0, b = 1 - a;
        aa += a * a, ab += a * b, bb += b * b;
        av += a * v[i], bv += b * v[i];
    }
    const double det = aa * bb - ab * ab;
    if (std::abs(det) < 1e-9)
        return false;
    r0 = (bb * av - ab * bv) / det;
    r1 = (aa * bv - ab * av) / det;
    return true;
}

void pack(int r0, int r1, const uint8_t index[16], uint8_t block[8])
{
    block[0] = uint8_t(r0);
    block[1] = uint8_t(r1);
    uint64_t bits = 0;
    for (int i = 0; i < 16; ++i)
        bits |= uint64_t(index[i]) << (3 * i);
    for (int b = 0; b < 6; ++b)
        block[2 + b] = uint8_t(bits >> (8 * b));
}

}  // namespace

void encode_bc4(const uint8_t values[16], uint8_t block[8], int effort)
{
    const auto [lo_it, hi_it] = std::minmax_element(values, values + 16);
    const int lo = *lo_it, hi = *hi_it;
    // The best pair of each palette mode (0: eight entries, r0 > r1; 1: six
    // and the fixed 0 and 255, r0 <= r1), with its entries.
    struct Best {
        int error = 1 << 30, r0 = 0, r1 = 0;
        uint8_t index[16] = {};
    } mode[2];
    uint8_t trial[16];
    const auto consider = [&](int r0, int r1) {
        if (r0 < 0 || r0 > 255 || r1 < 0 || r1 > 255)
            return;
        Best& m = mode[r0 > r1 ? 0 : 1];
        const int e = fit(values, palette(r0, r1), trial);
        if (e < m.error) {
            m.error = e;
            m.r0 = r0;
            m.r1 = r1;
            std::memcpy(m.index, trial, 16);
        }
    };
    consider(lo, lo);
    // Eight entries between the ends: the range, and pairs near it (a wider
    // window at more effort).
    const int window = 1 + std::clamp(effort, 0, 100) / 12, outside = window / 3;
    if (hi > lo)
        for (int a = std::min(255, hi + outside); a >= std::max(lo + 1, hi - window); --a)
            for (int b = std::max(0, lo - outside); b <= std::min(a - 1, lo + window); ++b)
                consider(a, b);
    // Six entries: the range of the values that 0 and 255 do not already hold.
    int inner_lo = 255, inner_hi = 0;
    for (int i = 0; i < 16; ++i)
        if (values[i] != 0 && values[i] != 255) {
            inner_lo = std::min(inner_lo, int(values[i]));
            inner_hi = std::max(inner_hi, int(values[i]));
        }
    if (inner_lo <= inner_hi)
        for (int a = inner_lo; a <= std::min(inner_hi, inner_lo + window); ++a)
            for (int b = inner_hi; b >= std::max(a, inner_hi - window); --b)
                consider(a, b);
    // In each mode, least squares from its best entries, then the pairs around
    // the rounded solution, while that helps.
    const int rounds = 1 + std::clamp(effort, 0, 100) / 25, reach = 2 + std::clamp(effort, 0, 100) / 50;
    for (int m = 0; m < 2; ++m)
        for (int it = 0; it < rounds && mode[m].error > 0 && mode[m].error < (1 << 30); ++it) {
            double a, b;
            if (!refit(values, mode[m].index, m == 0, a, b))
                break;
            const int before = mode[m].error;
            const int ca = int(std::lround(std::clamp(a, 0.0, 255.0)));
            const int cb = int(std::lround(std::clamp(b, 0.0, 255.0)));
            for (int da = -reach; da <= reach; ++da)
                for (int db = -reach; db <= reach; ++db)
                    if ((ca + da > cb + db) == (m == 0))
                        consider(ca + da, cb + db);
            if (mode[m].error >= before)
                break;
        }
    const Best& best = mode[0].error <= mode[1].error ? mode[0] : mode[1];
    pack(best.r0, best.r1, best.index, block);
}

void decode_bc4(const uint8_t block[8], uint8_t values[16])
{
    const std::array<int, 8> p = palette(block[0], block[1]);
    uint64_t bits = 0;
    for (int b = 0; b < 6; ++b)
        bits |= uint64_t(block[2 + b]) << (8 * b);
    for (int i = 0; i < 16; ++i)
        values[i] = uint8_t(p[size_t((bits >> (3 * i)) & 7)]);
}

void encode_bc5(const uint8_t texels[32], uint8_t block[16], int effort)
{
    for (int c = 0; c < 2; ++c) {
        uint8_t channel[16];
        for (int i = 0; i < 16; ++i)
            channel[i] = texels[2 * i + c];
        encode_bc4(channel, block + 8 * c, effort);
    }
}

void decode_bc5(const uint8_t block[16], uint8_t texels[32])
{
    for (int c = 0; c < 2; ++c) {
        uint8_t channel[16];
        decode_bc4(block + 8 * c, channel);
        for (int i = 0; i < 16; ++i)
            texels[2 * i + c] = channel[i];
    }
}

}  // namespace mip
