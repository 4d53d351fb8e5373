// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/color/color.h"

#include "mip/core/error.h"
#include "reference.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <vector>

using namespace mip;

TEST(Color, SrgbCurveMatchesTheStandard)
{
    for (double v = 0; v <= 1.0; v += 1.0 / 1024) {
        EXPECT_NEAR(srgb_to_linear(v), ref::srgb_decode(v), 1e-15);
        EXPECT_NEAR(linear_to_srgb(srgb_to_linear(v)), v, 1e-12);
    }
    EXPECT_NEAR(srgb_to_linear(0.5), 0.21404114048223255, 1e-15);
    EXPECT_NEAR(linear_to_srgb(0.5), 0.7353569830524495, 1e-15);
    EXPECT_EQ(srgb_to_linear(0.0), 0.0);
    EXPECT_NEAR(srgb_to_linear(1.0), 1.0, 1e-15);
}

TEST(Color, EveryEightBitCodeRoundTrips)
{
    for (int k = 0; k < 256; ++k) {
        const float lin = srgb_u16_to_linear(uint16_t(k * 257));
        EXPECT_EQ(linear_to_srgb_u8(lin), k);
        EXPECT_FLOAT_EQ(lin, float(ref::srgb_decode(k / 255.0)));
    }
}

TEST(Color, EverySixteenBitCodeRoundTrips)
{
    for (int k = 0; k < 65536; ++k)
        ASSERT_EQ(linear_to_srgb_u16(srgb_u16_to_linear(uint16_t(k))), k) << k;
}

TEST(Color, EncodingRoundsToTheNearestCode)
{
    for (double lin = 0; lin <= 1.0; lin += 0.000731) {
        const int expect = int(std::floor(255.0 * ref::srgb_encode(float(lin)) + 0.5));
        EXPECT_EQ(linear_to_srgb_u8(float(lin)), expect) << lin;
    }
    EXPECT_EQ(linear_to_srgb_u8(-1.0f), 0);
    EXPECT_EQ(linear_to_srgb_u8(2.0f), 255);
    EXPECT_EQ(linear_to_srgb_u8(std::nanf("")), 0);
    EXPECT_EQ(quantize_u8(0.5f), 128);  // 127.5 rounds up
    EXPECT_EQ(quantize_u16(1.0f / 65535.0f), 1);
}

TEST(Color, FastEightBitEncoderIsExactEverywhere)
{
    // Around every decision threshold, and on a dense sweep, the table-driven
    // encoder gives round(255 * encode(x)) computed in double.
    auto exact = [](float x) {
        return int(std::floor(255.0 * ref::srgb_encode(std::clamp(double(x), 0.0, 1.0)) + 0.5));
    };
    for (int k = 0; k < 255; ++k) {
        const float t = float(ref::srgb_decode((k + 0.5) / 255.0));
        for (float x : {std::nextafter(t, 0.0f), t, std::nextafter(t, 2.0f)})
            ASSERT_EQ(linear_to_srgb_u8(x), exact(x)) << x;
    }
    for (float x = 1e-9f; x < 1.0f; x *= 1.0007f)
        ASSERT_EQ(linear_to_srgb_u8(x), exact(x)) << x;
}

TEST(Color, CheckerboardAveragesTo188)
{
    // Black and white averaged in linear light: 0.5 linear is sRGB 187.5 -> 188.
    const float mean = 0.5f * (srgb_u16_to_linear(0) + srgb_u16_to_linear(65535));
    EXPECT_EQ(linear_to_srgb_u8(mean), 188);
}

TEST(Color, BuiltInConfigResolvesNames)
{
    const ColorConfig colors;
    EXPECT_TRUE(colors.source().empty());
    EXPECT_EQ(colors.resolve("srgb").kind, TransferKind::SRGB);
    EXPECT_EQ(colors.resolve("linear").kind, TransferKind::Linear);
    EXPECT_EQ(colors.resolve("raw").kind, TransferKind::Raw);
    EXPECT_EQ(colors.resolve("Raw").kind, TransferKind::Raw);
    EXPECT_EQ(colors.resolve("lin_rec709").kind, TransferKind::Linear);
    EXPECT_EQ(colors.resolve("srgb_tx").kind, TransferKind::OCIO);
    EXPECT_EQ(colors.resolve("ACEScg").kind, TransferKind::OCIO);
    EXPECT_THROW(colors.resolve("no-such-space"), UsageError);
    EXPECT_EQ(colors.from_tag("sRGB")->kind, TransferKind::SRGB);
    EXPECT_EQ(colors.from_tag("Linear")->kind, TransferKind::Linear);
    EXPECT_FALSE(colors.from_tag("GammaCorrected9.9"));
}

