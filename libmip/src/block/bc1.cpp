// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// BC1 (colour, 565 endpoints) and BC3 (BC4 alpha + BC1 colour).
#include "mip/block/bc.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace mip {

namespace {

struct Rgb {
    int r, g, b;
};

int expand5(int v) { return (v << 3) | (v >> 2); }
int expand6(int v) { return (v << 2) | (v >> 4); }
Rgb unpack565(int c) { return {expand5(c >> 11), expand6((c >> 5) & 63), expand5(c & 31)}; }
int pack565(int r5, int g6, int b5) { return (r5 << 11) | (g6 << 5) | b5; }
// Nearest 5- and 6-bit codes to an 8-bit value, widened as the decoder does.
int quantise(double v, int bits)
{
    const int top = (1 << bits) - 1;
    int best = 0;
    double err = 1e30;
    const int guess = int(std::lround(std::clamp(v, 0.0, 255.0) * top / 255.0));
    for (int q = std::max(0, guess - 1); q <= std::min(top, guess + 1); ++q) {
        const double d = (bits == 5 ? expand5(q) : expand6(q)) - v;
        if (d * d < err) {
            err = d * d;
            best = q;
        }
    }
    return best;
}

// The palette of endpoints c0, c1 (565); three-colour when c0 <= c1 unless
// `four` (BC3's colour block).
std::array<Rgb, 4> palette(int c0, int c1, bool four)
{
    const Rgb a = unpack565(c0), b = unpack565(c1);
    std::array<Rgb, 4> p{a, b, Rgb{0, 0, 0}, Rgb{0, 0, 0}};
    if (four || c0 > c1) {
        p[2] = {(2 * a.r + b.r + 1) / 3, (2 * a.g + b.g + 1) / 3, (2 * a.b + b.b + 1) / 3};
        p[3] = {(a.r + 2 * b.r + 1) / 3, (a.g + 2 * b.g + 1) / 3, (a.b + 2 * b.b + 1) / 3};
    } else {
        p[2] = {(a.r + b.r + 1) / 2, (a.g + b.g + 1) / 2, (a.b + b.b + 1) / 2};
    }
    return p;
}

struct Fit {
    int c0 = 0, c1 = 0;
    uint8_t index[16] = {};
    int error = 1 << 30;  // in sixths of a code, squared
};

// Each texel's nearest entry (a three-colour block never uses its transparent
// 3), judged against the palette's exact entries, in sixths of a code: 2a/3 +
// b/3 rather than any decoder's rounding of it, so the fit holds for all of
// them within a code.
Fit fit(const uint8_t* rgba, int c0, int c1, bool four)
{
    Fit f;
    f.c0 = c0;
    f.c1 = c1;
    f.error = 0;
    const Rgb a = unpack565(c0), b = unpack565(c1);
    const bool four_entries = four || c0 > c1;
    const int entries = four_entries ? 4 : 3;
    int p[4][3];
    for (int c = 0; c < 3; ++c) {
        const int av = c == 0 ? a.r : c == 1 ? a.g : a.b, bv = c == 0 ? b.r : c == 1 ? b.g : b.b;
        p[0][c] = 6 * av;
        p[1][c] = 6 * bv;
        p[2][c] = four_entries ? 4 * av + 2 * bv : 3 * av + 3 * bv;
        p[3][c] = 2 * av + 4 * bv;
    }
    for (int i = 0; i < 16; ++i) {
        const uint8_t* t = rgba + 4 * i;
        int best = 1 << 30, at = 0;
        for (int k = 0; k < entries; ++k) {
            const int dr = p[k][0] - 6 * t[0], dg = p[k][1] - 6 * t[1], db = p[k][2] - 6 * t[2];
            const int d = dr * dr + dg * dg + db * db;
            if (d < best) {
                best = d;
                at = k;
            }
        }
        f.index[i] = uint8_t(at);
        f.error += best;
    }
    return f;
}

// Endpoints for 8-bit colours (e0 first), each channel's nearest 565 code.
int to565(const double* e) { return pack565(quantise(e[0], 5), quantise(e[1], 6), quantise(e[2], 5)); }

// Least squares: the endpoints that best reproduce the texels from `f`'s
// indices (four-colour weights), or empty when the indices do not fix them.
bool refit(const uint8_t* rgba, const Fit& f, bool three, double e0[3], double e1[3])
{
    double aa = 0, ab = 0, bb = 0, ax[3] = {}, bx[3] = {};
    for (int i = 0; i < 16; ++i) {
        static constexpr double w4[4] = {1.0, 0.0, 2.0 / 3, 1.0 / 3};
        static constexpr double w3[4] = {1.0, 0.0, 0.5, 0.0};
        const double a = three ? w3[f.index[i]] : w4[f.index[i]], b = 1 - a;
        aa += a * a;
        ab += a * b;
        bb += b * b;
        for (int c = 0; c < 3; ++c) {
            ax[c] += a * rgba[4 * i + c];
            bx[c] += b * rgba[4 * i + c];
        }
    }
    const double det = aa * bb - ab * ab;
    if (std::abs(det) < 1e-9)
        return false;
    for (int c = 0; c < 3; ++c) {
        e0[c] = std::clamp((bb * ax[c] - ab * bx[c]) / det, 0.0, 255.0);
        e1[c] = std::clamp((aa * bx[c] - ab * ax[c]) / det, 0.0, 255.0);
    }
    return true;
}

// The best (c0, c1) for one 8-bit value of a 5- or 6-bit channel through the
// palette's first interpolant, exactly 2a/3 + b/3 (or an endpoint itself).
struct OneColour {
    uint8_t a, b;
};
std::array<OneColour, 256> one_colour_table(int bits)
{
    std::array<OneColour, 256> table{};
    const int top = (1 << bits) - 1;
    const auto widen = [bits](int q) { return bits == 5 ? expand5(q) : expand6(q); };
    for (int v = 0; v < 256; ++v) {
        int best = 1 << 30;
        for (int a = 0; a <= top; ++a)
            for (int b = 0; b <= top; ++b) {
                // In thirds of a code: the exact entry, then the closer pair.
                const int e = std::abs(2 * widen(a) + widen(b) - 3 * v) * 1024 + std::abs(widen(a) - widen(b));
                if (e < best) {
                    best = e;
                    table[size_t(v)] = {uint8_t(a), uint8_t(b)};
                }
            }
    }
    return table;
}

// A block of one colour: through entry 2 (or 3, when the endpoints' order
// must swap for the four-colour mode).
Fit one_colour(const uint8_t* rgba, bool four)
{
    static const std::array<OneColour, 256> t5 = one_colour_table(5), t6 = one_colour_table(6);
    const OneColour r = t5[rgba[0]], g = t6[rgba[1]], b = t5[rgba[2]];
    const int c0 = pack565(r.a, g.a, b.a), c1 = pack565(r.b, g.b, b.b);
    if (c0 > c1)
        return fit(rgba, c0, c1, four);
    return fit(rgba, c1, c0, true);  // the swapped pair in four-colour order, entry 3
}

void pack(const Fit& f, uint8_t block[8])
{
    block[0] = uint8_t(f.c0);
    block[1] = uint8_t(f.c0 >> 8);
    block[2] = uint8_t(f.c1);
    block[3] = uint8_t(f.c1 >> 8);
    uint32_t bits = 0;
    for (int i = 0; i < 16; ++i)
        bits |= uint32_t(f.index[i]) << (2 * i);
    for (int b = 0; b < 4; ++b)
        block[4 + b] = uint8_t(bits >> (8 * b));
}

// The best fit of either endpoint order: four-colour (c0 > c1) and, unless
// `four_only`, three-colour (c0 <= c1).
Fit best_order(const uint8_t* rgba, int a, int b, bool four_only)
{
    Fit best = fit(rgba, std::max(a, b), std::min(a, b), four_only);
    if (!four_only && a != b) {
        const Fit three = fit(rgba, std::min(a, b), std::max(a, b), false);
        if (three.error < best.error)
            best = three;
    }
    return best;
}

// The ends of the colours' extent along their principal axis (power
// iteration from the covariance's largest diagonal), in 8-bit units.
void principal_ends(const uint8_t* rgba, double e0[3], double e1[3])
{
    double mean[3] = {}, cov[6] = {};
    for (int i = 0; i < 16; ++i)
        for (int c = 0; c < 3; ++c)
            mean[c] += rgba[4 * i + c] / 16.0;
    for (int i = 0; i < 16; ++i) {
        const double d[3] = {rgba[4 * i] - mean[0], rgba[4 * i + 1] - mean[1], rgba[4 * i + 2] - mean[2]};
        cov[0] += d[0] * d[0], cov[1] += d[0] * d[1], cov[2] += d[0] * d[2];
        cov[3] += d[1] * d[1], cov[4] += d[1] * d[2], cov[5] += d[2] * d[2];
    }
    double axis[3] = {cov[0], cov[3], cov[5]};
    for (int it = 0; it < 8; ++it) {
        const double n[3] = {cov[0] * axis[0] + cov[1] * axis[1] + cov[2] * axis[2],
                             cov[1] * axis[0] + cov[3] * axis[1] + cov[4] * axis[2],
                             cov[2] * axis[0] + cov[4] * axis[1] + cov[5] * axis[2]};
        const double len = std::max({std::abs(n[0]), std::abs(n[1]), std::abs(n[2])});
        if (!(len > 0))
            break;
        for (int c = 0; c < 3; ++c)
            axis[c] = n[c] / len;
    }
    double tmin = 1e30, tmax = -1e30;
    for (int i = 0; i < 16; ++i) {
        const double t = (rgba[4 * i] - mean[0]) * axis[0] + (rgba[4 * i + 1] - mean[1]) * axis[1] +
                         (rgba[4 * i + 2] - mean[2]) * axis[2];
        tmin = std::min(tmin, t);
        tmax = std::max(tmax, t);
    }
    const double len2 = axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2];
    for (int c = 0; c < 3; ++c) {
        e0[c] = mean[c] + (len2 > 0 ? tmax * axis[c] / len2 : 0);
        e1[c] = mean[c] + (len2 > 0 ? tmin * axis[c] / len2 : 0);
    }
}

