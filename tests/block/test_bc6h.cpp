// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// mipkit's BC6H (unsigned) codec: the encoder against bounds that follow
// from the format (a flat block, two colours on one line, the values BC6H_UF16
// cannot hold), and more effort never worse over an HDR photo. Its decoder is
// checked bit for bit against imagecodecs' on random blocks of every mode
// (python/tests/test_blocks.py).

#include "mip/block/bc.h"
#include "test_util.h"

#include <Imath/half.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

using namespace mip;

namespace {

uint16_t bits_of(float v) { return half(v).bits(); }

// The largest difference in half bits between texels and their decoded block.
int worst_bits(const uint16_t texels[48], int effort, uint16_t decoded[48])
{
    uint8_t block[16];
    encode_bc6h(texels, block, effort);
    decode_bc6h(block, decoded);
    int worst = 0;
    for (int i = 0; i < 48; ++i)
        worst = std::max(worst, std::abs(int(decoded[i]) - int(texels[i])));
    return worst;
}

}  // namespace

// A flat block: mode 14's 16-bit endpoint holds any value to within one step
// of a half's bits (its endpoint rounds to the nearest of 64/31 of a step).
TEST(BlockBc6h, FlatBlocksWithinAHalfStep)
{
    std::mt19937 rng(3);
    uint16_t texels[48], decoded[48];
    for (int n = 0; n < 2000; ++n) {
        uint16_t c[3];
        for (uint16_t& v : c)
            v = uint16_t(n < 3 ? (n == 0 ? 0 : n == 1 ? 0x7bff : 0x3c00) : rng() % 0x7c00);
        for (int t = 0; t < 16; ++t)
            std::copy_n(c, 3, texels + 3 * t);
        for (int effort : {0, 50})
            ASSERT_LE(worst_bits(texels, effort, decoded), 1) << "block " << n << " effort " << effort;
    }
}

// Two colours an exposure apart, split by partition 0 (any values): no worse
// than the one-region 10-bit mode, whose endpoints hold each colour to half
// of its step of 64 in 64/31 of half bits: 16 steps of a half's bits.
TEST(BlockBc6h, TwoColoursWithinTheTenBitStep)
{
    std::mt19937 rng(4);
    std::uniform_real_distribution<float> exposure(-8, 8);
    uint16_t texels[48], decoded[48];
    for (int n = 0; n < 500; ++n) {
        float a[3], b[3];
        for (int c = 0; c < 3; ++c) {
            a[c] = std::exp2(exposure(rng));
            b[c] = std::exp2(exposure(rng));
        }
        for (int t = 0; t < 16; ++t)
            for (int c = 0; c < 3; ++c)
                texels[3 * t + c] = bits_of(((0xcccc >> t) & 1) ? b[c] : a[c]);
        ASSERT_LE(worst_bits(texels, 50, decoded), 16) << "block " << n;
    }
}

// What BC6H_UF16 cannot hold goes in as its nearest: negatives and NaN as 0,
// infinity as the largest half (within the flat block's step).
TEST(BlockBc6h, NegativesNaNAndInfinity)
{
    const uint16_t values[4] = {bits_of(-1.0f), 0x7e00 /* NaN */, 0x7c00 /* +inf */, bits_of(-INFINITY)};
    const uint16_t expect[4] = {0, 0, 0x7bff, 0};
    uint16_t texels[48], decoded[48];
    for (int k = 0; k < 4; ++k) {
        std::fill_n(texels, 48, values[k]);
        uint8_t block[16];
        encode_bc6h(texels, block);
        decode_bc6h(block, decoded);
        for (int i = 0; i < 48; ++i)
            ASSERT_LE(std::abs(int(decoded[i]) - int(expect[k])), 1) << "value " << k;
    }
}

// A reserved mode (10011) decodes to zero.
TEST(BlockBc6h, ReservedModesDecodeToZero)
{
    for (int mode : {0x13, 0x17, 0x1b, 0x1f}) {
        uint8_t block[16];
        std::fill_n(block, 16, uint8_t(0xa5));
        block[0] = uint8_t((block[0] & ~31) | mode);
        uint16_t decoded[48];
        decode_bc6h(block, decoded);
        for (uint16_t v : decoded)
            ASSERT_EQ(v, 0) << mode;
    }
}

// Over the blocks of a photo made HDR (linear light under an exposure ramp
// of 2^-4 to 2^8), more effort is never worse in sum, and effort 50 is
// within 8 half steps RMS (0.8% of a value at the bottom of its exponent;
// ispc-texcomp's "slow" profile gives 8.4 on the whole image, bench/README.md).
TEST(BlockBc6h, MoreEffortIsNoWorseOverAnHdrPhoto)
{
    auto in = OIIO::ImageInput::open(testutil::data_dir() + "/photo_512.png");
    ASSERT_TRUE(in);
    std::vector<float> img(512 * 512 * 3);
    ASSERT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, img.data()));
    int64_t previous = INT64_MAX;
    double rms50 = 0;
    for (int effort : {0, 25, 50}) {
        int64_t total = 0;
        for (int by = 0; by < 512; by += 16)
            for (int bx = 0; bx < 512; bx += 16) {
                uint16_t texels[48], decoded[48];
                for (int t = 0; t < 16; ++t)
                    for (int c = 0; c < 3; ++c) {
                        const int x = bx + t % 4, y = by + t / 4;
                        const float s = img[size_t((y * 512 + x) * 3 + c)];
                        const float linear = s <= 0.04045f ? s / 12.92f : std::pow((s + 0.055f) / 1.055f, 2.4f);
                        texels[3 * t + c] = bits_of(linear * std::exp2(-4.0f + 12.0f * float(x) / 512));
                    }
                uint8_t block[16];
                encode_bc6h(texels, block, effort);
                decode_bc6h(block, decoded);
                for (int i = 0; i < 48; ++i)
                    total += (int64_t(decoded[i]) - texels[i]) * (int64_t(decoded[i]) - texels[i]);
            }
        EXPECT_LE(total, previous) << "effort " << effort;
        previous = total;
        rms50 = std::sqrt(double(total) / (32.0 * 32 * 48));
    }
    EXPECT_LT(rms50, 8.0) << rms50;
}
