// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// BC6H, unsigned (DXGI_FORMAT_BC6H_UF16, VK_FORMAT_BC6H_UFLOAT_BLOCK): a 4x4
// block of half-float RGB in 16 bytes, as Direct3D 11's "BC6H Format" page
// specifies it. Fourteen modes: one region (endpoints of 10 to 16 bits, 4-bit
// indices) or two (one of 32 partitions, BC7's first 32, 3-bit indices), the
// endpoints stored whole or as deltas from the first.
//
// The decoder's palette is linear in u = 64/31 of a value's half bits (the
// unquantised endpoints, then `* 31 >> 6`), so the encoder works there: each
// region's endpoints along its texels' principal axis, refined by least
// squares; the error it minimises is the squared difference of half bits,
// close to a relative error in linear light (as every BC6H encoder does).
#include "mip/block/bc.h"

#include "block/bc7_tables.h"
#include "block/lanes.h"
#include "core/cpu_dispatch.h"
#include "mip/core/error.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <string_view>

namespace mip {

namespace {

// Eight texels to an instruction in evaluate (lanes.h).
#pragma GCC diagnostic ignored "-Wpsabi"

using detail::bc7_anchor2;
using detail::bc7_partitions2;
using detail::bc7_weight_rule;
using detail::bc7_weights;
using detail::Bc7WeightRule;
using detail::f64x8;
using detail::i32x8;
using detail::i64x8;
using detail::lane_ids;
using detail::lanes;
using detail::low_bytes;
using detail::u32x8;
using detail::u8x8;

// A mode: its mode bits and their value, regions, whether the endpoints after
// the first are deltas, the bits of the first endpoint and of the deltas (of
// every endpoint when not transformed), and where the header's bits go, in
// stream order after the mode bits: a field (r, g or b; then w, x, y or z:
// region 0's endpoints A and B, region 1's A and B; or d, the partition) and
// its bits, "4" one bit, "0-9" ascending, "15-10" descending.
struct Bc6Mode {
    int value, mode_bits, regions;
    bool transformed;
    int precision;
    std::array<int, 3> delta;
    std::string_view layout;
};

constexpr std::string_view two_tail = "d0-4";
constexpr std::array<Bc6Mode, 14> modes{{
    {0, 2, 2, true, 10, {5, 5, 5},
     "gy4 by4 bz4 rw0-9 gw0-9 bw0-9 rx0-4 gz4 gy0-3 gx0-4 bz0 gz0-3 bx0-4 bz1 by0-3 ry0-4 bz2 rz0-4 bz3"},
    {1, 2, 2, true, 7, {6, 6, 6},
     "gy5 gz4 gz5 rw0-6 bz0 bz1 by4 gw0-6 by5 bz2 gy4 bw0-6 bz3 bz5 bz4 rx0-5 gy0-3 gx0-5 gz0-3 bx0-5 by0-3 "
     "ry0-5 rz0-5"},
    {2, 5, 2, true, 11, {5, 4, 4},
     "rw0-9 gw0-9 bw0-9 rx0-4 rw10 gy0-3 gx0-3 gw10 bz0 gz0-3 bx0-3 bw10 bz1 by0-3 ry0-4 bz2 rz0-4 bz3"},
    {6, 5, 2, true, 11, {4, 5, 4},
     "rw0-9 gw0-9 bw0-9 rx0-3 rw10 gz4 gy0-3 gx0-4 gw10 gz0-3 bx0-3 bw10 bz1 by0-3 ry0-3 bz0 bz2 rz0-3 gy4 bz3"},
    {10, 5, 2, true, 11, {4, 4, 5},
     "rw0-9 gw0-9 bw0-9 rx0-3 rw10 by4 gy0-3 gx0-3 gw10 bz0 gz0-3 bx0-4 bw10 by0-3 ry0-3 bz1 bz2 rz0-3 bz4 bz3"},
    {14, 5, 2, true, 9, {5, 5, 5},
     "rw0-8 by4 gw0-8 gy4 bw0-8 bz4 rx0-4 gz4 gy0-3 gx0-4 bz0 gz0-3 bx0-4 bz1 by0-3 ry0-4 bz2 rz0-4 bz3"},
    {18, 5, 2, true, 8, {6, 5, 5},
     "rw0-7 gz4 by4 gw0-7 bz2 gy4 bw0-7 bz3 bz4 rx0-5 gy0-3 gx0-4 bz0 gz0-3 bx0-4 bz1 by0-3 ry0-5 rz0-5"},
    {22, 5, 2, true, 8, {5, 6, 5},
     "rw0-7 bz0 by4 gw0-7 gy5 gy4 bw0-7 gz5 bz4 rx0-4 gz4 gy0-3 gx0-5 gz0-3 bx0-4 bz1 by0-3 ry0-4 bz2 rz0-4 bz3"},
    {26, 5, 2, true, 8, {5, 5, 6},
     "rw0-7 bz1 by4 gw0-7 by5 gy4 bw0-7 bz5 bz4 rx0-4 gz4 gy0-3 gx0-4 bz0 gz0-3 bx0-5 by0-3 ry0-4 bz2 rz0-4 bz3"},
    {30, 5, 2, false, 6, {6, 6, 6},
     "rw0-5 gz4 bz0 bz1 by4 gw0-5 gy5 by5 bz2 gy4 bw0-5 gz5 bz3 bz5 bz4 rx0-5 gy0-3 gx0-5 gz0-3 bx0-5 by0-3 "
     "ry0-5 rz0-5"},
    {3, 5, 1, false, 10, {10, 10, 10}, "rw0-9 gw0-9 bw0-9 rx0-9 gx0-9 bx0-9"},
    {7, 5, 1, true, 11, {9, 9, 9}, "rw0-9 gw0-9 bw0-9 rx0-8 rw10 gx0-8 gw10 bx0-8 bw10"},
    {11, 5, 1, true, 12, {8, 8, 8}, "rw0-9 gw0-9 bw0-9 rx0-7 rw11 rw10 gx0-7 gw11 gw10 bx0-7 bw11 bw10"},
    {15, 5, 1, true, 16, {4, 4, 4}, "rw0-9 gw0-9 bw0-9 rx0-3 rw15-10 gx0-3 gw15-10 bx0-3 bw15-10"},
}};

constexpr int partition_field = 12;  // after the 12 endpoint fields (end * 3 + channel)

// A mode's header as a list of (field, bit), one per stream bit from the
// mode bits on.
struct Layout {
    int count = 0;
    std::array<int8_t, 82> field{}, bit{};
};

Layout parse_layout(const Bc6Mode& m)
{
    Layout l;
    const auto add = [&l](int field, int bit) {
        l.field[size_t(l.count)] = int8_t(field);
        l.bit[size_t(l.count++)] = int8_t(bit);
    };
    const auto parse = [&](std::string_view text) {
        while (!text.empty()) {
            const size_t space = text.find(' ');
            const std::string_view token = text.substr(0, space);
            text = space == std::string_view::npos ? std::string_view{} : text.substr(space + 1);
            int field = partition_field;
            size_t at = 1;
            if (token[0] != 'd') {
                field = 3 * int(std::string_view("wxyz").find(token[1])) + int(std::string_view("rgb").find(token[0]));
                at = 2;
            }
            int from = 0, to = 0;
            size_t i = at;
            while (i < token.size() && token[i] != '-')
                from = from * 10 + (token[i++] - '0');
            to = from;
            if (i < token.size()) {
                to = 0;
                for (++i; i < token.size(); ++i)
                    to = to * 10 + (token[i] - '0');
            }
            for (int b = from;; b += to >= from ? 1 : -1) {
                add(field, b);
                if (b == to)
                    break;
            }
        }
    };
    parse(m.layout);
    if (m.regions == 2)
        parse(two_tail);
    return l;
}

// Every mode's header fills the bits before its indices, each endpoint
// field's bits once: the mode's precision for A0 and for all of an
// untransformed mode's, its deltas' for the rest; the partition's five.
void check_layout(const Bc6Mode& m, const Layout& l)
{
    MIP_ASSERT(m.mode_bits + l.count == (m.regions == 2 ? 82 : 65));
    for (int f = 0; f < 2 * m.regions * 3 + (m.regions == 2); ++f) {
        const int field = f == 2 * m.regions * 3 ? partition_field : f;
        const int want = field == partition_field       ? 5
                         : field < 3 || !m.transformed ? m.precision
                                                        : m.delta[size_t(field % 3)];
        int seen = 0;
        for (int i = 0; i < l.count; ++i)
            if (l.field[size_t(i)] == field) {
                MIP_ASSERT(l.bit[size_t(i)] < want && !(seen >> l.bit[size_t(i)] & 1));
                seen |= 1 << l.bit[size_t(i)];
            }
        MIP_ASSERT(seen == (1 << want) - 1);
    }
}

const std::array<Layout, 14>& layouts()
{
    static const std::array<Layout, 14> all = [] {
        std::array<Layout, 14> l;
        for (size_t i = 0; i < modes.size(); ++i) {
            l[i] = parse_layout(modes[i]);
            check_layout(modes[i], l[i]);
        }
        return l;
    }();
    return all;
}

struct Bits {
    uint64_t word[2] = {};
    int get(int at) const { return int((word[at >> 6] >> (at & 63)) & 1); }
    void set(int at, int b) { word[at >> 6] |= uint64_t(b & 1) << (at & 63); }
    int read(int at, int n) const
    {
        int v = 0;
        for (int i = 0; i < n; ++i)
            v |= get(at + i) << i;
        return v;
    }
    void write(int at, int n, int v)
    {
        for (int i = 0; i < n; ++i)
            set(at + i, v >> i);
    }
};

int unquantise(int q, int bits)
{
    if (bits >= 15)
        return q;
    if (q == 0)
        return 0;
    if (q == (1 << bits) - 1)
        return 0xffff;
    return ((q << 16) + 0x8000) >> bits;
}

int sign_extend(int v, int bits) { return (v & (1 << (bits - 1))) ? v - (1 << bits) : v; }

// The decoded half bits of weight w between unquantised endpoints a and b.
int interpolate(int a, int b, int w) { return (((a * (64 - w) + b * w + 32) >> 6) * 31) >> 6; }

int region_of(int regions, int partition, int texel)
{
    return regions == 2 ? (bc7_partitions2[partition] >> texel) & 1 : 0;
}

int anchor_of(int region, int partition) { return region == 0 ? 0 : bc7_anchor2[partition]; }

// An encoding of a block: a mode, a partition, the stored endpoint values
// (after the first as deltas when transformed) and indices.
struct Encoding {
    int mode = 10, partition = 0;
    int stored[4][3] = {};
    uint8_t index[16] = {};
    int64_t error = INT64_MAX;
};

// Endpoints in u (64/31 of half bits), region r's A and B at [2r] and [2r + 1].
struct Ends {
    double e[4][3] = {};
};

// A block's texels: as stored (RGB half bits, none negative or infinite)
// and channel by channel, for evaluate's lanes.
struct Texels {
    uint16_t rgb[48];
    alignas(32) int32_t channel[3][16];
};

int quantise(double u, int bits)
{
    const int top = (1 << bits) - 1;
    const double q = bits >= 16 ? u : (u * double(1 << bits) - 32768.0) / 65536.0;
    return std::clamp(int(std::floor(q + 0.5)), 0, top);
}

// Each texel's entry nearest its projection on the line from its region's
// first entry to its last, or either neighbour of that one (the steps'
// unevenness and rounding), among the first half for an anchor, for the
// quantised ends q; eight texels at a time (lanes.h), each lane with its
// region's ends. The squared differences of half bits (each below 2^30) sum
// in unsigned 32 bits, compared biased by 2^31 as signed.
void index_texels(const Texels& texels, const Bc6Mode& mode, const int q[4][3], Encoding& out)
{
    const int partition = out.partition;
    const int index_bits = mode.regions == 2 ? 3 : 4, entries = 1 << index_bits;
    const Bc7WeightRule rule = bc7_weight_rule(index_bits);
    int a[2][3] = {}, b[2][3] = {}, first[2][3] = {};
    double direction[2][3] = {}, scale[2] = {};
    for (int r = 0; r < mode.regions; ++r) {
        double length2 = 0;
        for (int c = 0; c < 3; ++c) {
            a[r][c] = unquantise(q[2 * r][c], mode.precision);
            b[r][c] = unquantise(q[2 * r + 1][c], mode.precision);
            first[r][c] = interpolate(a[r][c], b[r][c], 0);
            direction[r][c] = interpolate(a[r][c], b[r][c], 64) - first[r][c];
            length2 += direction[r][c] * direction[r][c];
        }
        scale[r] = length2 > 0 ? (entries - 1) / length2 : 0;
    }
    const int regions = mode.regions == 2 ? bc7_partitions2[partition] : 0;  // a bit per texel in region 1
    const int anchor = mode.regions == 2 ? bc7_anchor2[partition] : 0;
    out.error = 0;
    for (int h = 0; h < 16; h += 8) {
        const i32x8 texel = lane_ids + h;
        const i32x8 second = ((i32x8{} + regions) >> texel & 1) != 0;
        const i64x8 second64 = __builtin_convertvector(second, i64x8);
        const i32x8 limit = (texel == 0) | (second & (texel == anchor)) ? i32x8{} + entries / 2 : i32x8{} + entries;
        i32x8 t[3], lo[3], hi[3];
        f64x8 along = {};
        for (int c = 0; c < 3; ++c) {
            t[c] = lanes(texels.channel[c] + h);
            lo[c] = second ? i32x8{} + a[1][c] : i32x8{} + a[0][c];
            hi[c] = second ? i32x8{} + b[1][c] : i32x8{} + b[0][c];
            const i32x8 from = t[c] - (second ? i32x8{} + first[1][c] : i32x8{} + first[0][c]);
            along += __builtin_convertvector(from, f64x8) *
                     (second64 ? f64x8{} + direction[1][c] : f64x8{} + direction[0][c]);
        }
        // Truncated, not floored: the two differ below 0 only, where both
        // are clamped to 0.
        const f64x8 x = along * (second64 ? f64x8{} + scale[1] : f64x8{} + scale[0]) + 0.5;
        i32x8 guess = __builtin_convertvector(x, i32x8);
        guess = guess > 0 ? guess : 0;
        guess = guess < limit - 1 ? guess : limit - 1;
        i32x8 best = i32x8{} + INT32_MAX, best_k = {};
        for (int j = -1; j <= 1; ++j) {
            i32x8 k = guess + j;
            k = k > 0 ? k : 0;
            k = k < limit - 1 ? k : limit - 1;
            const i32x8 w = (k * rule.a + rule.b) >> 3;
            u32x8 e = {};
            for (int c = 0; c < 3; ++c) {
                const i32x8 d = ((((lo[c] * (64 - w) + hi[c] * w + 32) >> 6) * 31) >> 6) - t[c];
                e += u32x8(d * d);
            }
            const i32x8 biased = i32x8(e ^ 0x80000000u), less = biased < best;
            best = less ? biased : best;
            best_k = less ? k : best_k;
        }
        for (int l = 0; l < 8; ++l)
            out.error += int64_t(uint32_t(best[l]) ^ 0x80000000u);
        const u8x8 index = low_bytes(best_k);
        std::memcpy(out.index + h, &index, sizeof index);
    }
}

// Mode m's best encoding of the texels from endpoints `ends` (whose anchors
// already sit nearer A): quantised to the mode's bits, deltas clamped to
// theirs, each texel's nearest entry.
MIP_ROW_CLONES __attribute__((flatten)) Encoding evaluate(const Texels& texels, int m, int partition, const Ends& ends)
{
    const Bc6Mode& mode = modes[size_t(m)];
    Encoding out;
    out.mode = m;
    out.partition = partition;
    const int ends_count = 2 * mode.regions, top = (1 << mode.precision) - 1;
    int q[4][3] = {};
    for (int k = 0; k < ends_count; ++k)
        for (int c = 0; c < 3; ++c)
            q[k][c] = quantise(ends.e[k][c], mode.precision);
    for (int c = 0; c < 3; ++c) {
        out.stored[0][c] = q[0][c];
        for (int k = 1; k < ends_count; ++k) {
            if (!mode.transformed) {
                out.stored[k][c] = q[k][c];
                continue;
            }
            const int limit = 1 << (mode.delta[size_t(c)] - 1);
            const int d = std::clamp(q[k][c] - q[0][c], -limit, limit - 1);
            q[k][c] = std::clamp(q[0][c] + d, 0, top);
            out.stored[k][c] = (q[k][c] - q[0][c]) & ((1 << mode.delta[size_t(c)]) - 1);
        }
    }
    index_texels(texels, mode, q, out);
    return out;
}

// The texels of region r in u, their count.
int region_texels(const uint16_t* texels, int regions, int partition, int r, double u[16][3])
{
    int n = 0;
    for (int t = 0; t < 16; ++t)
        if (region_of(regions, partition, t) == r) {
            for (int c = 0; c < 3; ++c)
                u[n][c] = texels[3 * t + c] * (64.0 / 31.0);
            ++n;
        }
    return n;
}

// The ends of n points' extent along their principal axis, and the squared
// distance of the points from that line.
double principal_ends(const double u[16][3], int n, double a[3], double b[3])
{
    double mean[3] = {}, cov[6] = {};
    for (int i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c)
            mean[c] += u[i][c] / n;
    for (int i = 0; i < n; ++i) {
        const double d[3] = {u[i][0] - mean[0], u[i][1] - mean[1], u[i][2] - mean[2]};
        cov[0] += d[0] * d[0], cov[1] += d[0] * d[1], cov[2] += d[0] * d[2];
        cov[3] += d[1] * d[1], cov[4] += d[1] * d[2], cov[5] += d[2] * d[2];
    }
    // Power iteration from the covariance's row of the largest diagonal.
    const int row[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
    const int j = cov[0] >= cov[3] && cov[0] >= cov[5] ? 0 : cov[3] >= cov[5] ? 1 : 2;
    double axis[3] = {cov[row[j][0]], cov[row[j][1]], cov[row[j][2]]};
    if (!(cov[row[j][j]] > 0))
        axis[0] = axis[1] = axis[2] = 1;
    for (int it = 0; it < 8; ++it) {
        const double v[3] = {cov[0] * axis[0] + cov[1] * axis[1] + cov[2] * axis[2],
                             cov[1] * axis[0] + cov[3] * axis[1] + cov[4] * axis[2],
                             cov[2] * axis[0] + cov[4] * axis[1] + cov[5] * axis[2]};
        const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        if (!(len > 0))
            break;
        for (int c = 0; c < 3; ++c)
            axis[c] = v[c] / len;
    }
    const double norm = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
    for (int c = 0; c < 3; ++c)
        axis[c] /= norm;
    double lo = 0, hi = 0, off = 0;
    for (int i = 0; i < n; ++i) {
        double t = 0, d2 = 0;
        for (int c = 0; c < 3; ++c)
            t += (u[i][c] - mean[c]) * axis[c];
        for (int c = 0; c < 3; ++c) {
            const double d = u[i][c] - mean[c];
            d2 += d * d;
        }
        lo = std::min(lo, t);
        hi = std::max(hi, t);
        off += d2 - t * t;
    }
    for (int c = 0; c < 3; ++c) {
        a[c] = std::clamp(mean[c] + lo * axis[c], 0.0, 65535.0);
        b[c] = std::clamp(mean[c] + hi * axis[c], 0.0, 65535.0);
    }
    return std::max(off, 0.0);
}

// Each region's anchor nearer its A: the ends swapped where it is not.
void orient(const uint16_t* texels, int regions, int partition, Ends& ends)
{
    for (int r = 0; r < regions; ++r) {
        const uint16_t* t = texels + 3 * anchor_of(r, partition);
        double along = 0, length = 0;
        for (int c = 0; c < 3; ++c) {
            const double ab = ends.e[2 * r + 1][c] - ends.e[2 * r][c];
            along += (t[c] * (64.0 / 31.0) - ends.e[2 * r][c]) * ab;
            length += ab * ab;
        }
        if (along > 0.5 * length)
            for (int c = 0; c < 3; ++c)
                std::swap(ends.e[2 * r][c], ends.e[2 * r + 1][c]);
    }
}

// Least squares: the ends that best give the texels through `e`'s weights.
bool refit(const uint16_t* texels, const Encoding& e, Ends& ends)
{
    const Bc6Mode& mode = modes[size_t(e.mode)];
    const uint8_t* w = bc7_weights(mode.regions == 2 ? 3 : 4);
    for (int r = 0; r < mode.regions; ++r) {
        double aa = 0, ab = 0, bb = 0, ax[3] = {}, bx[3] = {};
        for (int t = 0; t < 16; ++t) {
            if (region_of(mode.regions, e.partition, t) != r)
                continue;
            const double b = w[e.index[t]] / 64.0, a = 1 - b;
            aa += a * a, ab += a * b, bb += b * b;
            for (int c = 0; c < 3; ++c) {
                const double u = texels[3 * t + c] * (64.0 / 31.0);
                ax[c] += a * u;
                bx[c] += b * u;
            }
        }
        const double det = aa * bb - ab * ab;
        if (std::abs(det) < 1e-9)
            return false;
        for (int c = 0; c < 3; ++c) {
            ends.e[2 * r][c] = std::clamp((bb * ax[c] - ab * bx[c]) / det, 0.0, 65535.0);
            ends.e[2 * r + 1][c] = std::clamp((aa * bx[c] - ab * ax[c]) / det, 0.0, 65535.0);
        }
    }
    return true;
}

// The best of the modes of `regions` regions for one partition, its ends
// refined by `rounds` of least squares in that mode.
Encoding best_for(const Texels& block, int regions, int partition, int rounds)
{
    const uint16_t* texels = block.rgb;
    Ends ends;
    for (int r = 0; r < regions; ++r) {
        double u[16][3];
        const int n = region_texels(texels, regions, partition, r, u);
        principal_ends(u, n, ends.e[2 * r], ends.e[2 * r + 1]);
    }
    orient(texels, regions, partition, ends);
    Encoding best;
    for (size_t m = 0; m < modes.size(); ++m)
        if (modes[m].regions == regions)
            if (Encoding next = evaluate(block, int(m), partition, ends); next.error < best.error)
                best = next;
    for (int round = 0; round < rounds && best.error > 0; ++round) {
        Ends refined;
        if (!refit(texels, best, refined))
            break;
        orient(texels, regions, partition, refined);
        Encoding next = evaluate(block, best.mode, partition, refined);
        if (next.error >= best.error)
            break;
        best = next;
    }
    return best;
}

// The squared distance of a region's texels from their principal line: the
// covariance's trace less its largest eigenvalue (power iteration), from the
// region's sums of u and of its products (sums[0..2]; [3..8]: uu, ug... in
// the covariance's upper triangle order).
double spread(const double sums[9], int n)
{
    if (n < 2)
        return 0;
    double cov[6];
    const int pair[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
    for (int k = 0; k < 6; ++k)
        cov[k] = sums[3 + k] - sums[pair[k][0]] * sums[pair[k][1]] / n;
    const int row[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
    const int j = cov[0] >= cov[3] && cov[0] >= cov[5] ? 0 : cov[3] >= cov[5] ? 1 : 2;
    double v[3] = {cov[row[j][0]], cov[row[j][1]], cov[row[j][2]]};
    const double trace = cov[0] + cov[3] + cov[5];
    double lambda = 0;
    for (int it = 0; it < 4; ++it) {
        const double len2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
        if (!(len2 > 0))
            return std::max(trace, 0.0);
        const double w[3] = {cov[0] * v[0] + cov[1] * v[1] + cov[2] * v[2],
                             cov[1] * v[0] + cov[3] * v[1] + cov[4] * v[2],
                             cov[2] * v[0] + cov[4] * v[1] + cov[5] * v[2]};
        lambda = (v[0] * w[0] + v[1] * w[1] + v[2] * w[2]) / len2;
        std::copy_n(w, 3, v);
    }
    return std::max(trace - lambda, 0.0);
}

// The 32 partitions, each with the summed spread of its two regions.
void spread_ranking(const uint16_t* texels, std::array<std::pair<double, int>, 32>& ranked)
{
    double m[16][9], total[9] = {};
    for (int t = 0; t < 16; ++t) {
        const double u[3] = {texels[3 * t] * (64.0 / 31.0), texels[3 * t + 1] * (64.0 / 31.0),
                             texels[3 * t + 2] * (64.0 / 31.0)};
        const double v[9] = {u[0], u[1], u[2], u[0] * u[0], u[0] * u[1], u[0] * u[2], u[1] * u[1], u[1] * u[2], u[2] * u[2]};
        for (int k = 0; k < 9; ++k) {
            m[t][k] = v[k];
            total[k] += v[k];
        }
    }
    for (int p = 0; p < 32; ++p) {
        double one[9] = {}, zero[9];
        int n = 0;
        for (int t = 0; t < 16; ++t)
            if ((bc7_partitions2[p] >> t) & 1) {
                ++n;
                for (int k = 0; k < 9; ++k)
                    one[k] += m[t][k];
            }
        for (int k = 0; k < 9; ++k)
            zero[k] = total[k] - one[k];
        ranked[size_t(p)] = {spread(zero, 16 - n) + spread(one, n), p};
    }
}

// The 32 partitions, each with the error of its regions' principal ends in
// the untransformed two-region mode (6 bits an endpoint, no deltas).
void untransformed_ranking(const Texels& block, std::array<std::pair<double, int>, 32>& ranked)
{
    const uint16_t* texels = block.rgb;
    constexpr int untransformed = 9;  // modes[9]: value 30, 6666
    static_assert(!modes[untransformed].transformed && modes[untransformed].regions == 2);
    for (int p = 0; p < 32; ++p) {
        Ends ends;
        for (int r = 0; r < 2; ++r) {
            double u[16][3];
            principal_ends(u, region_texels(texels, 2, p, r, u), ends.e[2 * r], ends.e[2 * r + 1]);
        }
        orient(texels, 2, p, ends);
        ranked[size_t(p)] = {double(evaluate(block, untransformed, p, ends).error), p};
    }
}

void pack(const Encoding& e, uint8_t block[16])
{
    const Bc6Mode& mode = modes[size_t(e.mode)];
    const Layout& layout = layouts()[size_t(e.mode)];
    Bits bits;
    bits.write(0, mode.mode_bits, mode.value);
    for (int i = 0; i < layout.count; ++i) {
        const int f = layout.field[size_t(i)], b = layout.bit[size_t(i)];
        const int v = f == partition_field ? e.partition : e.stored[f / 3][f % 3];
        bits.set(mode.mode_bits + i, v >> b);
    }
    int at = mode.mode_bits + layout.count;
    const int index_bits = mode.regions == 2 ? 3 : 4;
    for (int t = 0; t < 16; ++t) {
        const int r = region_of(mode.regions, e.partition, t);
        const int n = t == anchor_of(r, e.partition) ? index_bits - 1 : index_bits;
        bits.write(at, n, e.index[t]);
        at += n;
    }
    for (int i = 0; i < 16; ++i)
        block[i] = uint8_t(bits.word[i / 8] >> (8 * (i % 8)));
}

// A half's bits as BC6H_UF16 can hold them: negatives and NaN 0, infinity
// the largest finite value.
uint16_t storable(uint16_t h)
{
    if (h & 0x8000)
        return 0;
    if ((h & 0x7c00) == 0x7c00)
        return (h & 0x3ff) ? 0 : 0x7bff;
    return h;
}

}  // namespace

void encode_bc6h(const uint16_t rgb[48], uint8_t block[16], int effort)
{
    Texels in;
    for (int i = 0; i < 48; ++i) {
        in.rgb[i] = storable(rgb[i]);
        in.channel[i % 3][i / 3] = in.rgb[i];
    }
    const uint16_t* texels = in.rgb;
    effort = std::clamp(effort, 0, 100);
    const int rounds = effort >= 75 ? 2 : 1;
    Encoding best = best_for(in, 1, 0, rounds);
    // The partitions whose regions lie nearest their lines, the best few
    // tried; from effort 25 also the few whose regions the untransformed
    // 6-bit mode fits best (where the deltas of the others are what limits
    // them: smooth gradients over a wide range).
    std::array<std::pair<double, int>, 32> ranked;
    spread_ranking(texels, ranked);
    const int tried = 1 + effort / 12;
    std::partial_sort(ranked.begin(), ranked.begin() + tried, ranked.end());
    uint32_t chosen = 0;
    for (int i = 0; i < tried; ++i)
        chosen |= 1u << ranked[size_t(i)].second;
    if (effort >= 25) {
        untransformed_ranking(in, ranked);
        const int more = effort / 25;
        std::partial_sort(ranked.begin(), ranked.begin() + more, ranked.end());
        for (int i = 0; i < more; ++i)
            chosen |= 1u << ranked[size_t(i)].second;
    }
    for (int p = 0; p < 32 && best.error > 0; ++p)
        if ((chosen >> p) & 1)
            if (Encoding two = best_for(in, 2, p, rounds); two.error < best.error)
                best = two;
    pack(best, block);
}

void decode_bc6h(const uint8_t block[16], uint16_t rgb[48])
{
    Bits bits;
    for (int i = 0; i < 16; ++i)
        bits.word[i / 8] |= uint64_t(block[i]) << (8 * (i % 8));
    const int low = bits.read(0, 2), value = low < 2 ? low : bits.read(0, 5);
    const auto* found = std::find_if(modes.begin(), modes.end(), [&](const Bc6Mode& m) { return m.value == value; });
    if (found == modes.end()) {  // reserved: zero
        std::fill_n(rgb, 48, uint16_t(0));
        return;
    }
    const Bc6Mode& mode = *found;
    const Layout& layout = layouts()[size_t(found - modes.begin())];
    int e[4][3] = {}, partition = 0;
    for (int i = 0; i < layout.count; ++i) {
        const int f = layout.field[size_t(i)], b = bits.get(mode.mode_bits + i) << layout.bit[size_t(i)];
        if (f == partition_field)
            partition |= b;
        else
            e[f / 3][f % 3] |= b;
    }
    const int ends_count = 2 * mode.regions, mask = (1 << mode.precision) - 1;
    int u[4][3];
    for (int c = 0; c < 3; ++c)
        for (int k = 0; k < ends_count; ++k) {
            if (mode.transformed && k > 0)
                e[k][c] = (e[0][c] + sign_extend(e[k][c], mode.delta[size_t(c)])) & mask;
            u[k][c] = unquantise(e[k][c], mode.precision);
        }
    const int index_bits = mode.regions == 2 ? 3 : 4;
    const uint8_t* w = bc7_weights(index_bits);
    int at = mode.mode_bits + layout.count;
    for (int t = 0; t < 16; ++t) {
        const int r = region_of(mode.regions, partition, t);
        const int n = t == anchor_of(r, partition) ? index_bits - 1 : index_bits;
        const int k = bits.read(at, n);
        at += n;
        for (int c = 0; c < 3; ++c)
            rgb[3 * t + c] = uint16_t(interpolate(u[2 * r][c], u[2 * r + 1][c], w[k]));
    }
}

}  // namespace mip
