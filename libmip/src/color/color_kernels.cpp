// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "color/color_kernels.h"

#include "core/cpu_dispatch.h"

namespace mip::detail {

MIP_ROW_CLONES uint64_t clamp_below_row(float* __restrict values, int64_t n, float floor, bool fix)
{
    uint64_t count = 0;
    if (fix) {
        for (int64_t i = 0; i < n; ++i) {
            const bool below = values[i] < floor;
            count += below ? 1 : 0;
            values[i] = below ? floor : values[i];
        }
    } else {
        for (int64_t i = 0; i < n; ++i)
            count += values[i] < floor ? 1 : 0;
    }
    return count;
}

namespace {

#ifdef MIP_HAVE_AVX2_PATH
__attribute__((target("avx2"))) int64_t encode_srgb8_avx2(const float* in, uint8_t* out, int64_t n,
                                                           const uint32_t* start, uint32_t last_bucket,
                                                           const float* above)
{
    const __m256i last = _mm256_set1_epi32(int(last_bucket));
    const __m256i code255 = _mm256_set1_epi32(255);
    const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.0f);
    int64_t i = 0;
    for (; i + 8 <= n; i += 8) {
        const __m256 x = _mm256_loadu_ps(in + i);
        const __m256i bucket = _mm256_min_epu32(_mm256_srli_epi32(_mm256_castps_si256(x), 16), last);
        __m256i code = _mm256_i32gather_epi32(reinterpret_cast<const int*>(start), bucket, 4);
        const __m256 threshold = _mm256_i32gather_ps(above, code, 4);
        // A true comparison is all ones: subtracting it adds one.
        code = _mm256_sub_epi32(code, _mm256_castps_si256(_mm256_cmp_ps(x, threshold, _CMP_GE_OQ)));
        code = _mm256_and_si256(code, _mm256_castps_si256(_mm256_cmp_ps(x, zero, _CMP_GT_OQ)));
        code = _mm256_blendv_epi8(code, code255, _mm256_castps_si256(_mm256_cmp_ps(x, one, _CMP_GE_OQ)));
        const __m128i words = _mm_packus_epi32(_mm256_castsi256_si128(code), _mm256_extracti128_si256(code, 1));
        _mm_storel_epi64(reinterpret_cast<__m128i*>(out + i), _mm_packus_epi16(words, words));
    }
    return i;
}

__attribute__((target("avx2"))) int64_t lookup_u8_avx2(const uint8_t* in, float* out, int64_t n, const float* table)
{
    int64_t i = 0;
    for (; i + 8 <= n; i += 8) {
        const __m256i codes = _mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(in + i)));
        _mm256_storeu_ps(out + i, _mm256_i32gather_ps(table, codes, 4));
    }
    return i;
}

#endif

}  // namespace

void lookup_u8_row(const uint8_t* in, float* out, int64_t n, const float* table)
{
    int64_t i = 0;
#ifdef MIP_HAVE_AVX2_PATH
    if (has_avx2())
        i = lookup_u8_avx2(in, out, n, table);
#endif
    for (; i < n; ++i)
        out[i] = table[in[i]];
}

void encode_srgb8_row(const float* in, uint8_t* out, int64_t n, const uint32_t* start, uint32_t last_bucket,
                      const float* above)
{
    int64_t i = 0;
#ifdef MIP_HAVE_AVX2_PATH
    if (has_avx2())
        i = encode_srgb8_avx2(in, out, n, start, last_bucket, above);
#endif
    for (; i < n; ++i)
        out[i] = srgb8_code(in[i], start, last_bucket, above);
}

}  // namespace mip::detail
