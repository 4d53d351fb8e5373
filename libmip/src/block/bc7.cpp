// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// BC7: each subset's endpoints fitted along its texels' principal axis,
// refined by least squares, quantised under the p-bits that land them
// nearest (every choice from effort 50); partitions ranked by how spread out
// their subsets are, the least spread ranked again by how far they lie off
// their principal axes, the best few encoded in full; modes tried by effort
// (6, 5 with each rotation, 1 and 3, then 0, 2 and 4; 7 with alpha) and the
// one of least squared error kept. Opaque blocks decode opaque.
#include "block/bc7_bits.h"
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

struct Subset {
    int count = 0;
    int texel[16] = {};
    float v[16][4] = {};
};

int bits_of(const SubsetSpec& s, int c) { return c < 3 ? s.colour_bits : s.alpha_bits; }

int expand(const SubsetSpec& s, int c, int code, int p)
{
    return detail::bc7_expand(code, p, bits_of(s, c), s.pbits != 0);
}

// The nearest code to each 8-bit value, for every width and p-bit: one
// table of 256 per (bits 4..8, p-bit kind), built once.
struct QuantiseTables {
    uint8_t code[9][3][256];  // [bits][0: no p-bit, 1: p = 0, 2: p = 1][value]
    QuantiseTables()
    {
        for (int bits = 4; bits <= 8; ++bits)  // BC7's widths: 4 (mode 0) to 8
            for (int kind = 0; kind < 3; ++kind)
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
};

int quantise(const SubsetSpec& s, int c, float value, int p)
{
    static const QuantiseTables tables;
    const int v = int(std::clamp(value, 0.0f, 255.0f) + 0.5f);
    return tables.code[bits_of(s, c)][s.pbits ? 1 + p : 0][v];
}

// Indices and error of quantised endpoints: each texel's nearest palette
// entry, looked for around its projection onto the endpoints' line (the
// entries are monotone along it, so the nearest is within one of it).
void evaluate(const Subset& sub, const SubsetSpec& s, SubsetFit& f)
{
    const int window = s.every_pbit ? 1 : 0;
    const int n = 1 << s.index_bits;
    const uint8_t* w = detail::bc7_weights(s.index_bits);
    int pal[16][4];
    float a[4] = {}, d[4] = {}, dd = 0;
    for (int c = s.first; c < s.last; ++c) {
        const int lo = expand(s, c, f.q[0][c], f.p[0]), hi = expand(s, c, f.q[1][c], f.p[1]);
        for (int k = 0; k < n; ++k)
            pal[k][c] = detail::bc7_interpolate(lo, hi, w[k]);
        a[c] = float(lo);
        d[c] = float(hi - lo);
        dd += d[c] * d[c];
    }
    const float scale = dd > 0 ? 64.0f / dd : 0.0f;
    f.error = 0;
    for (int i = 0; i < sub.count; ++i) {
        float t = 0;
        for (int c = s.first; c < s.last; ++c)
            t += (sub.v[i][c] - a[c]) * d[c];
        const float weight = std::clamp(t * scale, 0.0f, 64.0f);
        int k0 = 0;
        while (k0 + 1 < n && w[k0 + 1] <= weight)
            ++k0;
        int best = k0, best_err = 1 << 30;
        for (int k = std::max(0, k0 - 1); k <= std::min(n - 1, k0 + 1 + window); ++k) {
            int e = 0;
            for (int c = s.first; c < s.last; ++c) {
                const int diff = pal[k][c] - int(sub.v[i][c]);
                e += diff * diff;
            }
            if (e < best_err) {
                best_err = e;
                best = k;
            }
        }
        f.index[i] = uint8_t(best);
        f.error += best_err;
    }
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
float quantisation_error(const SubsetSpec& s, const float e[4], int p)
{
    float err = 0;
    for (int c = s.first; c < s.last; ++c) {
        const float d = float(expand(s, c, quantise(s, c, e[c], p), p)) - e[c];
        err += d * d;
    }
    return err;
}

// Quantises float endpoints under each p-bit choice (or only the one that
// lands each endpoint nearest); keeps the best in f.
void try_endpoints(const Subset& sub, const SubsetSpec& s, const float e[2][4], SubsetFit& f)
{
    int choices[4][2];
    int n = pbit_choices(s, choices);
    if (!s.every_pbit && n > 1) {
        for (int j = 0; j < 2; ++j)
            choices[0][j] = quantisation_error(s, e[j], 1) < quantisation_error(s, e[j], 0);
        if (s.pbits == 1)  // shared: one bit for both
            choices[0][0] = choices[0][1] =
                quantisation_error(s, e[0], 1) + quantisation_error(s, e[1], 1) <
                quantisation_error(s, e[0], 0) + quantisation_error(s, e[1], 0);
        n = 1;
    }
    for (int k = 0; k < n; ++k) {
        SubsetFit t;
        for (int j = 0; j < 2; ++j) {
            t.p[j] = choices[k][j];
            for (int c = s.first; c < s.last; ++c)
                t.q[j][c] = quantise(s, c, e[j][c], t.p[j]);
        }
        evaluate(sub, s, t);
        if (t.error < f.error)
            f = t;
    }
}

// The texels' extent along their principal axis (power iteration on the
// scatter matrix from the axis of the largest spread).
void principal_endpoints(const Subset& sub, const SubsetSpec& s, float e[2][4])
{
    float mean[4] = {};
    for (int i = 0; i < sub.count; ++i)
        for (int c = s.first; c < s.last; ++c)
            mean[c] += sub.v[i][c] / float(sub.count);
    float cov[4][4] = {};
    for (int i = 0; i < sub.count; ++i)
        for (int a = s.first; a < s.last; ++a)
            for (int b = s.first; b < s.last; ++b)
                cov[a][b] += (sub.v[i][a] - mean[a]) * (sub.v[i][b] - mean[b]);
    float axis[4] = {};
    for (int c = s.first; c < s.last; ++c)
        axis[c] = cov[c][c];
    for (int iteration = 0; iteration < 6; ++iteration) {
        float next[4] = {}, norm = 0;
        for (int a = s.first; a < s.last; ++a) {
            for (int b = s.first; b < s.last; ++b)
                next[a] += cov[a][b] * axis[b];
            norm = std::max(norm, std::abs(next[a]));
        }
        if (norm <= 0)
            break;
        for (int c = s.first; c < s.last; ++c)
            axis[c] = next[c] / norm;
    }
    float lo = 0, hi = 0, len = 0;
    for (int c = s.first; c < s.last; ++c)
        len += axis[c] * axis[c];
    for (int i = 0; i < sub.count && len > 0; ++i) {
        float t = 0;
        for (int c = s.first; c < s.last; ++c)
            t += (sub.v[i][c] - mean[c]) * axis[c];
        lo = std::min(lo, t / len);
        hi = std::max(hi, t / len);
    }
    for (int c = s.first; c < s.last; ++c) {
        e[0][c] = mean[c] + lo * axis[c];
        e[1][c] = mean[c] + hi * axis[c];
    }
}

// Least-squares endpoints for the fit's indices; false when every texel has
// the same weight (the system is singular).
bool least_squares(const Subset& sub, const SubsetSpec& s, const SubsetFit& f, float e[2][4])
{
    const uint8_t* w = detail::bc7_weights(s.index_bits);
    float aa = 0, ab = 0, bb = 0, ax[4] = {}, bx[4] = {};
    for (int i = 0; i < sub.count; ++i) {
        const float t = float(w[f.index[i]]) / 64.0f, u = 1 - t;
        aa += u * u;
        ab += u * t;
        bb += t * t;
        for (int c = s.first; c < s.last; ++c) {
            ax[c] += u * sub.v[i][c];
            bx[c] += t * sub.v[i][c];
        }
    }
    const float det = aa * bb - ab * ab;
    if (std::abs(det) < 1e-6f)
        return false;
    for (int c = s.first; c < s.last; ++c) {
        e[0][c] = (bb * ax[c] - ab * bx[c]) / det;
        e[1][c] = (aa * bx[c] - ab * ax[c]) / det;
    }
    return true;
}

SubsetFit fit_subset(const Subset& sub, const SubsetSpec& s, int rounds)
{
    SubsetFit best;
    float e[2][4];
    principal_endpoints(sub, s, e);
    try_endpoints(sub, s, e, best);
    for (int r = 0; r < rounds && best.error > 0; ++r) {
        const int before = best.error;
        if (!least_squares(sub, s, best, e))
            break;
        try_endpoints(sub, s, e, best);
        if (best.error >= before)
            break;
    }
    return best;
}

// The subsets of a partition, texels as given (RGBA, 0..255).
std::array<Subset, 3> split(const float texels[16][4], int subsets, int partition)
{
    std::array<Subset, 3> out{};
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

// One of modes 0, 1, 2, 3, 6, 7 at a partition.
Candidate encode_partitioned(const float texels[16][4], int mode, int partition, bool opaque, int effort)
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
        const SubsetFit fit = fit_subset(subs[size_t(k)], s, rounds);
        c.error += fit.error;
        place(c.fields, subs[size_t(k)], s, fit, k, false);
    }
    if (m.shared_pbits)  // pack writes each subset's first bit
        for (int k = 0; k < m.subsets; ++k)
            c.fields.pbit[2 * k + 1] = c.fields.pbit[2 * k];
    return c;
}

// Mode 4 or 5: colour and alpha with index sets of their own, one channel
// rotated into alpha's place.
Candidate encode_separate(const float texels[16][4], int mode, int rotation, int selection, int effort)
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
    const SubsetFit fc = fit_subset(subs[0], colour, rounds), fa = fit_subset(subs[0], alpha, rounds);
    c.error = fc.error + fa.error;
    place(c.fields, subs[0], colour, fc, 0, selection != 0);
    place(c.fields, subs[0], alpha, fa, 0, selection == 0);
    return c;
}

