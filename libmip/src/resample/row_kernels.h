// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// The resampler's inner loops, compiled for AVX2 as well as the baseline and
// picked once by the CPU (GCC target_clones). Each output value is the same
// sequence of IEEE multiplies and adds on every path (no fused multiply-add:
// the build keeps -ffp-contract=off), so the result is bit-identical whichever
// path runs.

#include <algorithm>
#include <cstdint>
#include <cstring>

namespace mip::detail {

// The vertical pass: out[i] = weights[0] * rows[0][i] + weights[1] * rows[1][i]
// + ... over taps >= 1 rows, each product rounded and added in tap order to the
// sum so far (the first product is the sum's start). The sums stay in registers
// across up to 16 taps, stored and reloaded once per 16, not once per tap.
void weighted_rows(float* out, const float* const* rows, const float* weights, int64_t taps, int64_t n);

// One row of the horizontal pass for 3 or 4 interleaved channels: output pixel
// x is the sum over its taps k in [offsets[x], offsets[x + 1]) of weight[k]
// times input pixel index[k], each channel summed from 0 in tap order, as the
// scalar loop does. Two output pixels with as many taps go through one 8-lane
// vector. A 3-channel pixel is read as 4 floats, the fourth never stored (0 for
// the row's last pixel, which may end the buffer). run[x] (AxisWeights::
// run_starts) is the first input pixel when x's taps are consecutive, else -1:
// such pixels step a pointer instead of loading each tap's index.
void horizontal_row3(const float* in, int64_t in_width, float* out, int64_t out_width, const int64_t* offsets,
                     const int32_t* index, const float* weight, const int32_t* run);
void horizontal_row4(const float* in, int64_t in_width, float* out, int64_t out_width, const int64_t* offsets,
                     const int32_t* index, const float* weight, const int32_t* run);

}  // namespace mip::detail
