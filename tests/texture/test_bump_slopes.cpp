// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// Bump slopes (maketx --bumpslopes): the Sobel slopes of an analytic height
// field against their exact discrete values and the true derivatives, slopes
// from normals, and a texture whose coarse levels hold the exact means of the
// slopes and their squares (so their variance), read back by name.

#include "mip/core/error.h"
#include "mip/jobs/make_texture.h"
#include "mip/texture/bump_slopes.h"
#include "job_util.h"
#include "test_util.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace mip;
using namespace jobtest;

namespace {

constexpr double pi = 3.14159265358979323846;

// h = sum of A sin(a x + b y + phi) over the waves, x and y in texels.
struct Wave {
    double amplitude, a, b, phase;
};

const std::vector<Wave>& waves(int w, int h)
{
    static const std::vector<Wave> list{{0.3, 2 * pi * 3 / w, 0, 0.4},
                                        {0.2, 0, 2 * pi * 2 / h, 1.1},
                                        {0.1, 2 * pi * 1 / w, 2 * pi * 1 / h, -0.7}};
    return list;
}

Image height_field(int w, int h)
{
    Image img(w, h, 1);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            double v = 0;
            for (const Wave& k : waves(w, h))
                v += k.amplitude * std::sin(k.a * x + k.b * y + k.phase);
            img.view().pixel(x, y)[0] = float(v);
        }
    return img;
}

}  // namespace

TEST(BumpSlopes, SobelSlopesOfSinesAreExactAndNearTheDerivatives)
{
    const int w = 64, h = 32;
    const Image height = height_field(w, h);
    BumpSlopeOptions o;
    o.wrap_s = o.wrap_t = WrapMode::Periodic;  // the waves repeat: no edge
    o.threads = 3;
    const Image slopes = bump_slopes(height.view(), o);
    ASSERT_EQ(slopes.channels(), 6);
    double worst_exact = 0, worst_true = 0, bound = 0;
    for (const Wave& k : waves(w, h))  // the documented bound, per wave
        bound += k.amplitude * (std::abs(k.a) * (k.a * k.a / 6 + k.b * k.b / 4) +
                                std::abs(k.b) * (k.b * k.b / 6 + k.a * k.a / 4));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            double ds = 0, dt = 0, true_ds = 0, true_dt = 0;
            for (const Wave& k : waves(w, h)) {
                const double c = k.amplitude * std::cos(k.a * x + k.b * y + k.phase);
                ds += c * std::sin(k.a) * (1 + std::cos(k.b)) / 2;  // Sobel of a sine, exactly
                dt += c * std::sin(k.b) * (1 + std::cos(k.a)) / 2;
                true_ds += c * k.a;
                true_dt += c * k.b;
            }
            const float* p = slopes.view().pixel(x, y);
            EXPECT_FLOAT_EQ(p[0], height.view().pixel(x, y)[0]);
            worst_exact = std::max({worst_exact, std::abs(p[1] - ds), std::abs(p[2] - dt)});
            worst_true = std::max({worst_true, std::abs(p[1] - true_ds), std::abs(p[2] - true_dt)});
            EXPECT_NEAR(p[3], p[1] * double(p[1]), 1e-7);
            EXPECT_NEAR(p[4], p[2] * double(p[2]), 1e-7);
            EXPECT_NEAR(p[5], p[1] * double(p[2]), 1e-7);
        }
    EXPECT_LT(worst_exact, 1e-6);
    EXPECT_LT(worst_true, bound);
    EXPECT_GT(worst_true, 0.1 * bound);  // the bound is near, not loose
    // Per unit of s and t over a scale: the same slopes times width / S.
    o.uv_scale = 16;
    const Image scaled = bump_slopes(height.view(), o);
    EXPECT_NEAR(scaled.view().pixel(5, 7)[1], slopes.view().pixel(5, 7)[1] * w / 16.0, 1e-5);
    EXPECT_NEAR(scaled.view().pixel(5, 7)[2], slopes.view().pixel(5, 7)[2] * h / 16.0, 1e-5);
}

