// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// Values between a colour space and linear light: float in place (to_linear,
// from_linear), integer codes to float through exact tables (decode_codes),
// and linear float to the stored type (encode), the sRGB paths without a pow
// per value.

#include "color/config_impl.h"
#include "color/srgb_tables.h"
#include "mip/core/parallel.h"

#include <Imath/half.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace mip {

using namespace detail;

namespace {

// Runs an OCIO processor over the colour channels, in bands of rows.
void apply_ocio(const OCIO::ConstCPUProcessorRcPtr& proc, ImageView image, int alpha_channel,
                int threads)
{
    const std::vector<int> cc = color_channels(image.channels, alpha_channel);
    if (cc.empty())
        return;
    const bool rgb = cc.size() == 3 && cc[0] == 0 && cc[1] == 1 && cc[2] == 2;
    parallel_for(image.height, threads, [&](int64_t y0, int64_t y1) {
        std::vector<float> rgb_row;
        for (int64_t y = y0; y < y1; ++y) {
            float* p = image.row(y);
            if (rgb) {
                OCIO::PackedImageDesc desc(p, long(image.width), 1, 3, OCIO::BIT_DEPTH_F32,
                                           sizeof(float), ptrdiff_t(image.pixel_stride * sizeof(float)),
                                           ptrdiff_t(image.row_stride * sizeof(float)));
                proc->apply(desc);
                continue;
            }
            // Grey (or two colour channels): run each through OCIO as (v, v, v).
            rgb_row.assign(size_t(image.width) * 3, 0.0f);
            for (int c : cc) {
                for (int64_t x = 0; x < image.width; ++x)
                    for (int k = 0; k < 3; ++k)
                        rgb_row[size_t(x * 3 + k)] = p[x * image.pixel_stride + c];
                OCIO::PackedImageDesc desc(rgb_row.data(), long(image.width), 1, 3);
                proc->apply(desc);
                for (int64_t x = 0; x < image.width; ++x)
                    p[x * image.pixel_stride + c] = rgb_row[size_t(x * 3 + c % 3)];
            }
        }
    });
}

}  // namespace

void ColorConfig::to_linear(ImageView image, int alpha_channel, const ColorSpace& space,
                            PixelType source_type, int threads) const
{
    switch (space.kind) {
    case TransferKind::Linear:
    case TransferKind::Raw: return;
    case TransferKind::SRGB:
        if (info(source_type).is_integer) {
            // Integer codes of up to 16 bits lie exactly on the 16-bit grid.
            const std::vector<float>& table = srgb_decode_table();
            for_each_color_value(image, alpha_channel, threads, [&](float v) {
                const float code = std::clamp(v, 0.0f, 1.0f) * 65535.0f + 0.5f;
                return table[size_t(code)];
            });
        } else {
            for_each_color_value(image, alpha_channel, threads, [](float v) {
                return v <= 0.0f ? float(double(v) / 12.92) : float(srgb_to_linear(v));
            });
        }
        return;
    case TransferKind::OCIO:
        apply_ocio(m_impl->processor(space.name, m_impl->scene_linear), image, alpha_channel,
                   threads);
        return;
    }
}

namespace {

// Codes of type T to float through one table per channel (the sRGB table for
// colour channels, code / max for the others): a load per value, no branch.
template <class T, int C>
void decode_row(const T* in, float* p, int64_t width, int64_t stride, const float* const* lut, int channels)
{
    const int n = C > 0 ? C : channels;
    for (int64_t x = 0; x < width; ++x, in += n, p += stride)
        for (int c = 0; c < n; ++c)
            p[c] = lut[c][in[c]];
}

template <class T>
void decode_rows(const T* codes, ImageView out, const float* const* lut, int threads)
{
    const int channels = out.channels;
    parallel_for(out.height, threads, [&](int64_t y0, int64_t y1) {
        for (int64_t y = y0; y < y1; ++y) {
            const T* in = codes + size_t(y * out.width * channels);
            float* p = out.row(y);
            if constexpr (std::is_same_v<T, uint8_t>) {
                if (out.pixel_stride == channels) {
                    // The whole row through the first channel's table, then the
                    // channels with another table (alpha, say) again.
                    lookup_u8_row(in, p, out.width * channels, lut[0]);
                    for (int c = 1; c < channels; ++c)
                        if (lut[c] != lut[0])
                            for (int64_t x = 0; x < out.width; ++x)
                                p[x * channels + c] = lut[c][in[x * channels + c]];
                    continue;
                }
            }
            switch (channels) {
            case 3: decode_row<T, 3>(in, p, out.width, out.pixel_stride, lut, channels); break;
            case 4: decode_row<T, 4>(in, p, out.width, out.pixel_stride, lut, channels); break;
            default: decode_row<T, 0>(in, p, out.width, out.pixel_stride, lut, channels); break;
            }
        }
    });
}

// code / (2^bits - 1) for every code, computed as float(code) / float(max).
const std::vector<float>& plain_table(int bits)
{
    static const auto make = [](int b) {
        std::vector<float> t(size_t(1) << b);
        const float max = float((1 << b) - 1);
        for (size_t k = 0; k < t.size(); ++k)
            t[k] = float(k) / max;
        return t;
    };
    static const std::vector<float> t8 = make(8), t16 = make(16);
    return bits == 8 ? t8 : t16;
}

}  // namespace

