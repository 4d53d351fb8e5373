// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// The colour code's inner loops, compiled for AVX2 as well as the baseline
// and picked once by the CPU: the same values on every path.

#include <algorithm>
#include <cstdint>
#include <cstring>

namespace mip::detail {

// 8-bit sRGB codes of n linear values, from the tables of srgb.cpp's encoder:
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
