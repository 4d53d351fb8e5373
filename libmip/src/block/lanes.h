// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Eight lanes for the block encoders' inner loops, as GCC vector types: AVX2
// registers in a function's AVX2 clone (MIP_ROW_CLONES), pairs of SSE2 ones
// in its baseline. Integer lanes, and float lanes whose arithmetic is lane by
// lane what one value's alone would be, give the same values in both; sums
// across lanes are of integers only. Everything here is inlined into the
// clones (flatten), so the note that passing 32-byte vectors without AVX
// changes the ABI does not apply.

#include <cstdint>
#include <cstring>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace mip::detail {

using i32x8 = int32_t __attribute__((vector_size(32)));
using f32x8 = float __attribute__((vector_size(32)));
using u32x8 = uint32_t __attribute__((vector_size(32)));
using f64x8 = double __attribute__((vector_size(64)));
using i64x8 = int64_t __attribute__((vector_size(64)));
using u8x8 = uint8_t __attribute__((vector_size(8)));

inline constexpr i32x8 lane_ids = {0, 1, 2, 3, 4, 5, 6, 7};

inline i32x8 lanes(const int32_t* p)
{
    i32x8 x;
    std::memcpy(&x, p, sizeof x);
    return x;
}

inline int sum_lanes(i32x8 x)
{
    using i32x4 = int32_t __attribute__((vector_size(16)));
    i32x4 s = __builtin_shufflevector(x, x, 0, 1, 2, 3) + __builtin_shufflevector(x, x, 4, 5, 6, 7);
    s += __builtin_shufflevector(s, s, 2, 3, 0, 1);
    s += __builtin_shufflevector(s, s, 1, 0, 3, 2);
    return s[0];
}

// The low byte of each lane.
inline u8x8 low_bytes(i32x8 x)
{
    using u8x32 = uint8_t __attribute__((vector_size(32)));
    u8x32 b;
    std::memcpy(&b, &x, sizeof b);
    return __builtin_shufflevector(b, b, 0, 4, 8, 12, 16, 20, 24, 28);
}

}  // namespace mip::detail

#pragma GCC diagnostic pop
