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

// 8-bit sRGB codes of n linear values, from the tables of color.cpp's encoder:
// start[b] is the code of the smallest value in bucket b (a float's bits >> 16,
// b <= last_bucket: the values below 1) and above[k] the smallest float whose
// code exceeds k (above[255] infinite). No bucket holds two thresholds
// (tested), so one comparison steps the bucket's code to the value's. Zero,
// negative and NaN values give 0, values from 1 up 255. Eight values at a time
// with AVX2 gathers where the CPU has them; the same codes either way.
void encode_srgb8_row(const float* in, uint8_t* out, int64_t n, const uint32_t* start, uint32_t last_bucket,
                      const float* above);

// One value of encode_srgb8_row (its scalar path).
inline uint8_t srgb8_code(float x, const uint32_t* start, uint32_t last_bucket, const float* above)
{
    if (!(x > 0.0f))
        return 0;
    if (x >= 1.0f)
        return 255;
    uint32_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    const uint32_t code = start[std::min(bits >> 16, last_bucket)];
    return uint8_t(code + (x >= above[code] ? 1u : 0u));
}

// How many of n values are below floor (NaN is not); with fix, those become floor.
uint64_t clamp_below_row(float* values, int64_t n, float floor, bool fix);

// out[i] = table[in[i]] for n 8-bit codes (eight at a time with AVX2 gathers
// where the CPU has them).
void lookup_u8_row(const uint8_t* in, float* out, int64_t n, const float* table);

}  // namespace mip::detail
