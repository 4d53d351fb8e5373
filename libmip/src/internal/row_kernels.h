// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// The element-wise loops of the resampler's vertical pass, compiled for AVX2 as
// well as the baseline and picked once by the CPU (GCC target_clones). Each
// output value is one IEEE multiply and at most one add, in the same order on
// every path (no fused multiply-add: the build keeps -ffp-contract=off), so the
// result is bit-identical whichever path runs.

#include <cstdint>

namespace mip::detail {

// out[i] = w * in[i]
void scaled_row(float* out, const float* in, float w, int64_t n);

// out[i] += w * in[i]
void add_scaled_row(float* out, const float* in, float w, int64_t n);

}  // namespace mip::detail
