// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// BC7: each subset's endpoints fitted along its texels' principal axis,
// refined by least squares, quantised under the p-bits that land them
// nearest (every choice from effort 50); partitions ranked by how spread out
// their subsets are, the least spread ranked again by how far they lie off
// their principal axes, the best few encoded in full; modes tried by effort
// (6, 1, 3, 0 and 2, 5 with each rotation, 4; 7 with alpha) and the one of
// least squared error kept, a candidate left as soon as its error reaches
// the best one's. Opaque blocks decode opaque.
#include "block/bc7_bits.h"
#include "block/bc7_ranking.h"
#include "mip/block/bc.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace mip {

namespace {

using detail::Bc7Fields;
using detail::Bc7Mode;
using detail::bc7_modes;

// What one subset is fitted with: channels [first, last), their bits, the
// p-bit kind, the index bits.
struct SubsetSpec {
    bool every_pbit = true;  // try every p-bit choice, not only each endpoint's nearest
    int first = 0, last = 3;
    int colour_bits = 7, alpha_bits = 7;
    int pbits = 0;  // 0 none, 1 shared, 2 one per endpoint
    int index_bits = 4;
    bool opaque = false;  // alpha must decode to 255 (mode 6: p-bits 1)
};

struct SubsetFit {
    int q[2][4] = {};
    int p[2] = {};
    uint8_t index[16] = {};
    int error = 1 << 30;
};

struct Subset {  // only the first `count` texels are set
    int count = 0;
    int texel[16];
    float v[16][4];
};

// The nearest code to each 8-bit value, for every width and p-bit: one
// table of 256 per (bits 4..8, p-bit kind), built once; and for each index
// width, the last palette entry whose weight is at most each 0..64.
struct QuantiseTables {
    uint8_t code[9][3][256];   // [bits][0: no p-bit, 1: p = 0, 2: p = 1][value]
    uint8_t value[9][3][256];  // [bits][kind][code]: the code widened to 8 bits
    uint8_t below[5][65];      // [index bits][weight]
    QuantiseTables()
    {
        for (int bits = 4; bits <= 8; ++bits)  // BC7's widths: 4 (mode 0) to 8
            for (int kind = 0; kind < 3; ++kind) {
                for (int q = 0; q < (1 << bits); ++q)
                    value[bits][kind][q] = uint8_t(detail::bc7_expand(q, kind == 2, bits, kind != 0));
                for (int v = 0; v < 256; ++v) {
                    int best = 0, err = 1 << 30;
                    for (int q = 0; q < (1 << bits); ++q) {
                        const int d = detail::bc7_expand(q, kind == 2, bits, kind != 0) - v;
                        if (d * d < err) {
                            err = d * d;
                            best = q;
                        }
                    }
                    code[bits][kind][v] = uint8_t(best);
                }
            }
        for (int bits = 2; bits <= 4; ++bits)
            for (int weight = 0, k = 0; weight <= 64; ++weight) {
                while (k + 1 < (1 << bits) && detail::bc7_weights(bits)[k + 1] <= weight)
                    ++k;
                below[bits][weight] = uint8_t(k);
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

    explicit Codes(const SubsetSpec& s)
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
// 50 the next ones out too (rounding moves the palette off the line).
// Stops once the error reaches `cutoff`: such a fit is not kept.
template <int First, int Last, int Window>
void evaluate_near(const Subset& sub, const SubsetSpec& s, const Codes<First, Last>& codes, SubsetFit& f, int cutoff)
{
    const int n = 1 << s.index_bits;
    const uint8_t* w = detail::bc7_weights(s.index_bits);
    const uint8_t* below = quantise_tables().below[s.index_bits];
    int pal[4][16];  // [channel][entry]: each channel's loop runs over contiguous entries
    float a[4] = {}, d[4] = {}, dd = 0;
    for (int c = First; c < Last; ++c) {
        const int lo = codes.expand(c, f.q[0][c], f.p[0]), hi = codes.expand(c, f.q[1][c], f.p[1]);
        for (int k = 0; k < n; ++k)
            pal[c][k] = detail::bc7_interpolate(lo, hi, w[k]);
        a[c] = float(lo);
        d[c] = float(hi - lo);
        dd += d[c] * d[c];
    }
    const float scale = dd > 0 ? 64.0f / dd : 0.0f;
    f.error = 0;
    for (int i = 0; i < sub.count; ++i) {
        float t = 0;
        int v[4];
        for (int c = First; c < Last; ++c) {
            t += (sub.v[i][c] - a[c]) * d[c];
            v[c] = int(sub.v[i][c]);
        }
        const int k0 = below[int(std::min(std::max(t * scale, 0.0f), 64.0f))];
        // The candidates k0 - Window .. k0 + 1 + Window, clamped to the
        // palette; error and index as one key (the error above the index's
        // 4 bits): the least is the least error at the lowest index, taken
        // without a branch.
        int best = 1 << 30;
        for (int j = -Window; j <= 1 + Window; ++j) {
            const int k = std::min(std::max(k0 + j, 0), n - 1);
            int e = 0;
            for (int c = First; c < Last; ++c) {
                const int diff = pal[c][k] - v[c];
                e += diff * diff;
            }
            best = std::min(best, e << 4 | k);
        }
        f.index[i] = uint8_t(best & 15);
        f.error += best >> 4;
        if (f.error >= cutoff)
            return;
    }
}

template <int First, int Last>
void evaluate(const Subset& sub, const SubsetSpec& s, const Codes<First, Last>& codes, SubsetFit& f, int cutoff)
{
    if (s.every_pbit)
        evaluate_near<First, Last, 1>(sub, s, codes, f, cutoff);
    else
        evaluate_near<First, Last, 0>(sub, s, codes, f, cutoff);
}

// The p-bit pairs a subset may take.
int pbit_choices(const SubsetSpec& s, int out[4][2])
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
void try_endpoints(const Subset& sub, const SubsetSpec& s, const Codes<First, Last>& codes, const float e[2][4],
                   SubsetFit& f, int budget = 1 << 30)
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
        SubsetFit t;
        for (int j = 0; j < 2; ++j) {
            t.p[j] = choices[k][j];
            for (int c = First; c < Last; ++c)
                t.q[j][c] = codes.quantise(c, e[j][c], t.p[j]);
        }
        const int cutoff = std::min(f.error, budget);
        evaluate(sub, s, codes, t, cutoff);
        if (t.error < cutoff)  // finished, and better
            f = t;
    }
}

// The texels' extent along their principal axis (power iteration on the
// scatter matrix from the axis of the largest spread).
template <int First, int Last>
void principal_endpoints(const Subset& sub, float e[2][4])
{
    float mean[4] = {};
    for (int i = 0; i < sub.count; ++i)
        for (int c = First; c < Last; ++c)
            mean[c] += sub.v[i][c];
    for (int c = First; c < Last; ++c)
        mean[c] *= 1.0f / float(sub.count);
    float cov[4][4] = {};
    for (int i = 0; i < sub.count; ++i)
        for (int a = First; a < Last; ++a)
            for (int b = a; b < Last; ++b)
                cov[a][b] += (sub.v[i][a] - mean[a]) * (sub.v[i][b] - mean[b]);
    for (int a = First; a < Last; ++a)  // symmetric
        for (int b = First; b < a; ++b)
            cov[a][b] = cov[b][a];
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
    for (int i = 0; i < sub.count && len > 0; ++i) {
        float t = 0;
        for (int c = First; c < Last; ++c)
            t += (sub.v[i][c] - mean[c]) * axis[c];
        lo = std::min(lo, t);
        hi = std::max(hi, t);
    }
    if (len > 0) {
        lo /= len;
        hi /= len;
    }
    for (int c = First; c < Last; ++c) {
        e[0][c] = mean[c] + lo * axis[c];
        e[1][c] = mean[c] + hi * axis[c];
    }
}

// Least-squares endpoints for the fit's indices; false when every texel has
// the same weight (the system is singular).
template <int First, int Last>
bool least_squares(const Subset& sub, const SubsetSpec& s, const SubsetFit& f, float e[2][4])
{
    const uint8_t* w = detail::bc7_weights(s.index_bits);
    float aa = 0, ab = 0, bb = 0, ax[4] = {}, bx[4] = {};
    for (int i = 0; i < sub.count; ++i) {
        const float t = float(w[f.index[i]]) / 64.0f, u = 1 - t;
        aa += u * u;
        ab += u * t;
        bb += t * t;
        for (int c = First; c < Last; ++c) {
            ax[c] += u * sub.v[i][c];
            bx[c] += t * sub.v[i][c];
        }
    }
    const float det = aa * bb - ab * ab;
    if (std::abs(det) < 1e-6f)
        return false;
    for (int c = First; c < Last; ++c) {
        e[0][c] = (bb * ax[c] - ab * bx[c]) / det;
        e[1][c] = (aa * bx[c] - ab * ax[c]) / det;
    }
    return true;
}

template <int First, int Last>
SubsetFit fit_channels(const Subset& sub, const SubsetSpec& s, int rounds, int budget)
{
    const Codes<First, Last> codes(s);
    SubsetFit best;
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

// A subset's fit, by its channels: colour (0-3), colour and alpha (0-4), or
// alpha alone (3-4, modes 4 and 5). An opaque mode 6 fits colour alone:
// its alpha, 255 throughout, takes code 127 under p-bit 1 and adds nothing
// to any texel's projection or error. Only the last round's fits are left
// once their error reaches `budget`, what the candidate can still take
// before it loses: each round before starts from the indices of a
// finished fit (and may yet come under the budget).
SubsetFit fit_subset(const Subset& sub, const SubsetSpec& s, int rounds, int budget)
{
    if (s.first == 3)
        return fit_channels<3, 4>(sub, s, rounds, budget);
    if (s.last == 3)
        return fit_channels<0, 3>(sub, s, rounds, budget);
    if (!s.opaque)
        return fit_channels<0, 4>(sub, s, rounds, budget);
    SubsetSpec colour = s;
    colour.last = 3;
    SubsetFit fit = fit_channels<0, 3>(sub, colour, rounds, budget);
    fit.q[0][3] = fit.q[1][3] = 127;
    return fit;
}

// The subsets of a partition, texels as given (RGBA, 0..255).
std::array<Subset, 3> split(const float texels[16][4], int subsets, int partition)
{
    std::array<Subset, 3> out;
    for (int t = 0; t < 16; ++t) {
        Subset& s = out[size_t(detail::bc7_subset(subsets, partition, t))];
        s.texel[s.count] = t;
        std::copy_n(texels[t], 4, s.v[s.count]);
        ++s.count;
    }
    return out;
}

// Writes a subset's fit into the block's fields, its anchor's index made
// to fit one bit short (the endpoints swapped and the indices mirrored).
void place(Bc7Fields& f, const Subset& sub, const SubsetSpec& s, SubsetFit fit, int subset, bool second_set)
{
    const Bc7Mode& m = bc7_modes[f.mode];
    const int n = 1 << s.index_bits;
    const int anchor = detail::bc7_anchor(m.subsets, f.partition, subset);
    for (int i = 0; i < sub.count; ++i)
        if (sub.texel[i] == anchor && fit.index[i] >= n / 2) {
            for (int c = s.first; c < s.last; ++c)
                std::swap(fit.q[0][c], fit.q[1][c]);
            std::swap(fit.p[0], fit.p[1]);
            for (int k = 0; k < sub.count; ++k)
                fit.index[k] = uint8_t(n - 1 - fit.index[k]);
        }
    for (int j = 0; j < 2; ++j) {
        for (int c = s.first; c < s.last; ++c)
            f.endpoint[2 * subset + j][c] = fit.q[j][c];
        if (s.pbits)
            f.pbit[2 * subset + j] = fit.p[j];
    }
    for (int i = 0; i < sub.count; ++i)
        (second_set ? f.index2 : f.index)[sub.texel[i]] = fit.index[i];
}

struct Candidate {
    int error = 1 << 30;
    Bc7Fields fields;
};

SubsetSpec spec_of(int mode, bool opaque, int effort)
{
    const Bc7Mode& m = bc7_modes[mode];
    SubsetSpec s;
    s.last = m.alpha_bits ? 4 : 3;
    s.colour_bits = m.colour_bits;
    s.alpha_bits = m.alpha_bits;
    s.pbits = m.endpoint_pbits ? 2 : m.shared_pbits ? 1 : 0;
    s.index_bits = m.index_bits;
    s.opaque = opaque && mode == 6;
    s.every_pbit = effort >= 50;
    return s;
}

// One of modes 0, 1, 2, 3, 6, 7 at a partition; left unfinished, its error
// a lower bound, once that reaches `bound` (the best candidate's so far).
Candidate encode_partitioned(const float texels[16][4], int mode, int partition, bool opaque, int effort,
                             int bound = 1 << 30)
{
    const Bc7Mode& m = bc7_modes[mode];
    const SubsetSpec s = spec_of(mode, opaque, effort);
    const int rounds = 1 + effort / 40;
    Candidate c;
    c.fields.mode = mode;
    c.fields.partition = partition;
    c.error = 0;
    const std::array<Subset, 3> subs = split(texels, m.subsets, partition);
    for (int k = 0; k < m.subsets; ++k) {
        const SubsetFit fit = fit_subset(subs[size_t(k)], s, rounds, bound - c.error);
        c.error += fit.error;
        if (c.error >= bound)
            return c;
        place(c.fields, subs[size_t(k)], s, fit, k, false);
    }
    if (m.shared_pbits)  // pack writes each subset's first bit
        for (int k = 0; k < m.subsets; ++k)
            c.fields.pbit[2 * k + 1] = c.fields.pbit[2 * k];
    return c;
}

// Mode 4 or 5: colour and alpha with index sets of their own, one channel
// rotated into alpha's place; left unfinished as encode_partitioned is.
Candidate encode_separate(const float texels[16][4], int mode, int rotation, int selection, int effort, int bound)
{
    const int rounds = 1 + effort / 40;
    const Bc7Mode& m = bc7_modes[mode];
    float v[16][4];
    for (int t = 0; t < 16; ++t) {
        std::copy_n(texels[t], 4, v[t]);
        if (rotation)
            std::swap(v[t][3], v[t][rotation - 1]);
    }
    const std::array<Subset, 3> subs = split(v, 1, 0);
    SubsetSpec colour, alpha;
    colour.first = 0, colour.last = 3, colour.colour_bits = m.colour_bits;
    colour.index_bits = selection ? m.index2_bits : m.index_bits;
    alpha.first = 3, alpha.last = 4, alpha.alpha_bits = m.alpha_bits;
    alpha.index_bits = selection ? m.index_bits : m.index2_bits;
    Candidate c;
    c.fields.mode = mode;
    c.fields.rotation = rotation;
    c.fields.index_selection = selection;
    const SubsetFit fa = fit_subset(subs[0], alpha, rounds, bound);  // the cheaper one first
    c.error = fa.error;
    if (c.error >= bound)
        return c;
    const SubsetFit fc = fit_subset(subs[0], colour, rounds, bound - c.error);
    c.error += fc.error;
    place(c.fields, subs[0], colour, fc, 0, selection != 0);
    place(c.fields, subs[0], alpha, fa, 0, selection == 0);
    return c;
}

void keep(Candidate& best, const Candidate& c)
{
    if (c.error < best.error)
        best = c;
}

void try_partitioned(Candidate& best, detail::Bc7PartitionRanking& ranking, const float texels[16][4], int mode, int count,
                     bool opaque, int effort)
{
    const Bc7Mode& m = bc7_modes[mode];
    int order[64];
    const int n = ranking.rank(m.subsets, 1 << m.partition_bits, count, order);
    for (int i = 0; i < n && best.error > 0; ++i)
        keep(best, encode_partitioned(texels, mode, order[i], opaque, effort, best.error));
}

}  // namespace

void encode_bc7(const uint8_t rgba[64], uint8_t block[16], int effort)
{
    effort = std::clamp(effort, 0, 100);
    float texels[16][4];
    bool opaque = true;
    for (int t = 0; t < 16; ++t) {
        for (int c = 0; c < 4; ++c)
            texels[t][c] = float(rgba[4 * t + c]);
        opaque = opaque && rgba[4 * t + 3] == 255;
    }
    // How many partitions each partitioned mode tries, by effort: mode 1's
    // take off the most error for their time, then mode 0's (from effort 20;
    // its 16 partitions are all the 3-subset ones ranked until mode 2's
    // come in at 30), then mode 3's.
    const int mode1 = 1 + effort / 5, mode3 = (effort + 10) / 20, mode0 = (effort + 5) / 25,
              mode2 = std::max(0, effort - 5) / 25, mode7 = 1 + effort / 8;
    // An opaque block stays opaque: mode 6's alpha shares its p-bit with the
    // colour, so there both p-bits are 1 (alpha 255); the other modes keep
    // alpha at 255 or fit it.
    Candidate best = encode_partitioned(texels, 6, 0, opaque, effort);
    detail::Bc7PartitionRanking ranking(texels, opaque ? 3 : 4);
    if (opaque) {
        try_partitioned(best, ranking, texels, 1, mode1, true, effort);
        if (mode3 > 0)
            try_partitioned(best, ranking, texels, 3, mode3, true, effort);
        if (mode2 > 0)
            ranking.score(3, 64);  // mode 2 ranks all 64 below: mode 0 takes its first 16 from them
        if (mode0 > 0)
            try_partitioned(best, ranking, texels, 0, mode0, true, effort);
        if (mode2 > 0)
            try_partitioned(best, ranking, texels, 2, mode2, true, effort);
    }
    // Modes 4 and 5 (alpha, or one colour channel rotated into its place,
    // with indices of its own) keep an opaque block opaque too.
    const int rotations = opaque ? 4 : (effort >= 30 ? 4 : 1);
    for (int rotation = opaque ? 1 : 0; rotation < rotations && best.error > 0; ++rotation) {
        keep(best, encode_separate(texels, 5, rotation, 0, effort, best.error));
        if (effort >= 40)
            for (int selection = 0; selection < 2; ++selection)
                keep(best, encode_separate(texels, 4, rotation, selection, effort, best.error));
    }
    if (!opaque)
        try_partitioned(best, ranking, texels, 7, mode7, false, effort);
    detail::pack_bc7(best.fields, block);
}

}  // namespace mip
