// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// One BC7 subset's endpoints and indices: fitted along the texels' principal
// axis, refined by least squares, quantised under the p-bits that land them
// nearest (every choice from effort 50). The texels are held channel by
// channel and worked on eight at a time, in integers where the sums are.

#include <array>
#include <cstdint>

namespace mip::detail {

// What one subset is fitted with: channels [first, last), their bits, the
// p-bit kind, the index bits.
struct Bc7SubsetSpec {
    bool every_pbit = true;  // try every p-bit choice, not only each endpoint's nearest
    int first = 0, last = 3;
    int colour_bits = 7, alpha_bits = 7;
    int pbits = 0;  // 0 none, 1 shared, 2 one per endpoint
    int index_bits = 4;
    bool opaque = false;  // alpha must decode to 255 (mode 6: p-bits 1)
};

struct Bc7SubsetFit {
    int q[2][4] = {};
    int p[2] = {};
    uint8_t index[16] = {};  // only the first `count` are the subset's
    int error = 1 << 30;
};

// A subset's texels (0..255), channel by channel: the first `count` lanes
// are its texels, the rest 0.
struct Bc7Subset {
    int count = 0;
    int texel[16];  // which of the block's texels each lane holds
    alignas(32) int32_t v[4][16];
};

// The subsets of a partition of a block's texels (channel by channel).
std::array<Bc7Subset, 3> bc7_split(const int32_t channels[4][16], int subsets, int partition);

// The subset's best fit in `rounds` rounds of least squares; once the last
// round's fits reach `budget` (what the candidate can still take before it
// loses) none of them is kept.
Bc7SubsetFit bc7_fit_subset(const Bc7Subset& sub, const Bc7SubsetSpec& s, int rounds, int budget);

}  // namespace mip::detail
