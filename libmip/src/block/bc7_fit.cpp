// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "block/bc7_fit.h"

#include "block/bc7_bits.h"
#include "block/bc7_tables.h"
#include "block/lanes.h"
#include "core/cpu_dispatch.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace mip::detail {

namespace {

// Eight texels to an instruction (lanes.h).
#pragma GCC diagnostic ignored "-Wpsabi"

// -1 in the lanes of texels h.. that are the subset's, 0 in the rest.
inline i32x8 inside(const Bc7Subset& sub, int h) { return lane_ids < sub.count - h; }

// The nearest code to each 8-bit value, for every width and p-bit: one
// table of 256 per (bits 4..8, p-bit kind), built once.
struct QuantiseTables {
    uint8_t code[9][3][256];   // [bits][0: no p-bit, 1: p = 0, 2: p = 1][value]
    uint8_t value[9][3][256];  // [bits][kind][code]: the code widened to 8 bits
    QuantiseTables()
    {
        for (int bits = 4; bits <= 8; ++bits)  // BC7's widths: 4 (mode 0) to 8
            for (int kind = 0; kind < 3; ++kind) {
                for (int q = 0; q < (1 << bits); ++q)
                    value[bits][kind][q] = uint8_t(bc7_expand(q, kind == 2, bits, kind != 0));
                for (int v = 0; v < 256; ++v) {
                    int best = 0, err = 1 << 30;
                    for (int q = 0; q < (1 << bits); ++q) {
                        const int d = bc7_expand(q, kind == 2, bits, kind != 0) - v;
                        if (d * d < err) {
                            err = d * d;
                            best = q;
                        }
                    }
                    code[bits][kind][v] = uint8_t(best);
                }
            }
    }
};

const QuantiseTables& quantise_tables()
{
    static const QuantiseTables tables;
    return tables;
}

// A subset's channels [First, Last) as the mode stores them: each value's
// nearest code under a p-bit, and a code widened back to 8 bits, by table.
template <int First, int Last>
struct Codes {
    const uint8_t* nearest[2][4] = {};  // [p][channel]
    const uint8_t* widened[2][4] = {};