TEST(Color, NamesMatchInAnyCaseAndAnUnknownOneListsTheConfigs)
{
    const ColorConfig colors;
    EXPECT_EQ(colors.resolve("sRGB").kind, TransferKind::SRGB);  // the spelling mkmip writes
    EXPECT_EQ(colors.resolve("Linear").kind, TransferKind::Linear);
    EXPECT_EQ(colors.resolve("RAW").kind, TransferKind::Raw);
    EXPECT_EQ(colors.resolve("acescg").name, "ACEScg");  // OCIO's name, whatever the case typed
    const std::vector<std::string> names = colors.names();
    EXPECT_NE(std::find(names.begin(), names.end(), "ACEScg"), names.end());
    try {
        colors.resolve("ACEScgg");
        FAIL() << "an unknown name";
    } catch (const UsageError& e) {
        const std::string text = e.what();
        EXPECT_NE(text.find("sRGB - Texture, "), std::string::npos) << text;
        EXPECT_NE(text.find("(did you mean 'ACEScg'?)"), std::string::npos) << text;
    }
}

TEST(Color, IntegerSourcesDecodeThroughTheExactTable)
{
    // Float values that came from 8-bit codes decode to the exact sRGB value of
    // the code, both through to_linear (integer source) and decode_codes.
    const ColorConfig colors;
    Image img(256, 1, 1);
    std::vector<unsigned char> codes(256);
    for (int k = 0; k < 256; ++k) {
        img.at(k, 0, 0) = float(k) / 255.0f;
        codes[size_t(k)] = (unsigned char)k;
    }
    Image decoded(256, 1, 1);
    colors.to_linear(img.view(), -1, colors.resolve("srgb"), PixelType::UInt8, 1);
    colors.decode_codes(codes.data(), 8, decoded.view(), -1, colors.resolve("srgb"), 1);
    for (int k = 0; k < 256; ++k) {
        EXPECT_FLOAT_EQ(img.at(k, 0, 0), float(ref::srgb_decode(k / 255.0))) << k;
        EXPECT_EQ(decoded.at(k, 0, 0), img.at(k, 0, 0)) << k;
    }
}

TEST(Color, OcioSrgbAgreesWithTheExactCurve)
{
    const ColorConfig colors;
    Image img(256, 1, 3);
    for (int k = 0; k < 256; ++k)
        for (int c = 0; c < 3; ++c)
            img.at(k, 0, c) = float(k) / 255.0f;
    colors.to_linear(img.view(), -1, colors.resolve("srgb_texture"), PixelType::Float, 1);
    for (int k = 0; k < 256; ++k)
        EXPECT_NEAR(img.at(k, 0, 1), ref::srgb_decode(k / 255.0), 2e-6) << k;
    colors.from_linear(img.view(), -1, colors.resolve("srgb_texture"), 1);
    for (int k = 0; k < 256; ++k)
        EXPECT_NEAR(img.at(k, 0, 2), k / 255.0, 2e-6) << k;
}

TEST(Color, OcioGammaAndMatrixSpaces)
{
    const ColorConfig colors;
    Image grey(1, 1, 2);  // grey + alpha: alpha must not be touched
    grey.at(0, 0, 0) = 0.5f;
    grey.at(0, 0, 1) = 0.5f;
    colors.to_linear(grey.view(), 1, colors.resolve("gamma22"), PixelType::Float, 1);
    EXPECT_NEAR(grey.at(0, 0, 0), std::pow(0.5, 2.2), 1e-6);
    EXPECT_EQ(grey.at(0, 0, 1), 0.5f);
    // ACEScg white stays white (rows of the matrix sum to one).
    Image white(1, 1, 3);
    for (int c = 0; c < 3; ++c)
        white.at(0, 0, c) = 1.0f;
    colors.to_linear(white.view(), -1, colors.resolve("ACEScg"), PixelType::Float, 1);
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(white.at(0, 0, c), 1.0, 1e-4);
}

