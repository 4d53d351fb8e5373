// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// How the inner loops pick their code path: GCC clones of a function for AVX2
// and the baseline, chosen at load time (MIP_ROW_CLONES), or an explicit AVX2
// path behind has_avx2() (MIP_HAVE_AVX2_PATH). Every path gives the same
// values: the build keeps -ffp-contract=off.

#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#define MIP_HAVE_AVX2_PATH 1
#endif

// Clones only where the platform can choose among them at load time.
#if defined(__GNUC__) && defined(__x86_64__) && defined(__ELF__) && !defined(__clang__)
#define MIP_ROW_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define MIP_ROW_CLONES
#endif

namespace mip::detail {

#ifdef MIP_HAVE_AVX2_PATH
// Asked of the CPU once.
inline bool has_avx2()
{
    static const bool yes = __builtin_cpu_supports("avx2");
    return yes;
}
#endif

}  // namespace mip::detail