// Up to `steps` rounds of single steps of either endpoint on the 565 grid,
// the best of each round kept while it helps; each step tried in both
// endpoint orders unless `same_order` (half the work: the order of the fit
// being stepped).
Fit step_endpoints(const uint8_t* rgba, Fit best, int steps, bool four_only, bool same_order)
{
    for (int it = 0; it < steps; ++it) {
        Fit improved = best;
        for (int end = 0; end < 2; ++end)
            for (int field = 0; field < 3; ++field)
                for (int delta : {-1, 1}) {
                    static constexpr int shift[3] = {11, 5, 0}, top[3] = {31, 63, 31};
                    int c[2] = {best.c0, best.c1};
                    const int q = ((c[end] >> shift[field]) & top[field]) + delta;
                    if (q < 0 || q > top[field])
                        continue;
                    c[end] = (c[end] & ~(top[field] << shift[field])) | (q << shift[field]);
                    const bool three = !four_only && best.c0 <= best.c1;
                    const Fit trial = !same_order ? best_order(rgba, c[0], c[1], four_only)
                                      : three     ? fit(rgba, std::min(c[0], c[1]), std::max(c[0], c[1]), false)
                                                  : fit(rgba, std::max(c[0], c[1]), std::min(c[0], c[1]), four_only);
                    if (trial.error < improved.error)
                        improved = trial;
                }
        if (improved.error >= best.error)
            break;
        best = improved;
    }
    return best;
}