TEST(Color, AlphaIsNeverEncodedAndPremultiplyIsLinear)
{
    const ColorConfig colors;
    Image img(1, 1, 4);
    img.at(0, 0, 0) = 1.0f;
    img.at(0, 0, 1) = 0.5f;
    img.at(0, 0, 2) = 0.0f;
    img.at(0, 0, 3) = 0.5f;
    premultiply(img.view(), 3, 1);
    EXPECT_FLOAT_EQ(img.at(0, 0, 0), 0.5f);
    EXPECT_FLOAT_EQ(img.at(0, 0, 1), 0.25f);
    uint8_t out[4];
    colors.encode(img.view(), 3, colors.resolve("srgb"), PixelType::UInt8, out, 1);
    EXPECT_EQ(out[0], 188);
    EXPECT_EQ(out[3], 128);  // alpha 0.5 quantised, not encoded (which would give 188)
}

TEST(Color, MissingConfigFileIsAnError)
{
    EXPECT_THROW(ColorConfig::from_file("/nonexistent/config.ocio"), Error);
}

TEST(Color, ColorRangeCountAndClamp)
{
    // RGBA + a depth channel: colour is R, G, B; alpha A; Z is neither.
    Image img(3, 1, 5);
    const float px[15] = {-0.5f, 0.2f, 2.0f, 1.5f, -9.0f,   // R < 0, alpha > 1: 2 values
                          0.1f, 0.2f, 0.3f, -0.1f, 0.0f,    // alpha < 0: 1
                          0.0f, 0.0f, 0.0f, 1.0f, -1.0f};   // in range (Z is not colour)
    std::copy(px, px + 15, img.data());
    EXPECT_EQ(count_outside_color_range(img.view(), 3, 2), 3u);
    EXPECT_EQ(img.at(0, 0, 0), -0.5f);  // counting does not change anything
    EXPECT_EQ(clamp_to_color_range(img.view(), 3, 2), 3u);
    EXPECT_EQ(img.at(0, 0, 0), 0.0f);
    EXPECT_EQ(img.at(0, 0, 3), 1.0f);
    EXPECT_EQ(img.at(1, 0, 3), 0.0f);
    EXPECT_EQ(img.at(0, 0, 4), -9.0f);
    EXPECT_EQ(count_outside_color_range(img.view(), 3, 2), 0u);
}

TEST(Color, ColorRangeOfColourOnlyRows)
{
    // 1-3 colour channels and no alpha go through one flat (vectorised) loop
    // per row: values below 0 counted and set to 0; -0, NaN, +-infinity and
    // tiny negatives as the per-pixel rule treats them.
    const float inf = std::numeric_limits<float>::infinity();
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const std::vector<float> pattern = {-0.0f, nan, -inf, inf, -1e-38f, 0.5f, -2.0f, 1.0f, 3.0f};
    for (int channels = 1; channels <= 3; ++channels) {
        Image img(37, 3, channels);
        uint64_t negative = 0;
        for (size_t i = 0; i < img.size(); ++i) {
            img.data()[i] = pattern[i % pattern.size()];
            negative += img.data()[i] < 0.0f;
        }
        const Image before = img;
        EXPECT_EQ(count_outside_color_range(img.view(), -1, 2), negative);
        EXPECT_EQ(std::memcmp(before.data(), img.data(), img.size() * sizeof(float)), 0);
        EXPECT_EQ(clamp_to_color_range(img.view(), -1, 2), negative);
        for (size_t i = 0; i < img.size(); ++i) {
            const float was = before.data()[i], now = img.data()[i];
            if (was < 0.0f)
                EXPECT_EQ(now, 0.0f) << i;
            else
                EXPECT_EQ(std::memcmp(&was, &now, sizeof was), 0) << i;  // NaN and -0 kept
        }
    }
}

