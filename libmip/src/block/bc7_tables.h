// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// BC7's fixed tables, as Direct3D 11's "BC7 Format" specification gives
// them: the eight modes' fields, the interpolation weights, the 2- and
// 3-subset partitions (texel 0 in the low bits: one bit a texel for two
// subsets, two for three) and the anchor texels of the later subsets (whose
// index is stored without its top bit; subset 0's is texel 0).

#include <cstdint>

namespace mip::detail {

struct Bc7Mode {
    int subsets, partition_bits, rotation_bits, index_selection_bits;
    int colour_bits, alpha_bits;  // per endpoint channel, before any p-bit
    bool endpoint_pbits, shared_pbits;
    int index_bits, index2_bits;  // index2: modes 4 and 5's second set
};

inline constexpr Bc7Mode bc7_modes[8] = {
    {3, 4, 0, 0, 4, 0, true, false, 3, 0}, {2, 6, 0, 0, 6, 0, false, true, 3, 0},
    {3, 6, 0, 0, 5, 0, false, false, 2, 0}, {2, 6, 0, 0, 7, 0, true, false, 2, 0},
    {1, 0, 2, 1, 5, 6, false, false, 2, 3}, {1, 0, 2, 0, 7, 8, false, false, 2, 2},
    {1, 0, 0, 0, 7, 7, true, false, 4, 0},  {2, 6, 0, 0, 5, 5, true, false, 2, 0},
};

inline constexpr uint8_t bc7_weights2[4] = {0, 21, 43, 64};
inline constexpr uint8_t bc7_weights3[8] = {0, 9, 18, 27, 37, 46, 55, 64};
inline constexpr uint8_t bc7_weights4[16] = {0, 4, 9, 13, 17, 21, 26, 30, 34, 38, 43, 47, 51, 55, 60, 64};

inline const uint8_t* bc7_weights(int bits)
{
    return bits == 2 ? bc7_weights2 : bits == 3 ? bc7_weights3 : bc7_weights4;
}

// The weights as arithmetic, for loops over several texels at once: weight
// k of n = 2^bits is (a k + b) >> 3, and the last entry at or below a
// weight x (0..64) is ((n - 1) x + n / 2 - 1) >> 6; checked against the
// tables below.
struct Bc7WeightRule {
    int a, b;
};

constexpr Bc7WeightRule bc7_weight_rule(int bits)
{
    return bits == 2 ? Bc7WeightRule{169, 6} : bits == 3 ? Bc7WeightRule{73, 4} : Bc7WeightRule{34, 4};
}

constexpr int bc7_below(int bits, int x) { return (((1 << bits) - 1) * x + (1 << (bits - 1)) - 1) >> 6; }

constexpr bool bc7_weight_rules_hold()
{
    for (int bits = 2; bits <= 4; ++bits) {
        const uint8_t* w = bits == 2 ? bc7_weights2 : bits == 3 ? bc7_weights3 : bc7_weights4;
        const int n = 1 << bits;
        for (int k = 0; k < n; ++k)
            if ((bc7_weight_rule(bits).a * k + bc7_weight_rule(bits).b) >> 3 != w[k])
                return false;
        for (int x = 0, k = 0; x <= 64; ++x) {
            while (k + 1 < n && w[k + 1] <= x)
                ++k;
            if (bc7_below(bits, x) != k)
                return false;
        }
    }
    return true;
}
static_assert(bc7_weight_rules_hold(), "the weight rules must give BC7's tables");

inline constexpr uint16_t bc7_partitions2[64] = {
    0xcccc, 0x8888, 0xeeee, 0xecc8, 0xc880, 0xfeec, 0xfec8, 0xec80, 0xc800, 0xffec, 0xfe80, 0xe800, 0xffe8,
    0xff00, 0xfff0, 0xf000, 0xf710, 0x008e, 0x7100, 0x08ce, 0x008c, 0x7310, 0x3100, 0x8cce, 0x088c, 0x3110,
    0x6666, 0x366c, 0x17e8, 0x0ff0, 0x718e, 0x399c, 0xaaaa, 0xf0f0, 0x5a5a, 0x33cc, 0x3c3c, 0x55aa, 0x9696,
    0xa55a, 0x73ce, 0x13c8, 0x324c, 0x3bdc, 0x6996, 0xc33c, 0x9966, 0x0660, 0x0272, 0x04e4, 0x4e40, 0x2720,
    0xc936, 0x936c, 0x39c6, 0x639c, 0x9336, 0x9cc6, 0x817e, 0xe718, 0xccf0, 0x0fcc, 0x7744, 0xee22,
};

inline constexpr uint32_t bc7_partitions3[64] = {
    0xaa685050, 0x6a5a5040, 0x5a5a4200, 0x5450a0a8, 0xa5a50000, 0xa0a05050, 0x5555a0a0, 0x5a5a5050,
    0xaa550000, 0xaa555500, 0xaaaa5500, 0x90909090, 0x94949494, 0xa4a4a4a4, 0xa9a59450, 0x2a0a4250,
    0xa5945040, 0x0a425054, 0xa5a5a500, 0x55a0a0a0, 0xa8a85454, 0x6a6a4040, 0xa4a45000, 0x1a1a0500,
    0x0050a4a4, 0xaaa59090, 0x14696914, 0x69691400, 0xa08585a0, 0xaa821414, 0x50a4a450, 0x6a5a0200,
    0xa9a58000, 0x5090a0a8, 0xa8a09050, 0x24242424, 0x00aa5500, 0x24924924, 0x24499224, 0x50a50a50,
    0x500aa550, 0xaaaa4444, 0x66660000, 0xa5a0a5a0, 0x50a050a0, 0x69286928, 0x44aaaa44, 0x66666600,
    0xaa444444, 0x54a854a8, 0x95809580, 0x96969600, 0xa85454a8, 0x80959580, 0xaa141414, 0x96960000,
    0xaaaa1414, 0xa05050a0, 0xa0a5a5a0, 0x96000000, 0x40804080, 0xa9a8a9a8, 0xaaaaaa44, 0x2a4a5254,
};

inline constexpr uint8_t bc7_anchor2[64] = {
    15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 2, 8, 2, 2, 8, 8, 15, 2, 8, 2, 2, 8, 8, 2, 2,
    15, 15, 6, 8, 2, 8, 15, 15, 2, 8, 2, 2, 2, 15, 15, 6, 6, 2, 6, 8, 15, 15, 2, 2, 15, 15, 15, 15, 15, 2, 2, 15,
};
inline constexpr uint8_t bc7_anchor3a[64] = {
    3, 3, 15, 15, 8, 3, 15, 15, 8, 8, 6, 6, 6, 5, 3, 3, 3, 3, 8, 15, 3, 3, 6, 10, 5, 8, 8, 6, 8, 5, 15, 15,
    8, 15, 3, 5, 6, 10, 8, 15, 15, 3, 15, 5, 15, 15, 15, 15, 3, 15, 5, 5, 5, 8, 5, 10, 5, 10, 8, 13, 15, 12, 3, 3,
};
inline constexpr uint8_t bc7_anchor3b[64] = {
    15, 8, 8, 3, 15, 15, 3, 8, 15, 15, 15, 15, 15, 15, 15, 8, 15, 8, 15, 3, 15, 8, 15, 8, 3, 15, 6, 10, 15, 15, 10, 8,
    15, 3, 15, 10, 10, 8, 9, 10, 6, 15, 8, 15, 3, 6, 6, 8, 15, 3, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 3, 15, 15, 8,
};

// The subset of a texel in a mode of `subsets` subsets, partition p.
inline int bc7_subset(int subsets, int p, int texel)
{
    return subsets == 1 ? 0 : subsets == 2 ? (bc7_partitions2[p] >> texel) & 1 : (bc7_partitions3[p] >> (2 * texel)) & 3;
}

// The anchor texel of subset s.
inline int bc7_anchor(int subsets, int p, int s)
{
    return s == 0 ? 0 : subsets == 2 ? bc7_anchor2[p] : s == 1 ? bc7_anchor3a[p] : bc7_anchor3b[p];
}

}  // namespace mip::detail
