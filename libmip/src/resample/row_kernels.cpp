// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "resample/row_kernels.h"

#include <algorithm>
#include <cstring>

#include "core/cpu_dispatch.h"

namespace mip::detail {

namespace {

using v4 = float __attribute__((vector_size(16)));
using v8 = float __attribute__((vector_size(32)));

// Always inlined into the kernels, so the note that returning a 32-byte vector
// from a function compiled without AVX would change the ABI does not apply.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
inline __attribute__((always_inline)) v8 load8(const float* p)
{
    v8 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}

inline __attribute__((always_inline)) void store8(float* p, v8 v) { std::memcpy(p, &v, sizeof v); }

}  // namespace

MIP_ROW_CLONES void weighted_rows(float* __restrict out, const float* const* __restrict rows,
                                  const float* __restrict weights, int64_t taps, int64_t n)
{
    // Taps in groups: each group's sums stay in registers, and are stored (and
    // reloaded by the next group) once per group. Four vectors at a time, so the
    // adds of one tap do not wait for each other.
    constexpr int64_t group = 16;
    for (int64_t k0 = 0; k0 < taps; k0 += group) {
        const int64_t k1 = std::min(taps, k0 + group);
        const bool first = k0 == 0;
        const int64_t kb = first ? 1 : k0;
        int64_t i = 0;
        for (; i + 32 <= n; i += 32) {
            v8 a0, a1, a2, a3;
            if (first) {
                const float w = weights[0];
                const float* r = rows[0] + i;
                a0 = w * load8(r), a1 = w * load8(r + 8), a2 = w * load8(r + 16), a3 = w * load8(r + 24);
            } else {
                a0 = load8(out + i), a1 = load8(out + i + 8), a2 = load8(out + i + 16), a3 = load8(out + i + 24);
            }
            for (int64_t k = kb; k < k1; ++k) {
                const float w = weights[k];
                const float* r = rows[k] + i;
                a0 += w * load8(r), a1 += w * load8(r + 8), a2 += w * load8(r + 16), a3 += w * load8(r + 24);
            }
            store8(out + i, a0), store8(out + i + 8, a1), store8(out + i + 16, a2), store8(out + i + 24, a3);
        }
        for (; i < n; ++i) {
            float a = first ? weights[0] * rows[0][i] : out[i];
            for (int64_t k = kb; k < k1; ++k)
                a += weights[k] * rows[k][i];
            out[i] = a;
        }
    }
}
#pragma GCC diagnostic pop

namespace {

template <int C>
inline __attribute__((always_inline)) v4 load_pixel(const float* in, int32_t i, int32_t last)
{
    const float* p = in + int64_t(i) * C;
    v4 v;
    if (C == 4 || i < last)
        std::memcpy(&v, p, sizeof v);
    else
        v = v4{p[0], p[1], p[2], 0.0f};
    return v;
}

// acc += {w0 x4, w1 x4} * {p0, p1}: one tap of an output pixel pair.
inline __attribute__((always_inline)) void add_pair(v8& acc, v4 p0, v4 p1, float w0, float w1)
{
    const v8 v = __builtin_shufflevector(p0, p1, 0, 1, 2, 3, 4, 5, 6, 7);
    const v4 w0v = {w0, w0, w0, w0}, w1v = {w1, w1, w1, w1};
    acc += __builtin_shufflevector(w0v, w1v, 0, 1, 2, 3, 4, 5, 6, 7) * v;
}

template <int C>
inline __attribute__((always_inline)) void horizontal_row(const float* in, int64_t in_width, float* out,
                                                          int64_t out_width, const int64_t* offsets,
                                                          const int32_t* index, const float* weight,
                                                          const int32_t* run)
{
    const int32_t last = int32_t(in_width - 1);
    int64_t x = 0;
    for (; x + 1 < out_width; x += 2) {
        const int64_t b0 = offsets[x], b1 = offsets[x + 1], e1 = offsets[x + 2];
        const int64_t n = b1 - b0;
        if (e1 - b1 != n)
            break;  // the rest one pixel at a time
        v8 acc = {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f};
        const int32_t r0 = run[x], r1 = run[x + 1];
        // Both runs of consecutive pixels, neither reaching the last one (whose
        // fourth float a 3-channel load would read past the row).
        if (r0 >= 0 && r1 >= 0 && (C == 4 || (r0 + n <= last && r1 + n <= last))) {
            const float* p0 = in + int64_t(r0) * C;
            const float* p1 = in + int64_t(r1) * C;
            for (int64_t k = 0; k < n; ++k, p0 += C, p1 += C) {
                v4 q0, q1;
                std::memcpy(&q0, p0, sizeof q0);
                std::memcpy(&q1, p1, sizeof q1);
                add_pair(acc, q0, q1, weight[b0 + k], weight[b1 + k]);
            }
        } else {
            for (int64_t k = 0; k < n; ++k)
                add_pair(acc, load_pixel<C>(in, index[b0 + k], last), load_pixel<C>(in, index[b1 + k], last),
                         weight[b0 + k], weight[b1 + k]);
        }
        float lanes[8];
        std::memcpy(lanes, &acc, sizeof lanes);
        std::memcpy(out + x * C, lanes, C * sizeof(float));
        std::memcpy(out + (x + 1) * C, lanes + 4, C * sizeof(float));
    }
    for (; x < out_width; ++x) {
        v4 acc = {0.0f, 0.0f, 0.0f, 0.0f};
        for (int64_t k = offsets[x]; k < offsets[x + 1]; ++k) {
            const float w = weight[k];
            acc += v4{w, w, w, w} * load_pixel<C>(in, index[k], last);
        }
        std::memcpy(out + x * C, &acc, C * sizeof(float));
    }
}

}  // namespace

MIP_ROW_CLONES void horizontal_row3(const float* in, int64_t in_width, float* out, int64_t out_width,
                                    const int64_t* offsets, const int32_t* index, const float* weight,
                                    const int32_t* run)
{
    horizontal_row<3>(in, in_width, out, out_width, offsets, index, weight, run);
}

MIP_ROW_CLONES void horizontal_row4(const float* in, int64_t in_width, float* out, int64_t out_width,
                                    const int64_t* offsets, const int32_t* index, const float* weight,
                                    const int32_t* run)
{
    horizontal_row<4>(in, in_width, out, out_width, offsets, index, weight, run);
}

}  // namespace mip::detail
