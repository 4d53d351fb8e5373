// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// BC7: each subset fitted on its own (bc7_fit.h); partitions ranked by how spread out
// their subsets are, the least spread ranked again by how far they lie off
// their principal axes, the best few encoded in full; modes tried by effort
// (6, 1, 3, 0 and 2, 5 with each rotation, 4; 7 with alpha) and the one of
// least squared error kept, a candidate left as soon as its error reaches
// the best one's. Opaque blocks decode opaque.
#include "block/bc7_bits.h"
#include "block/bc7_fit.h"
#include "block/bc7_ranking.h"
#include "mip/block/bc.h"

#include <algorithm>
#include <array>

namespace mip {

namespace {

using detail::Bc7Fields;
using detail::Bc7Mode;
using detail::bc7_modes;

using Subset = detail::Bc7Subset;
using SubsetFit = detail::Bc7SubsetFit;
using SubsetSpec = detail::Bc7SubsetSpec;
using detail::bc7_fit_subset;
using detail::bc7_split;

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
Candidate encode_partitioned(const int32_t channels[4][16], int mode, int partition, bool opaque, int effort,
                             int bound = 1 << 30)
{
    const Bc7Mode& m = bc7_modes[mode];
    const SubsetSpec s = spec_of(mode, opaque, effort);
    const int rounds = 1 + effort / 40;
    Candidate c;
    c.fields.mode = mode;
    c.fields.partition = partition;
    c.error = 0;
    const std::array<Subset, 3> subs = bc7_split(channels, m.subsets, partition);
    for (int k = 0; k < m.subsets; ++k) {
        const SubsetFit fit = bc7_fit_subset(subs[size_t(k)], s, rounds, bound - c.error);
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
Candidate encode_separate(const int32_t channels[4][16], int mode, int rotation, int selection, int effort, int bound)
{
    const int rounds = 1 + effort / 40;
    const Bc7Mode& m = bc7_modes[mode];
    std::array<Subset, 3> subs = bc7_split(channels, 1, 0);
    if (rotation)
        std::swap(subs[0].v[3], subs[0].v[rotation - 1]);
    SubsetSpec colour, alpha;
    colour.first = 0, colour.last = 3, colour.colour_bits = m.colour_bits;
    colour.index_bits = selection ? m.index2_bits : m.index_bits;
    alpha.first = 3, alpha.last = 4, alpha.alpha_bits = m.alpha_bits;
    alpha.index_bits = selection ? m.index_bits : m.index2_bits;
    Candidate c;
    c.fields.mode = mode;
    c.fields.rotation = rotation;
    c.fields.index_selection = selection;
    const SubsetFit fa = bc7_fit_subset(subs[0], alpha, rounds, bound);  // the cheaper one first
    c.error = fa.error;
    if (c.error >= bound)
        return c;
    const SubsetFit fc = bc7_fit_subset(subs[0], colour, rounds, bound - c.error);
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

void try_partitioned(Candidate& best, detail::Bc7PartitionRanking& ranking, const int32_t channels[4][16], int mode, int count,
                     bool opaque, int effort)
{
    const Bc7Mode& m = bc7_modes[mode];
    int order[64];
    const int n = ranking.rank(m.subsets, 1 << m.partition_bits, count, order);
    for (int i = 0; i < n && best.error > 0; ++i)
        keep(best, encode_partitioned(channels, mode, order[i], opaque, effort, best.error));
}

}  // namespace

void encode_bc7(const uint8_t rgba[64], uint8_t block[16], int effort)
{
    effort = std::clamp(effort, 0, 100);
    float texels[16][4];           // for the ranking
    alignas(32) int32_t channels[4][16];  // for the fits
    bool opaque = true;
    for (int t = 0; t < 16; ++t) {
        for (int c = 0; c < 4; ++c) {
            texels[t][c] = float(rgba[4 * t + c]);
            channels[c][t] = rgba[4 * t + c];
        }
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
    Candidate best = encode_partitioned(channels, 6, 0, opaque, effort);
    detail::Bc7PartitionRanking ranking(texels, opaque ? 3 : 4);
    if (opaque) {
        try_partitioned(best, ranking, channels, 1, mode1, true, effort);
        if (mode3 > 0)
            try_partitioned(best, ranking, channels, 3, mode3, true, effort);
        if (mode2 > 0)
            ranking.score(3, 64);  // mode 2 ranks all 64 below: mode 0 takes its first 16 from them
        if (mode0 > 0)
            try_partitioned(best, ranking, channels, 0, mode0, true, effort);
        if (mode2 > 0)
            try_partitioned(best, ranking, channels, 2, mode2, true, effort);
    }
    // Modes 4 and 5 (alpha, or one colour channel rotated into its place,
    // with indices of its own) keep an opaque block opaque too.
    const int rotations = opaque ? 4 : (effort >= 30 ? 4 : 1);
    for (int rotation = opaque ? 1 : 0; rotation < rotations && best.error > 0; ++rotation) {
        keep(best, encode_separate(channels, 5, rotation, 0, effort, best.error));
        if (effort >= 40)
            for (int selection = 0; selection < 2; ++selection)
                keep(best, encode_separate(channels, 4, rotation, selection, effort, best.error));
    }
    if (!opaque)
        try_partitioned(best, ranking, channels, 7, mode7, false, effort);
    detail::pack_bc7(best.fields, block);
}

}  // namespace mip