TEST(BumpSlopes, NormalsGiveTheirSlopes)
{
    // n = (-p, -q, 1) / |.| is the normal of a surface of slopes (p, q).
    Image normals(2, 1, 3), codes(2, 1, 3);
    const double p[2] = {0.5, -0.25}, q[2] = {0.125, 0.75};
    for (int x = 0; x < 2; ++x) {
        const double len = std::sqrt(p[x] * p[x] + q[x] * q[x] + 1);
        const double n[3] = {-p[x] / len, -q[x] / len, 1 / len};
        for (int c = 0; c < 3; ++c) {
            normals.view().pixel(x, 0)[c] = float(n[c]);
            codes.view().pixel(x, 0)[c] = float((n[c] + 1) / 2);
        }
    }
    EXPECT_EQ(resolve_bump_format(normals.view(), -1, BumpFormat::Auto), BumpFormat::Normal);
    BumpSlopeOptions o;
    o.format = BumpFormat::Normal;
    for (bool encoded : {false, true}) {
        o.normals_encoded = encoded;
        const Image s = bump_slopes((encoded ? codes : normals).view(), o);
        for (int x = 0; x < 2; ++x) {
            EXPECT_EQ(s.view().pixel(x, 0)[0], -1.0f);
            EXPECT_NEAR(s.view().pixel(x, 0)[1], p[x], 1e-6);
            EXPECT_NEAR(s.view().pixel(x, 0)[2], q[x], 1e-6);
        }
    }
    Image grey(1, 1, 3);
    EXPECT_EQ(resolve_bump_format(grey.view(), -1, BumpFormat::Auto), BumpFormat::Height);
    EXPECT_EQ(*parse_bump_format("Normal"), BumpFormat::Normal);
    EXPECT_FALSE(parse_bump_format("slope"));
}

// The texture: six float channels OpenImageIO names as maketx's; each coarse
// level's texel the mean of level 0's slopes and products over its block
// (box filter, power-of-two sizes), so b3 - b1^2 is their variance there.
TEST(BumpSlopes, TextureLevelsHoldTheMeansOfSlopesAndTheirSquares)
{
    const int w = 64, h = 32;
    const Image height = height_field(w, h);
    std::vector<float> px(height.data(), height.data() + height.size());
    write_image(scratch("bump_height.exr"), w, h, 1, px, OIIO::TypeDesc::FLOAT);
    MakeTextureOptions job;
    job.input = scratch("bump_height.exr");
    job.output = scratch("bump.exr");
    job.bump_slopes = true;
    job.wrap_s = job.wrap_t = WrapMode::Periodic;
    make_texture(job);
    auto in = OIIO::ImageInput::open(job.output);
    ASSERT_TRUE(in);
    EXPECT_EQ(in->spec().format, OIIO::TypeDesc::FLOAT);
    ASSERT_EQ(in->spec().nchannels, 6);
    for (int c = 0; c < 6; ++c)
        EXPECT_EQ(in->spec().channelnames[size_t(c)], bump_slope_channels[size_t(c)]);
    const std::vector<Level> levels = read_levels(job.output);
    ASSERT_EQ(levels.size(), 7u);
    BumpSlopeOptions o;
    o.wrap_s = o.wrap_t = WrapMode::Periodic;
    const Image slopes = bump_slopes(height.view(), o);
    double worst = 0, lowest_variance = 0;
    for (size_t l = 0; l < levels.size(); ++l) {
        const Level& level = levels[l];
        const int block = 1 << l;
        for (int y = 0; y < level.h; ++y)
            for (int x = 0; x < level.w; ++x) {
                for (int c = 0; c < 6; ++c) {
                    double mean = 0;
                    for (int j = 0; j < block && y * block + j < h; ++j)
                        for (int i = 0; i < block && x * block + i < w; ++i)
                            mean += slopes.view().pixel(x * block + i, y * block + j)[c];
                    mean /= double(std::min(block, w)) * std::min(block, h);
                    worst = std::max(worst, std::abs(level.at(x, y, c) - mean));
                }
                lowest_variance = std::min({lowest_variance, level.at(x, y, 3) - double(level.at(x, y, 1)) * level.at(x, y, 1),
                                            level.at(x, y, 4) - double(level.at(x, y, 2)) * level.at(x, y, 2)});
            }
    }
    EXPECT_LT(worst, 1e-6);
    EXPECT_GT(lowest_variance, -1e-6);
    // The top level's b3 - b1^2 is the variance of every slope: positive here.
    const Level& top = levels.back();
    EXPECT_GT(top.at(0, 0, 3) - double(top.at(0, 0, 1)) * top.at(0, 0, 1), 1e-4);
}

TEST(BumpSlopes, OptionsThatCannotGoWithItAreUsageErrors)
{
    MakeTextureOptions job;
    job.input = "in.exr";
    job.output = scratch("x.exr");
    job.bump_slopes = true;
    job.data_type = PixelType::UInt8;
    EXPECT_THROW(validate(job), UsageError);
    job.data_type = PixelType::Half;
    EXPECT_NO_THROW(validate(job));
    job.normal_map = true;
    EXPECT_THROW(validate(job), UsageError);
    job.normal_map = false;
    job.colorspace = "srgb";
    EXPECT_THROW(validate(job), UsageError);
}
