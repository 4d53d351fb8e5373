// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// The exact sRGB tables and loops the colour code shares (srgb.cpp,
// color_config.cpp, color_transfer.cpp, alpha_range.cpp): thresholds and
// decode tables, the 8-bit encoder, which channels are colour.

#include "color/color_kernels.h"
#include "mip/color/color.h"
#include "mip/core/image.h"
#include "mip/core/parallel.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace mip::detail {

// Linear values at which the nearest code steps from k to k+1: the decoded
// midpoints (k + 0.5)/max. Comparing a linear value against them in double gives
// round(max * linear_to_srgb(x)) exactly, without a pow per pixel.
template <int Max>
const std::vector<double>& srgb_thresholds()
{
    static const std::vector<double> table = [] {
        std::vector<double> t(Max);
        for (int k = 0; k < Max; ++k)
            t[size_t(k)] = mip::srgb_to_linear((k + 0.5) / Max);
        return t;
    }();
    return table;
}

template <int Max>
int linear_to_srgb_code(float linear)
{
    if (!(linear > 0.0f))
        return 0;
    const std::vector<double>& t = srgb_thresholds<Max>();
    return int(std::upper_bound(t.begin(), t.end(), double(linear)) - t.begin());
}

// The linear value of every 16-bit sRGB code.
const std::vector<float>& srgb_decode_table();

// Which channels carry colour: 0..2, except alpha.
std::vector<int> color_channels(int channels, int alpha_channel);

// Applies f to every colour value of the image, rows split over threads.
template <class F>
void for_each_color_value(ImageView image, int alpha_channel, int threads, F f)
{
    const std::vector<int> cc = color_channels(image.channels, alpha_channel);
    parallel_for(image.height, threads, [&](int64_t y0, int64_t y1) {
        for (int64_t y = y0; y < y1; ++y) {
            float* p = image.row(y);
            for (int64_t x = 0; x < image.width; ++x, p += image.pixel_stride)
                for (int c : cc)
                    p[c] = f(p[c]);
        }
    });
}

// The 8-bit encoder is on the hot path of every sRGB texture, so it avoids the
// binary search: the float's top bits (exponent and 7 mantissa bits, buckets
// less than 1% wide) index the code of the bucket's smallest value, and one
// comparison with the exact threshold above it steps it up (no bucket holds two
// thresholds, tested). Same results as linear_to_srgb_code<255>, checked around
// every threshold by the tests. One value or whole rows (color_kernels.h).
class Srgb8Encoder {
public:
    Srgb8Encoder();

    // n values, as operator() encodes each (color_kernels.h).
    void encode_row(const float* in, uint8_t* out, int64_t n) const
    {
        encode_srgb8_row(in, out, n, m_start.data(), last_bucket(), m_above.data());
    }

    uint8_t operator()(float x) const { return srgb8_code(x, m_start.data(), last_bucket(), m_above.data()); }

private:
    static constexpr uint32_t one_bits = 0x3f800000u;  // 1.0f
    static constexpr int shift = 16;                   // keep 8 exponent + 7 mantissa bits
    uint32_t last_bucket() const { return uint32_t(m_start.size() - 1); }
    std::vector<uint32_t> m_start;  // the code of each bucket's smallest value
    std::array<float, 256> m_above{};
};

const Srgb8Encoder& srgb8_encoder();

}  // namespace mip::detail
