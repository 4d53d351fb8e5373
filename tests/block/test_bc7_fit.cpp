// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// One BC7 subset's fit (libmip/src/block/bc7_fit.h), eight texels to an
// instruction, for every subset size 1 to 16 (one lane group or two, part
// filled): the error it reports is the squared error of the palette its
// codes, p-bits and indices decode to, worked out here texel by texel from
// BC7's tables; texels on a palette whose endpoints the mode can store are
// fitted exactly.
#include "block/bc7_bits.h"
#include "block/bc7_fit.h"
#include "block/bc7_tables.h"

#include <gtest/gtest.h>

#include <random>

namespace {

using mip::detail::bc7_expand;
using mip::detail::bc7_interpolate;
using mip::detail::bc7_weights;
using mip::detail::Bc7Subset;
using mip::detail::Bc7SubsetFit;
using mip::detail::Bc7SubsetSpec;

Bc7Subset subset_of(const int v[][4], int count)
{
    Bc7Subset s{};
    s.count = count;
    for (int i = 0; i < count; ++i) {
        s.texel[i] = i;
        for (int c = 0; c < 4; ++c)
            s.v[c][i] = v[i][c];
    }
    return s;
}

int decoded_error(const Bc7Subset& sub, const Bc7SubsetSpec& s, const Bc7SubsetFit& f)
{
    int error = 0;
    for (int i = 0; i < sub.count; ++i)
        for (int c = s.first; c < s.last; ++c) {
            const int bits = c < 3 ? s.colour_bits : s.alpha_bits;
            const int lo = bc7_expand(f.q[0][c], f.p[0], bits, s.pbits != 0);
            const int hi = bc7_expand(f.q[1][c], f.p[1], bits, s.pbits != 0);
            const int d = bc7_interpolate(lo, hi, bc7_weights(s.index_bits)[f.index[i]]) - sub.v[c][i];
            error += d * d;
        }
    return error;
}

// Mode 6's colour and alpha, mode 1's colour (shared p-bit, 3-bit indices),
// mode 5's alpha alone (2-bit indices), at efforts below and from 50.
std::vector<Bc7SubsetSpec> specs()
{
    std::vector<Bc7SubsetSpec> out;
    for (bool every : {false, true}) {
        Bc7SubsetSpec mode6;
        mode6.every_pbit = every, mode6.last = 4, mode6.pbits = 2, mode6.index_bits = 4;
        Bc7SubsetSpec mode1;
        mode1.every_pbit = every, mode1.colour_bits = 6, mode1.pbits = 1, mode1.index_bits = 3;
        Bc7SubsetSpec mode5_alpha;
        mode5_alpha.every_pbit = every, mode5_alpha.first = 3, mode5_alpha.last = 4, mode5_alpha.alpha_bits = 8,
        mode5_alpha.index_bits = 2;
        out.insert(out.end(), {mode6, mode1, mode5_alpha});
    }
    return out;
}

}  // namespace

TEST(BlockBc7Fit, ReportedErrorIsTheDecodedPalettesForEverySubsetSize)
{
    std::mt19937 rng(5);
    std::uniform_int_distribution<int> value(0, 255);
    for (const Bc7SubsetSpec& s : specs())
        for (int count = 1; count <= 16; ++count)
            for (int trial = 0; trial < 20; ++trial) {
                int v[16][4];
                for (auto& texel : v)
                    for (int& x : texel)
                        x = value(rng);
                const Bc7Subset sub = subset_of(v, count);
                for (int rounds : {0, 2}) {
                    const Bc7SubsetFit f = mip::detail::bc7_fit_subset(sub, s, rounds, 1 << 30);
                    ASSERT_LT(f.error, 1 << 30);
                    for (int i = 0; i < count; ++i)
                        ASSERT_LT(f.index[i], 1 << s.index_bits);
                    EXPECT_EQ(f.error, decoded_error(sub, s, f)) << "count " << count << " trial " << trial;
                }
            }
}

TEST(BlockBc7Fit, TexelsOnAStorablePaletteFitExactly)
{
    // Mode 6: an endpoint's 7-bit codes and its p-bit store any 8-bit
    // values of one parity (here even); ends 64 apart times whole numbers
    // put every entry on their line.
    Bc7SubsetSpec s;
    s.last = 4, s.pbits = 2, s.index_bits = 4;
    const int lo[4] = {12, 200, 30, 254}, hi[4] = {204, 8, 158, 190};
    std::mt19937 rng(9);
    std::uniform_int_distribution<int> entry(1, 14);
    for (int count = 2; count <= 16; ++count) {
        int v[16][4];
        for (int i = 0; i < count; ++i) {
            const int k = i == 0 ? 0 : i == 1 ? 15 : entry(rng);  // both ends, then any entries
            for (int c = 0; c < 4; ++c)
                v[i][c] = bc7_interpolate(lo[c], hi[c], bc7_weights(4)[k]);
        }
        const Bc7Subset sub = subset_of(v, count);
        EXPECT_EQ(mip::detail::bc7_fit_subset(sub, s, 1, 1 << 30).error, 0) << "count " << count;
    }
}
