// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/color/color.h"

#include "color/builtin_config.h"
#include "resample/row_kernels.h"
#include "mip/core/error.h"
#include "mip/core/names.h"

#include <initializer_list>
#include "mip/core/parallel.h"

#include <OpenColorIO/OpenColorIO.h>
#include <Imath/half.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <type_traits>
#include <vector>

namespace OCIO = OCIO_NAMESPACE;

namespace mip {

// ---- Exact sRGB ----------------------------------------------------------------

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

namespace {

// Linear values at which the nearest code steps from k to k+1: the decoded
// midpoints (k + 0.5)/max. Comparing a linear value against them in double gives
// round(max * linear_to_srgb(x)) exactly, without a pow per pixel.
template <int Max>
const std::vector<double>& srgb_thresholds()
{
    static const std::vector<double> table = [] {
        std::vector<double> t(Max);
        for (int k = 0; k < Max; ++k)
            t[size_t(k)] = srgb_to_linear((k + 0.5) / Max);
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
// every threshold by the tests. One value or whole rows (row_kernels.h).
class Srgb8Encoder {
public:
    Srgb8Encoder()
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

    // n values, as operator() encodes each (row_kernels.h).
    void encode_row(const float* in, uint8_t* out, int64_t n) const
    {
        detail::encode_srgb8_row(in, out, n, m_start.data(), last_bucket(), m_above.data());
    }

    uint8_t operator()(float x) const { return detail::srgb8_code(x, m_start.data(), last_bucket(), m_above.data()); }

private:
    static constexpr uint32_t one_bits = 0x3f800000u;  // 1.0f
    static constexpr int shift = 16;                   // keep 8 exponent + 7 mantissa bits
    uint32_t last_bucket() const { return uint32_t(m_start.size() - 1); }
    std::vector<uint32_t> m_start;  // the code of each bucket's smallest value
    std::array<float, 256> m_above{};
};

const Srgb8Encoder& srgb8_encoder()
{
    static const Srgb8Encoder encoder;
    return encoder;
}

}  // namespace

uint8_t linear_to_srgb_u8(float linear) { return srgb8_encoder()(linear); }
uint16_t linear_to_srgb_u16(float linear) { return uint16_t(linear_to_srgb_code<65535>(linear)); }
float srgb_u16_to_linear(uint16_t code) { return srgb_decode_table()[code]; }

// ---- Colour spaces and OCIO ----------------------------------------------------

std::string ColorSpace::tag() const
{
    switch (kind) {
    case TransferKind::SRGB: return "sRGB";
    case TransferKind::Linear: return name == "linear" ? "linear" : name;
    case TransferKind::Raw: return name == "raw" ? "Raw" : name;
    case TransferKind::OCIO: return name;
    }
    MIP_UNREACHABLE("unhandled TransferKind");
}

struct ColorConfig::Impl {
    OCIO::ConstConfigRcPtr config;
    std::string source;
    std::string scene_linear;  // name of the scene_linear role's colour space

    OCIO::ConstCPUProcessorRcPtr processor(const std::string& from, const std::string& to) const
    {
        try {
            return config->getProcessor(from.c_str(), to.c_str())->getDefaultCPUProcessor();
        } catch (const OCIO::Exception& e) {
            throw Error((source.empty() ? std::string("built-in OCIO config") : source) +
                        ": cannot convert " + from + " to " + to + ": " + e.what());
        }
    }
};

namespace {

std::shared_ptr<const ColorConfig::Impl> make_impl(OCIO::ConstConfigRcPtr config, std::string source)
{
    auto impl = std::make_shared<ColorConfig::Impl>();
    impl->config = std::move(config);
    impl->source = std::move(source);
    const std::string where = impl->source.empty() ? "built-in OCIO config" : impl->source;
    auto linear = impl->config->getColorSpace(OCIO::ROLE_SCENE_LINEAR);
    if (!linear)
        throw Error(where + ": the config has no scene_linear role");
    impl->scene_linear = linear->getName();
    return impl;
}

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

ColorConfig::ColorConfig(std::shared_ptr<const Impl> impl) : m_impl(std::move(impl)) {}

ColorConfig::ColorConfig()
{
    std::istringstream text(detail::builtin_ocio_config());
    try {
        m_impl = make_impl(OCIO::Config::CreateFromStream(text), "");
    } catch (const OCIO::Exception& e) {
        throw Error(std::string("built-in OCIO config: ") + e.what());
    }
}

ColorConfig ColorConfig::from_file(const std::string& path)
{
    try {
        return ColorConfig(make_impl(OCIO::Config::CreateFromFile(path.c_str()), path));
    } catch (const OCIO::Exception& e) {
        // OCIO's text names the file again and passes on its YAML parser's
        // words; say what is wrong with the file instead.
        std::string what = e.what();
        what = what.substr(0, what.find('\n'));
        const std::string again = "Error: Loading the OCIO profile '" + path + "' failed. ";
        if (what.rfind(again, 0) == 0)
            what = what.substr(again.size());
        if (what.find("yaml-cpp") != std::string::npos)
            what = "not YAML with an ocio_profile_version";
        throw Error(path + ": not a usable OCIO config: " + what);
    }
}

ColorConfig ColorConfig::load(const std::string& override_path)
{
    if (!override_path.empty())
        return from_file(override_path);
    if (const char* env = std::getenv("OCIO"); env && *env)
        return from_file(env);
    return ColorConfig();
}

const std::string& ColorConfig::source() const { return m_impl->source; }

std::string ColorConfig::cache_id() const { return m_impl->config->getCacheID(); }

namespace {

// srgb, linear and raw in any case; with `tags`, also the spellings of them
// that files' oiio:ColorSpace tags use (which, named with --colorspace, are
// the config's own colour spaces).
std::optional<ColorSpace> builtin_space(std::string_view name, bool tags)
{
    const auto any = [&](std::initializer_list<const char*> names) {
        for (const char* n : names)
            if (same_name(name, n) && (tags || n == *names.begin()))
                return true;
        return false;
    };
    if (any({"srgb", "srgb_texture", "srgb - texture", "srgb_tx"}))
        return ColorSpace{TransferKind::SRGB, "srgb"};
    if (any({"linear", "scene_linear", "lin_srgb", "lin_rec709"}))
        return ColorSpace{TransferKind::Linear, "linear"};
    if (any({"raw", "data", "non-color"}))
        return ColorSpace{TransferKind::Raw, "raw"};
    return std::nullopt;
}

}  // namespace

std::vector<std::string> ColorConfig::names() const
{
    std::vector<std::string> names;
    const OCIO::ConstConfigRcPtr& config = m_impl->config;
    for (int i = 0; i < config->getNumColorSpaces(); ++i)
        names.emplace_back(config->getColorSpaceNameByIndex(i));
    return names;
}

ColorSpace ColorConfig::resolve(std::string_view name) const
{
    if (const std::optional<ColorSpace> builtin = builtin_space(name, false))
        return *builtin;
    const std::string n(name);
    // OCIO matches names and aliases case-insensitively.
    auto cs = m_impl->config->getColorSpace(n.c_str());
    if (!cs) {
        const std::vector<std::string> known = names();
        std::string list;
        for (size_t i = 0; i < known.size() && i < 12; ++i)
            list += (i ? ", " : "") + known[i];
        if (known.size() > 12)
            list += ", ... (" + std::to_string(known.size()) + " in all)";
        std::vector<std::string> candidates{"srgb", "linear", "raw"};
        candidates.insert(candidates.end(), known.begin(), known.end());
        throw UsageError("unknown colour space '" + n + "' (srgb, linear, raw, or one of " +
                         (m_impl->source.empty() ? std::string("the built-in OCIO config") : m_impl->source) +
                         "'s: " + list + ")" + did_you_mean(n, candidates));
    }
    if (cs->isData())
        return {TransferKind::Raw, cs->getName()};
    if (cs->getName() == m_impl->scene_linear)
        return {TransferKind::Linear, cs->getName()};
    return {TransferKind::OCIO, cs->getName()};
}

std::optional<ColorSpace> ColorConfig::from_tag(std::string_view tag) const
{
    if (const std::optional<ColorSpace> builtin = builtin_space(tag, true))
        return builtin;
    const std::string t(tag);
    if (t.empty() || !m_impl->config->getColorSpace(t.c_str()))
        return std::nullopt;
    return resolve(t);
}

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
                    detail::lookup_u8_row(in, p, out.width * channels, lut[0]);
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

namespace {

// f(pixel, colour channels, alpha) over every pixel, rows split over threads.
template <class F>
void for_each_alpha_pixel(ImageView image, int alpha_channel, int threads, F f)
{
    if (alpha_channel < 0 || alpha_channel >= image.channels)
        return;
    const std::vector<int> cc = color_channels(image.channels, alpha_channel);
    parallel_for(image.height, threads, [&](int64_t y0, int64_t y1) {
        for (int64_t y = y0; y < y1; ++y) {
            float* p = image.row(y);
            for (int64_t x = 0; x < image.width; ++x, p += image.pixel_stride)
                f(p, cc, p[alpha_channel]);
        }
    });
}

}  // namespace

void premultiply(ImageView image, int alpha_channel, int threads)
{
    for_each_alpha_pixel(image, alpha_channel, threads, [](float* p, const std::vector<int>& cc, float a) {
        for (int c : cc)
            p[c] *= a;
    });
}

void unpremultiply(ImageView image, int alpha_channel, int threads)
{
    for_each_alpha_pixel(image, alpha_channel, threads, [](float* p, const std::vector<int>& cc, float a) {
        for (int c : cc)
            p[c] = a > 0.0f ? p[c] / a : 0.0f;
    });
}

namespace {

// The colour range: colour >= r.color_floor, alpha in [r.alpha_low,
// r.alpha_high]. Counts the values of one pixel outside it and, with Fix,
// moves them inside.
template <bool Fix>
uint64_t range_pixel(float* p, const std::vector<int>& cc, int alpha_channel, int channels, const ColorRange& r)
{
    uint64_t n = 0;
    for (int c : cc)
        if (p[c] < r.color_floor) {
            if constexpr (Fix)
                p[c] = r.color_floor;
            ++n;
        }
    if (alpha_channel >= 0 && alpha_channel < channels) {
        float& a = p[alpha_channel];
        if (a < r.alpha_low || a > r.alpha_high) {
            if constexpr (Fix)
                a = std::clamp(a, r.alpha_low, r.alpha_high);
            ++n;
        }
    }
    return n;
}

template <bool Fix>
uint64_t range_pass(ImageView image, int alpha_channel, int threads, const ColorRange& range)
{
    const std::vector<int> cc = color_channels(image.channels, alpha_channel);
    // Every value a colour value, packed: one flat loop per row.
    const bool all_colour = int(cc.size()) == image.channels && image.pixel_stride == image.channels;
    // One count per row, summed in row order: the same total for any thread count.
    std::vector<uint64_t> counts(size_t(image.height), 0);
    parallel_for(image.height, threads, [&](int64_t y0, int64_t y1) {
        for (int64_t y = y0; y < y1; ++y) {
            float* p = image.row(y);
            uint64_t n = 0;
            if (all_colour)
                n = detail::clamp_below_row(p, image.width * image.channels, range.color_floor, Fix);
            else
                for (int64_t x = 0; x < image.width; ++x, p += image.pixel_stride)
                    n += range_pixel<Fix>(p, cc, alpha_channel, image.channels, range);
            counts[size_t(y)] = n;
        }
    });
    uint64_t total = 0;
    for (uint64_t n : counts)
        total += n;
    return total;
}

}  // namespace

uint64_t clamp_to_color_range(ImageView image, int alpha_channel, int threads, const ColorRange& range)
{
    MIP_ASSERT(range.color_floor <= 0.0f && range.alpha_low <= 0.0f && range.alpha_high >= 1.0f);
    return range_pass<true>(image, alpha_channel, threads, range);
}

uint64_t count_outside_color_range(ConstImageView image, int alpha_channel, int threads)
{
    // Nothing is written when Fix is false.
    const ImageView view{const_cast<float*>(image.data), image.width, image.height, image.channels,
                         image.pixel_stride, image.row_stride};
    return range_pass<false>(view, alpha_channel, threads, ColorRange{});
}

ColorRange ColorRange::widened_to(ConstImageView image, int alpha_channel, int threads) const
{
    const std::vector<int> cc = color_channels(image.channels, alpha_channel);
    const bool alpha = alpha_channel >= 0 && alpha_channel < image.channels;
    // One range per row, taken together in row order (min and max are exact in
    // any order; NaN widens nothing).
    std::vector<ColorRange> rows(size_t(image.height), *this);
    parallel_for(image.height, threads, [&](int64_t y0, int64_t y1) {
        for (int64_t y = y0; y < y1; ++y) {
            ColorRange& r = rows[size_t(y)];
            const float* p = image.row(y);
            for (int64_t x = 0; x < image.width; ++x, p += image.pixel_stride) {
                for (int c : cc)
                    r.color_floor = p[c] < r.color_floor ? p[c] : r.color_floor;
                if (alpha) {
                    const float a = p[alpha_channel];
                    r.alpha_low = a < r.alpha_low ? a : r.alpha_low;
                    r.alpha_high = a > r.alpha_high ? a : r.alpha_high;
                }
            }
        }
    });
    ColorRange out = *this;
    for (const ColorRange& r : rows) {
        out.color_floor = std::min(out.color_floor, r.color_floor);
        out.alpha_low = std::min(out.alpha_low, r.alpha_low);
        out.alpha_high = std::max(out.alpha_high, r.alpha_high);
    }
    return out;
}

}  // namespace mip