Fit encode_colour(const uint8_t* rgba, int effort, bool four_only)
{
    bool flat = true;
    for (int i = 1; i < 16 && flat; ++i)
        flat = std::memcmp(rgba, rgba + 4 * i, 3) == 0;
    if (flat)
        return one_colour(rgba, four_only);
    double e0[3], e1[3];
    principal_ends(rgba, e0, e1);
    Fit best = best_order(rgba, to565(e0), to565(e1), four_only);
    // The bounding box's corners too, where the colours do not lie along one axis.
    double hi[3] = {0, 0, 0}, lo[3] = {255, 255, 255};
    for (int i = 0; i < 16; ++i)
        for (int c = 0; c < 3; ++c) {
            hi[c] = std::max(hi[c], double(rgba[4 * i + c]));
            lo[c] = std::min(lo[c], double(rgba[4 * i + c]));
        }
    if (const Fit box = best_order(rgba, to565(hi), to565(lo), four_only); box.error < best.error)
        best = box;
    // Least squares from the indices, while it helps.
    const int rounds = 1 + std::clamp(effort, 0, 100) / 25;
    for (int it = 0; it < rounds; ++it) {
        const bool three = best.c0 <= best.c1 && !four_only;
        if (!refit(rgba, best, three, e0, e1))
            break;
        const Fit next = best_order(rgba, to565(e0), to565(e1), four_only);
        if (next.error >= best.error)
            break;
        best = next;
    }
    // Efforts 1 to 9 take one round of steps in the fit's own order.
    const int e = std::clamp(effort, 0, 100);
    return step_endpoints(rgba, best, e < 10 ? (e > 0) : e / 10, four_only, e < 10);
}

}  // namespace