// How far a set of texels lies off its best line: the scatter's trace less
// its largest eigenvalue, from sums of the texels and of their products.
struct Moments {
    float n = 0, s[4] = {}, ss[10] = {};  // ss: the upper triangle, row by row

    void add(const Moments& m)
    {
        n += m.n;
        for (int i = 0; i < 4; ++i)
            s[i] += m.s[i];
        for (int i = 0; i < 10; ++i)
            ss[i] += m.ss[i];
    }
    static Moments of(const float* v)
    {
        Moments m;
        m.n = 1;
        for (int a = 0, k = 0; a < 4; ++a) {
            m.s[a] = v[a];
            for (int b = a; b < 4; ++b)
                m.ss[k++] = v[a] * v[b];
        }
        return m;
    }
    Moments minus(const Moments& m) const
    {
        Moments r = *this;
        r.n -= m.n;
        for (int i = 0; i < 4; ++i)
            r.s[i] -= m.s[i];
        for (int i = 0; i < 10; ++i)
            r.ss[i] -= m.ss[i];
        return r;
    }
    float off_line(int channels) const
    {
        if (n < 2)
            return 0;
        float c[4][4];
        float trace = 0;
        for (int a = 0, k = 0; a < 4; ++a)
            for (int b = a; b < 4; ++b, ++k) {
                c[a][b] = c[b][a] = ss[k] - s[a] * s[b] / n;
                if (a == b && a < channels)
                    trace += c[a][a];
            }
        int start = 0;
        for (int a = 1; a < channels; ++a)
            if (c[a][a] > c[start][start])
                start = a;
        float axis[4] = {c[start][0], c[start][1], c[start][2], c[start][3]}, lambda = 0;
        for (int it = 0; it < 3; ++it) {
            float next[4] = {}, norm = 0;
            for (int a = 0; a < channels; ++a) {
                for (int b = 0; b < channels; ++b)
                    next[a] += c[a][b] * axis[b];
                norm += next[a] * next[a];
            }
            if (norm <= 0)
                return trace;
            norm = std::sqrt(norm);
            float rayleigh = 0, len = 0;
            for (int a = 0; a < channels; ++a) {
                rayleigh += axis[a] * next[a];
                len += axis[a] * axis[a];
                axis[a] = next[a] / norm;
            }
            lambda = len > 0 ? rayleigh / len : 0;
        }
        return std::max(0.0f, trace - lambda);
    }
};

