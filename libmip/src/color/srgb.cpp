// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// Exact sRGB: the transfer functions in double, the quantisers, and the
// tables and 8-bit encoder built from them.

#include "color/srgb_tables.h"

#include <cmath>
#include <cstring>

namespace mip {

double srgb_to_linear(double v)
{
    return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

double linear_to_srgb(double v)
{
    return v <= 0.0031308 ? v * 12.92 : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
}

uint8_t quantize_u8(float value)
{
    if (!(value > 0.0f))
        return 0;
    if (value >= 1.0f)
        return 255;
    return uint8_t(std::floor(double(value) * 255.0 + 0.5));
}

uint16_t quantize_u16(float value)
{
    if (!(value > 0.0f))
        return 0;
    if (value >= 1.0f)
        return 65535;
    return uint16_t(std::floor(double(value) * 65535.0 + 0.5));
}

namespace detail {

const std::vector<float>& srgb_decode_table()
{
    static const std::vector<float> table = [] {
        std::vector<float> t(65536);
        for (int k = 0; k < 65536; ++k)
            t[size_t(k)] = float(srgb_to_linear(k / 65535.0));
        return t;
    }();
    return table;
}

// Which channels carry colour: 0..2, except alpha.
std::vector<int> color_channels(int channels, int alpha_channel)
{
    std::vector<int> out;
    for (int c = 0; c < std::min(channels, 3); ++c)
        if (c != alpha_channel)
            out.push_back(c);
    return out;
}

Srgb8Encoder::Srgb8Encoder()
{
    m_start.resize(size_t(one_bits >> shift) + 1);
    for (size_t b = 0; b < m_start.size(); ++b) {
        const uint32_t bits = uint32_t(b) << shift;
        float lowest;
        std::memcpy(&lowest, &bits, sizeof lowest);
        m_start[b] = uint32_t(linear_to_srgb_code<255>(lowest));
    }
    // A float x is >= the double threshold t exactly when x >= the
    // smallest float not below t; code 255 never steps further.
    const std::vector<double>& t = srgb_thresholds<255>();
    for (size_t k = 0; k < 255; ++k) {
        float f = float(t[k]);
        if (double(f) < t[k])
            f = std::nextafter(f, INFINITY);
        m_above[k] = f;
    }
    m_above[255] = INFINITY;
}

const Srgb8Encoder& srgb8_encoder()
{
    static const Srgb8Encoder encoder;
    return encoder;
}

}  // namespace detail

uint8_t linear_to_srgb_u8(float linear) { return detail::srgb8_encoder()(linear); }
uint16_t linear_to_srgb_u16(float linear) { return uint16_t(detail::linear_to_srgb_code<65535>(linear)); }
float srgb_u16_to_linear(uint16_t code) { return detail::srgb_decode_table()[code]; }

}  // namespace mip