void encode_bc1(const uint8_t rgba[64], uint8_t block[8], int effort)
{
    pack(encode_colour(rgba, effort, false), block);
}

void decode_bc1(const uint8_t block[8], uint8_t rgba[64])
{
    const int c0 = block[0] | (block[1] << 8), c1 = block[2] | (block[3] << 8);
    const std::array<Rgb, 4> p = palette(c0, c1, false);
    const uint32_t bits = uint32_t(block[4]) | uint32_t(block[5]) << 8 | uint32_t(block[6]) << 16 |
                          uint32_t(block[7]) << 24;
    for (int i = 0; i < 16; ++i) {
        const int k = int((bits >> (2 * i)) & 3);
        rgba[4 * i] = uint8_t(p[size_t(k)].r);
        rgba[4 * i + 1] = uint8_t(p[size_t(k)].g);
        rgba[4 * i + 2] = uint8_t(p[size_t(k)].b);
        rgba[4 * i + 3] = c0 <= c1 && k == 3 ? 0 : 255;
    }
}

void encode_bc3(const uint8_t rgba[64], uint8_t block[16], int effort)
{
    uint8_t alpha[16];
    for (int i = 0; i < 16; ++i)
        alpha[i] = rgba[4 * i + 3];
    encode_bc4(alpha, block, effort);
    pack(encode_colour(rgba, effort, true), block + 8);
}

void decode_bc3(const uint8_t block[16], uint8_t rgba[64])
{
    uint8_t alpha[16];
    decode_bc4(block, alpha);
    const int c0 = block[8] | (block[9] << 8), c1 = block[10] | (block[11] << 8);
    const std::array<Rgb, 4> p = palette(c0, c1, true);
    const uint32_t bits = uint32_t(block[12]) | uint32_t(block[13]) << 8 | uint32_t(block[14]) << 16 |
                          uint32_t(block[15]) << 24;
    for (int i = 0; i < 16; ++i) {
        const Rgb& c = p[size_t((bits >> (2 * i)) & 3)];
        rgba[4 * i] = uint8_t(c.r);
        rgba[4 * i + 1] = uint8_t(c.g);
        rgba[4 * i + 2] = uint8_t(c.b);
        rgba[4 * i + 3] = alpha[i];
    }
}

}  // namespace mip