// The scatter's trace of each partition's subsets, summed: how spread out
// its subsets are, from the texels' sums and squared norms alone.
std::array<float, 64> spread(const float texels[16][4], int subsets, int available, int channels)
{
    float v[16][5], all[5] = {};
    for (int t = 0; t < 16; ++t) {
        v[t][4] = 0;
        for (int c = 0; c < 4; ++c) {
            v[t][c] = c < channels ? texels[t][c] : 0.0f;
            v[t][4] += v[t][c] * v[t][c];
        }
        for (int i = 0; i < 5; ++i)
            all[i] += v[t][i];
    }
    // Each partition's texels of subsets 1 and 2, one bit each.
    static const auto masks = [] {
        std::array<std::array<uint16_t, 3>, 128> m{};  // [subsets == 3][partition][subset]
        for (int three = 0; three < 2; ++three)
            for (int p = 0; p < 64; ++p)
                for (int t = 0; t < 16; ++t)
                    m[size_t(three * 64 + p)][size_t(detail::bc7_subset(three ? 3 : 2, p, t))] |= uint16_t(1u << t);
        return m;
    }();
    std::array<float, 64> out{};
    for (int p = 0; p < available; ++p) {
        float sum[3][5] = {}, n[3] = {};
        for (int k = 1; k < subsets; ++k)
            for (unsigned bits = masks[size_t((subsets == 3) * 64 + p)][size_t(k)]; bits; bits &= bits - 1) {
                const int t = __builtin_ctz(bits);
                n[k] += 1;
                for (int i = 0; i < 5; ++i)
                    sum[k][i] += v[t][i];
            }
        n[0] = 16 - n[1] - n[2];
        for (int i = 0; i < 5; ++i)
            sum[0][i] = all[i] - sum[1][i] - sum[2][i];
        for (int k = 0; k < subsets; ++k)
            if (n[k] > 0)
                out[size_t(p)] += sum[k][4] - (sum[k][0] * sum[k][0] + sum[k][1] * sum[k][1] +
                                               sum[k][2] * sum[k][2] + sum[k][3] * sum[k][3]) / n[k];
    }
    return out;
}

