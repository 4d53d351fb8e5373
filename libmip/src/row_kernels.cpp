// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "internal/row_kernels.h"

namespace mip::detail {

// Clones only where the platform can choose among them at load time.
#if defined(__GNUC__) && defined(__x86_64__) && defined(__ELF__) && !defined(__clang__)
#define MIP_ROW_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define MIP_ROW_CLONES
#endif

MIP_ROW_CLONES void scaled_row(float* __restrict out, const float* __restrict in, float w, int64_t n)
{
    for (int64_t i = 0; i < n; ++i)
        out[i] = w * in[i];
}

MIP_ROW_CLONES void add_scaled_row(float* __restrict out, const float* __restrict in, float w, int64_t n)
{
    for (int64_t i = 0; i < n; ++i)
        out[i] += w * in[i];
}

}  // namespace mip::detail