void ColorConfig::decode_codes(const void* codes, int bits, ImageView out, int alpha_channel,
                               const ColorSpace& space, int threads) const
{
    MIP_ASSERT(bits == 8 || bits == 16);
    // 8-bit codes get a table of their own: k / 255 is the same double as
    // 257 k / 65535, so the values are srgb_decode_table's, without its 65,536
    // pow calls (3 ms, most of a small texture's decode).
    static const std::array<float, 256> table8 = [] {
        std::array<float, 256> t{};
        for (int k = 0; k < 256; ++k)
            t[size_t(k)] = float(srgb_to_linear(k / 255.0));
        return t;
    }();
    const float* srgb = bits == 8 ? table8.data() : srgb_decode_table().data();
    std::vector<const float*> lut(size_t(out.channels), plain_table(bits).data());
    if (space.kind == TransferKind::SRGB)
        for (int c : color_channels(out.channels, alpha_channel))
            lut[size_t(c)] = srgb;
    if (bits == 8)
        decode_rows(static_cast<const uint8_t*>(codes), out, lut.data(), threads);
    else
        decode_rows(static_cast<const uint16_t*>(codes), out, lut.data(), threads);
    if (space.kind == TransferKind::OCIO)
        apply_ocio(m_impl->processor(space.name, m_impl->scene_linear), out, alpha_channel, threads);
}

void ColorConfig::from_linear(ImageView image, int alpha_channel, const ColorSpace& space,
                              int threads) const
{
    switch (space.kind) {
    case TransferKind::Linear:
    case TransferKind::Raw: return;
    case TransferKind::SRGB:
        for_each_color_value(image, alpha_channel, threads, [](float v) {
            return v <= 0.0f ? float(double(v) * 12.92) : float(linear_to_srgb(v));
        });
        return;
    case TransferKind::OCIO:
        apply_ocio(m_impl->processor(m_impl->scene_linear, space.name), image, alpha_channel,
                   threads);
        return;
    }
}

namespace {

template <class T, class Color, class Plain>
void encode_rows(ConstImageView src, int alpha_channel, T* out, int threads, Color color,
                 Plain plain)
{
    const int channels = src.channels;
    std::array<bool, 64> is_color{};
    for (int c : color_channels(channels, alpha_channel))
        is_color[size_t(c)] = true;
    parallel_for(src.height, threads, [&](int64_t y0, int64_t y1) {
        for (int64_t y = y0; y < y1; ++y) {
            const float* p = src.row(y);
            T* o = out + y * src.width * channels;
            for (int64_t x = 0; x < src.width; ++x, p += src.pixel_stride, o += channels)
                for (int c = 0; c < channels; ++c)
                    o[c] = (c < 64 && is_color[size_t(c)]) ? color(p[c]) : plain(p[c]);
        }
    });
}

}  // namespace

void ColorConfig::encode(ConstImageView linear, int alpha_channel, const ColorSpace& space,
                         PixelType out_type, void* out, int threads) const
{
    // The exact sRGB-to-integer paths avoid a pow per value; every other case goes
    // through encoded float.
    if (space.kind == TransferKind::SRGB && out_type == PixelType::UInt8) {
        const Srgb8Encoder& encoder = srgb8_encoder();
        if (linear.pixel_stride != linear.channels) {
            encode_rows(linear, alpha_channel, static_cast<uint8_t*>(out), threads,
                        [&encoder](float v) { return encoder(v); }, quantize_u8);
            return;
        }
        // Whole rows as colour, then the channels that are not colour again.
        const int channels = linear.channels;
        const std::vector<int> colour = color_channels(channels, alpha_channel);
        std::vector<int> plain;
        for (int c = 0; c < channels; ++c)
            if (std::find(colour.begin(), colour.end(), c) == colour.end())
                plain.push_back(c);
        parallel_for(linear.height, threads, [&](int64_t y0, int64_t y1) {
            for (int64_t y = y0; y < y1; ++y) {
                const float* p = linear.row(y);
                uint8_t* o = static_cast<uint8_t*>(out) + y * linear.width * channels;
                encoder.encode_row(p, o, linear.width * channels);
                for (int c : plain)
                    for (int64_t x = 0; x < linear.width; ++x)
                        o[x * channels + c] = quantize_u8(p[x * channels + c]);
            }
        });
        return;
    }
    if (space.kind == TransferKind::SRGB && out_type == PixelType::UInt16) {
        encode_rows(linear, alpha_channel, static_cast<uint16_t*>(out), threads,
                    linear_to_srgb_u16, quantize_u16);
        return;
    }
    Image encoded;
    ConstImageView src = linear;
    if (space.kind == TransferKind::SRGB || space.kind == TransferKind::OCIO) {
        encoded = Image(linear.width, linear.height, linear.channels);
        for (int64_t y = 0; y < linear.height; ++y)
            for (int64_t x = 0; x < linear.width; ++x)
                std::copy_n(linear.pixel(x, y), linear.channels, encoded.view().pixel(x, y));
        from_linear(encoded.view(), alpha_channel, space, threads);
        src = encoded.view();
    }
    auto same = [](float v) { return v; };
    switch (out_type) {
    case PixelType::UInt8:
        encode_rows(src, alpha_channel, static_cast<uint8_t*>(out), threads, quantize_u8, quantize_u8);
        return;
    case PixelType::UInt16:
        encode_rows(src, alpha_channel, static_cast<uint16_t*>(out), threads, quantize_u16,
                    quantize_u16);
        return;
    case PixelType::Half: {
        // Saturated: an encoded value can leave half's range where the linear
        // one did not (sRGB's linear segment scales negatives by 12.92).
        auto to_half = [](float v) { return half(std::clamp(v, -65504.0f, 65504.0f)); };
        encode_rows(src, alpha_channel, static_cast<half*>(out), threads, to_half, to_half);
        return;
    }
    case PixelType::Float:
        encode_rows(src, alpha_channel, static_cast<float*>(out), threads, same, same);
        return;
    }
}

}  // namespace mip