// The `count` partitions of `subsets` subsets (of the first `available`)
// whose subsets lie closest to lines, best first: the least spread-out few
// ranked again by how far they lie off their principal axes.
int rank_partitions(const float texels[16][4], int subsets, int available, int channels, int count, int* out)
{
    const std::array<float, 64> first = spread(texels, subsets, available, channels);
    std::array<int, 64> order{};
    std::iota(order.begin(), order.begin() + available, 0);
    const auto by = [](const std::array<float, 64>& score) {
        return [&score](int a, int b) {
            return score[size_t(a)] != score[size_t(b)] ? score[size_t(a)] < score[size_t(b)] : a < b;
        };
    };
    count = std::min(count, available);
    const int shortlist = std::min(available, 2 * count + 4);
    std::partial_sort(order.begin(), order.begin() + shortlist, order.begin() + available, by(first));
    Moments texel[16], all;
    for (int t = 0; t < 16; ++t) {
        texel[t] = Moments::of(texels[t]);
        all.add(texel[t]);
    }
    std::array<float, 64> score{};
    for (int i = 0; i < shortlist; ++i) {
        const int p = order[size_t(i)];
        Moments m[3];
        for (int t = 0; t < 16; ++t)
            if (const int k = detail::bc7_subset(subsets, p, t))
                m[k].add(texel[t]);
        m[0] = all.minus(m[1]).minus(m[2]);
        for (int k = 0; k < subsets; ++k)
            score[size_t(p)] += m[k].off_line(channels);
    }
    std::partial_sort(order.begin(), order.begin() + count, order.begin() + shortlist, by(score));
    std::copy_n(order.begin(), count, out);
    return count;
}

void keep(Candidate& best, const Candidate& c)
{
    if (c.error < best.error)
        best = c;
}

void try_partitioned(Candidate& best, const float texels[16][4], int mode, int count, int channels, bool opaque,
                     int effort)
{
    const Bc7Mode& m = bc7_modes[mode];
    int order[64];
    const int n = rank_partitions(texels, m.subsets, 1 << m.partition_bits, channels, count, order);
    for (int i = 0; i < n && best.error > 0; ++i)
        keep(best, encode_partitioned(texels, mode, order[i], opaque, effort));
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
    // How many partitions each partitioned mode tries, by effort.
    const int two = 1 + effort / 8, three = effort / 25;
    // An opaque block stays opaque: mode 6's alpha shares its p-bit with the
    // colour, so there both p-bits are 1 (alpha 255); the other modes keep
    // alpha at 255 or fit it.
    Candidate best = encode_partitioned(texels, 6, 0, opaque, effort);
    if (opaque) {
        try_partitioned(best, texels, 1, two, 3, true, effort);
        if (effort >= 10)
            try_partitioned(best, texels, 3, two, 3, true, effort);
        if (three > 0) {
            try_partitioned(best, texels, 0, three, 3, true, effort);
            try_partitioned(best, texels, 2, three, 3, true, effort);
        }
    }
    // Modes 4 and 5 (alpha, or one colour channel rotated into its place,
    // with indices of its own) keep an opaque block opaque too.
    const int rotations = opaque ? 4 : (effort >= 30 ? 4 : 1);
    for (int rotation = opaque ? 1 : 0; rotation < rotations && best.error > 0; ++rotation) {
        keep(best, encode_separate(texels, 5, rotation, 0, effort));
        if (effort >= 40)
            for (int selection = 0; selection < 2; ++selection)
                keep(best, encode_separate(texels, 4, rotation, selection, effort));
    }
    if (!opaque)
        try_partitioned(best, texels, 7, two, 4, false, effort);
    detail::pack_bc7(best.fields, block);
}

}  // namespace mip