TEST(Color, RowEncoderGivesTheExactCodes)
{
    // ColorConfig::encode's 8-bit sRGB rows (eight at a time with AVX2, the rest
    // one by one) against round(255 * encode(x)) in double, value by value: every
    // threshold and its neighbours, the specials (NaN and values <= 0 give 0,
    // values >= 1 give 255), a dense sweep; 1 to 4 channels, alpha rounded
    // linearly, not encoded.
    const auto exact = [](float x, bool linear) {
        if (!(x > 0.0f))
            return 0;
        if (x >= 1.0f)
            return 255;
        return int(std::floor(255.0 * (linear ? double(x) : ref::srgb_encode(double(x))) + 0.5));
    };
    std::vector<float> values = {0.0f, -0.0f, -1.0f, 1.0f, 2.0f, std::nextafter(1.0f, 0.0f),
                                 std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
                                 std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::denorm_min(),
                                 1e-30f, 65504.0f};
    for (int k = 0; k < 255; ++k) {
        const float t = float(ref::srgb_decode((k + 0.5) / 255.0));
        for (float x : {std::nextafter(t, 0.0f), t, std::nextafter(t, 2.0f)})
            values.push_back(x);
    }
    for (float x = 1e-7f; x < 1.5f; x *= 1.0003f)
        values.push_back(x);
    const ColorConfig colors;
    const ColorSpace srgb = colors.resolve("srgb");
    for (int channels = 1; channels <= 4; ++channels) {
        const int alpha = channels == 2 || channels == 4 ? channels - 1 : -1;
        const int64_t width = int64_t(values.size()) / channels;
        Image img(width, 1, channels);
        std::copy_n(values.begin(), img.size(), img.data());
        std::vector<uint8_t> out(img.size());
        colors.encode(img.view(), alpha, srgb, PixelType::UInt8, out.data(), 1);
        for (size_t i = 0; i < img.size(); ++i) {
            const bool is_alpha = alpha >= 0 && int(i % size_t(channels)) == alpha;
            ASSERT_EQ(int(out[i]), exact(img.data()[i], is_alpha)) << channels << " channels, value " << img.data()[i];
        }
    }
}

TEST(Color, NoEncoderBucketHoldsTwoThresholds)
{
    // The 8-bit encoder's buckets (a float's top 16 bits) are narrower than the
    // gaps between the decision thresholds, so one step from a bucket's code
    // is all it takes.
    std::vector<double> thresholds;
    for (int k = 0; k < 255; ++k)
        thresholds.push_back(ref::srgb_decode((k + 0.5) / 255.0));
    for (uint32_t b = 0; b < (0x3f800000u >> 16); ++b) {
        float lo, hi;
        const uint32_t lo_bits = b << 16, hi_bits = (b + 1) << 16;
        std::memcpy(&lo, &lo_bits, sizeof lo);
        std::memcpy(&hi, &hi_bits, sizeof hi);
        const auto first = std::lower_bound(thresholds.begin(), thresholds.end(), double(lo));
        const auto end = std::lower_bound(thresholds.begin(), thresholds.end(), double(hi));
        ASSERT_LE(end - first, 1) << "bucket " << b;
    }
}

TEST(Color, EightBitRowsDecodeEveryChannelThroughItsTable)
{
    // decode_codes on rows (eight codes at a time with AVX2, the rest one by
    // one): colour channels through the exact sRGB values, alpha as code / 255,
    // for 1-4 channels and widths that are not multiples of eight.
    const ColorConfig colors;
    const ColorSpace srgb = colors.resolve("srgb");
    for (int channels = 1; channels <= 4; ++channels)
        for (int64_t width : {1, 7, 8, 13, 301}) {
            const int alpha = channels == 2 || channels == 4 ? channels - 1 : -1;
            std::vector<uint8_t> codes(size_t(width * 3 * channels));
            for (size_t i = 0; i < codes.size(); ++i)
                codes[i] = uint8_t(i * 37 + i / 7);
            Image out(width, 3, channels);
            colors.decode_codes(codes.data(), 8, out.view(), alpha, srgb, 1);
            for (size_t i = 0; i < codes.size(); ++i) {
                const bool is_alpha = alpha >= 0 && int(i % size_t(channels)) == alpha;
                const float want = is_alpha ? float(codes[i]) / 255.0f : float(ref::srgb_decode(codes[i] / 255.0));
                ASSERT_EQ(out.data()[i], want) << channels << " channels, width " << width << ", value " << i;
            }
        }
}