    explicit Codes(const Bc7SubsetSpec& s)
    {
        const QuantiseTables& t = quantise_tables();
        const bool pbit = s.pbits != 0;
        for (int c = First; c < Last; ++c) {
            const int bits = c < 3 ? s.colour_bits : s.alpha_bits;
            for (int p = 0; p < 2; ++p) {
                nearest[p][c] = t.code[bits][pbit ? 1 + p : 0];
                widened[p][c] = t.value[bits][pbit ? 1 + p : 0];
            }
        }
    }
    int quantise(int c, float value, int p) const
    {
        return nearest[p][c][int(std::min(std::max(value, 0.0f), 255.0f) + 0.5f)];  // min/max: no branch
    }
    int expand(int c, int code, int p) const { return widened[p][c][code]; }
};

// Indices and error of quantised endpoints: each texel's nearest palette
// entry, looked for around its projection onto the endpoints' line (the
// entries are monotone along it): the two either side of it, from effort
// 50 the next ones out too (rounding moves the palette off the line). The
// projection is exact in floats (integers below 2^24) and each palette
// entry lo + (d w + 32) >> 6, BC7's interpolation.
template <int First, int Last, int Window>
void evaluate_near(const Bc7Subset& sub, const Bc7SubsetSpec& s, const Codes<First, Last>& codes, Bc7SubsetFit& f)
{
    const int n = 1 << s.index_bits;
    const Bc7WeightRule rule = bc7_weight_rule(s.index_bits);
    int lo[4] = {}, d[4] = {}, dd = 0;
    for (int c = First; c < Last; ++c) {
        lo[c] = codes.expand(c, f.q[0][c], f.p[0]);
        d[c] = codes.expand(c, f.q[1][c], f.p[1]) - lo[c];
        dd += d[c] * d[c];
    }
    const float scale = dd > 0 ? 64.0f / float(dd) : 0.0f;
    f.error = 0;
    for (int h = 0; h < sub.count; h += 8) {
        i32x8 u[4], t = {};  // u: the lowest entry less the texel
        for (int c = First; c < Last; ++c) {
            const i32x8 v = lanes(sub.v[c] + h);
            u[c] = lo[c] - v;
            t -= u[c] * d[c];
        }
        f32x8 x = __builtin_convertvector(t, f32x8) * scale;
        x = x > 0.0f ? x : 0.0f;
        x = x < 64.0f ? x : 64.0f;
        const i32x8 k0 = (__builtin_convertvector(x, i32x8) * (n - 1) + (n / 2 - 1)) >> 6;  // bc7_below(bits, x)
        // The candidates k0 - Window .. k0 + 1 + Window, clamped to the
        // palette; error and index as one key (the error above the index's
        // 4 bits): the least is the least error at the lowest index.
        i32x8 best = i32x8{} + (1 << 30);
        for (int j = -Window; j <= 1 + Window; ++j) {
            i32x8 k = k0 + j;
            k = k > 0 ? k : 0;
            k = k < n - 1 ? k : n - 1;
            const i32x8 w = (k * rule.a + rule.b) >> 3;
            i32x8 e = {};
            for (int c = First; c < Last; ++c) {
                const i32x8 diff = u[c] + ((d[c] * w + 32) >> 6);
                e += diff * diff;
            }
            const i32x8 key = e << 4 | k;
            best = key < best ? key : best;
        }
        f.error += sum_lanes((best >> 4) & inside(sub, h));
        const u8x8 index = low_bytes(best & 15);
        std::memcpy(f.index + h, &index, sizeof index);
    }
}

template <int First, int Last>
void evaluate(const Bc7Subset& sub, const Bc7SubsetSpec& s, const Codes<First, Last>& codes, Bc7SubsetFit& f)
{
    if (s.every_pbit)
        evaluate_near<First, Last, 1>(sub, s, codes, f);
    else
        evaluate_near<First, Last, 0>(sub, s, codes, f);
}

// The p-bit pairs a subset may take.
int pbit_choices(const Bc7SubsetSpec& s, int out[4][2])
{
    if (s.opaque) {
        out[0][0] = out[0][1] = 1;
        return 1;
    }
    if (s.pbits == 0) {
        out[0][0] = out[0][1] = 0;
        return 1;
    }
    if (s.pbits == 1) {
        out[0][0] = out[0][1] = 0;
        out[1][0] = out[1][1] = 1;
        return 2;
    }
    for (int k = 0; k < 4; ++k) {
        out[k][0] = k & 1;
        out[k][1] = k >> 1;
    }
    return 4;
}

// How far an endpoint lands from where it was asked to under p-bit p.
template <int First, int Last>
float quantisation_error(const Codes<First, Last>& codes, const float e[4], int p)
{
    float err = 0;
    for (int c = First; c < Last; ++c) {
        const float d = float(codes.expand(c, codes.quantise(c, e[c], p), p)) - e[c];
        err += d * d;
    }
    return err;
}

// Quantises float endpoints under each p-bit choice (or only the one that
// lands each endpoint nearest); keeps the best in f, and of those whose
// error reaches `budget` none (their candidate is lost already).
template <int First, int Last>
void try_endpoints(const Bc7Subset& sub, const Bc7SubsetSpec& s, const Codes<First, Last>& codes, const float e[2][4],
                   Bc7SubsetFit& f, int budget = 1 << 30)
{
    int choices[4][2];
    int n = pbit_choices(s, choices);
    if (!s.every_pbit && n > 1) {
        float err[2][2];  // [endpoint][p]
        for (int j = 0; j < 2; ++j)
            for (int p = 0; p < 2; ++p)
                err[j][p] = quantisation_error(codes, e[j], p);
        for (int j = 0; j < 2; ++j)
            choices[0][j] = err[j][1] < err[j][0];
        if (s.pbits == 1)  // shared: one bit for both
            choices[0][0] = choices[0][1] = err[0][1] + err[1][1] < err[0][0] + err[1][0];
        n = 1;
    }
    for (int k = 0; k < n; ++k) {
        Bc7SubsetFit t;
        for (int j = 0; j < 2; ++j) {
            t.p[j] = choices[k][j];
            for (int c = First; c < Last; ++c)
                t.q[j][c] = codes.quantise(c, e[j][c], t.p[j]);
        }
        evaluate(sub, s, codes, t);
        if (t.error < std::min(f.error, budget))
            f = t;
    }
}

// The texels' extent along their principal axis (power iteration on the
// scatter matrix, n times over and exact, from the axis of the largest
// spread).
template <int First, int Last>
void principal_endpoints(const Bc7Subset& sub, float e[2][4])
{
    i32x8 sums[4] = {}, products[4][4] = {};
    for (int h = 0; h < sub.count; h += 8) {
        i32x8 v[4];
        for (int c = First; c < Last; ++c) {
            v[c] = lanes(sub.v[c] + h) & inside(sub, h);
            sums[c] += v[c];
        }
        for (int a = First; a < Last; ++a)
            for (int b = a; b < Last; ++b)
                products[a][b] += v[a] * v[b];
    }
    const int n = sub.count;
    int sum[4] = {};
    float mean[4] = {}, cov[4][4] = {};
    for (int c = First; c < Last; ++c) {
        sum[c] = sum_lanes(sums[c]);
        mean[c] = float(sum[c]) * (1.0f / float(n));
    }
    for (int a = First; a < Last; ++a)
        for (int b = a; b < Last; ++b)
            cov[a][b] = cov[b][a] = float(n * sum_lanes(products[a][b]) - sum[a] * sum[b]);
    float axis[4] = {};
    for (int c = First; c < Last; ++c)
        axis[c] = cov[c][c];
    for (int iteration = 0; iteration < 3; ++iteration) {
        float next[4] = {}, norm = 0;
        for (int a = First; a < Last; ++a) {
            for (int b = First; b < Last; ++b)
                next[a] += cov[a][b] * axis[b];
            norm = std::max(norm, std::abs(next[a]));
        }
        if (norm <= 0)
            break;
        for (int c = First; c < Last; ++c)
            axis[c] = next[c] * (1.0f / norm);
    }
    float lo = 0, hi = 0, len = 0;
    for (int c = First; c < Last; ++c)
        len += axis[c] * axis[c];
    if (len > 0) {
        f32x8 low = {}, high = {};
        for (int h = 0; h < sub.count; h += 8) {
            f32x8 t = {};
            for (int c = First; c < Last; ++c)
                t += (__builtin_convertvector(lanes(sub.v[c] + h), f32x8) - mean[c]) * axis[c];
            t = inside(sub, h) ? t : 0.0f;  // as the lowest and highest start
            low = t < low ? t : low;
            high = t > high ? t : high;
        }
        for (int l = 0; l < 8; ++l) {
            lo = std::min(lo, low[l]);
            hi = std::max(hi, high[l]);
        }
        lo /= len;
        hi /= len;
    }
    for (int c = First; c < Last; ++c) {
        e[0][c] = mean[c] + lo * axis[c];
        e[1][c] = mean[c] + hi * axis[c];
    }
}

// Least-squares endpoints for the fit's indices; false when every texel has
// the same weight (the system is singular). The sums are exact integers,
// 64 or 4096 times the weighted ones.
template <int First, int Last>
bool least_squares(const Bc7Subset& sub, const Bc7SubsetSpec& s, const Bc7SubsetFit& f, float e[2][4])
{
    const Bc7WeightRule rule = bc7_weight_rule(s.index_bits);
    i32x8 aa = {}, ab = {}, bb = {}, ax[4] = {}, bx[4] = {};
    for (int h = 0; h < sub.count; h += 8) {
        u8x8 index;
        std::memcpy(&index, f.index + h, sizeof index);
        const i32x8 in = inside(sub, h);
        const i32x8 t = ((__builtin_convertvector(index, i32x8) * rule.a + rule.b) >> 3) & in, u = (64 - t) & in;
        aa += u * u;
        ab += u * t;
        bb += t * t;
        for (int c = First; c < Last; ++c) {
            const i32x8 v = lanes(sub.v[c] + h);
            ax[c] += u * v;
            bx[c] += t * v;
        }
    }
    const float a2 = float(sum_lanes(aa)) / 4096.0f, a1b1 = float(sum_lanes(ab)) / 4096.0f,
                b2 = float(sum_lanes(bb)) / 4096.0f;
    const float det = a2 * b2 - a1b1 * a1b1;
    if (std::abs(det) < 1e-6f)
        return false;
    for (int c = First; c < Last; ++c) {
        const float x = float(sum_lanes(ax[c])) / 64.0f, y = float(sum_lanes(bx[c])) / 64.0f;
        e[0][c] = (b2 * x - a1b1 * y) / det;
        e[1][c] = (a2 * y - a1b1 * x) / det;
    }
    return true;
}

template <int First, int Last>
Bc7SubsetFit fit_channels(const Bc7Subset& sub, const Bc7SubsetSpec& s, int rounds, int budget)
{
    const Codes<First, Last> codes(s);
    Bc7SubsetFit best;
    float e[2][4];
    principal_endpoints<First, Last>(sub, e);
    try_endpoints(sub, s, codes, e, best);
    for (int r = 0; r < rounds && best.error > 0; ++r) {
        const int before = best.error;
        if (!least_squares<First, Last>(sub, s, best, e))
            break;
        try_endpoints(sub, s, codes, e, best, r + 1 == rounds ? budget : 1 << 30);
        if (best.error >= before)
            break;
    }
    return best;
}

}  // namespace

std::array<Bc7Subset, 3> bc7_split(const int32_t channels[4][16], int subsets, int partition)
{
    std::array<Bc7Subset, 3> out{};
    for (int t = 0; t < 16; ++t) {
        Bc7Subset& s = out[size_t(bc7_subset(subsets, partition, t))];
        s.texel[s.count] = t;
        for (int c = 0; c < 4; ++c)
            s.v[c][s.count] = channels[c][t];
        ++s.count;
    }
    return out;
}

// A subset's fit, by its channels: colour (0-3), colour and alpha (0-4), or
// alpha alone (3-4, modes 4 and 5). An opaque mode 6 fits colour alone:
// its alpha, 255 throughout, takes code 127 under p-bit 1 and adds nothing
// to any texel's projection or error. Only the last round's fits are left
// once their error reaches `budget`: each round before starts from the
// indices of a finished fit (and may yet come under the budget).
MIP_ROW_CLONES __attribute__((flatten)) Bc7SubsetFit bc7_fit_subset(const Bc7Subset& sub, const Bc7SubsetSpec& s,
                                                                    int rounds, int budget)
{
    if (s.first == 3)
        return fit_channels<3, 4>(sub, s, rounds, budget);
    if (s.last == 3)
        return fit_channels<0, 3>(sub, s, rounds, budget);
    if (!s.opaque)
        return fit_channels<0, 4>(sub, s, rounds, budget);
    Bc7SubsetSpec colour = s;
    colour.last = 3;
    Bc7SubsetFit fit = fit_channels<0, 3>(sub, colour, rounds, budget);
    fit.q[0][3] = fit.q[1][3] = 127;
    return fit;
}

}  // namespace mip::detail
