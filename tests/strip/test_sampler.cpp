// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/strip/sampler.h"

#include "mip/texture/pyramid.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace mip;

namespace {

std::vector<Image> pyramid_of(Image level0) { return build_pyramid(std::move(level0), testutil::pyramid_options(FilterKind::Box)); }

float sample1(const MipLevels& src, SampleMethod m, const SamplerOptions& o, const Footprint& fp)
{
    float v[4] = {};
    sample(src, m, o, fp, v);
    return v[0];
}

}  // namespace

TEST(Sampler, TableAndNames)
{
    for (const SampleMethodInfo& m : sample_method_table)
        EXPECT_EQ(parse_sample_method(m.name), m.method);
    EXPECT_EQ(sample_method_names(" "),
              "point bilinear nearest-mip trilinear aniso2 aniso4 aniso8 aniso16 ewa");
    EXPECT_EQ(parse_lod_formula("length"), LodFormula::Length);
    EXPECT_FALSE(parse_lod_formula("min"));
}

TEST(Sampler, LevelOfDetailFormulas)
{
    EXPECT_DOUBLE_EQ(level_of_detail(LodFormula::Max, 3, 4, 0, 0), 2.0);
    EXPECT_DOUBLE_EQ(level_of_detail(LodFormula::Length, 3, 4, 0, 0), std::log2(5.0));
    EXPECT_DOUBLE_EQ(level_of_detail(LodFormula::Max, 0.5, -8, 1, 2), 3.0);
    EXPECT_DOUBLE_EQ(level_of_detail(LodFormula::Length, 1, 1, 1, 1), 1.0);
}

TEST(Sampler, BilinearReproducesALinearRampExactly)
{
    const int w = 16, h = 8;
    Image ramp(w, h, 1);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            ramp.at(x, y, 0) = 0.125f * float(x) + 0.0625f * float(y);
    const std::vector<Image> levels{ramp};
    const MipLevels src(levels);
    SamplerOptions o;
    o.wrap_s = o.wrap_t = WrapMode::Clamp;
    for (double x = 0; x <= w - 1; x += 0.37)
        for (double y = 0; y <= h - 1; y += 0.29) {
            Footprint fp;
            fp.s = (x + 0.5) / w;
            fp.t = (y + 0.5) / h;
            EXPECT_NEAR(sample1(src, SampleMethod::Bilinear, o, fp), 0.125 * x + 0.0625 * y, 1e-6);
        }
}

TEST(Sampler, TrilinearAtAnIntegerLevelIsBilinearOnThatLevel)
{
    const std::vector<Image> levels = pyramid_of(testutil::random_image(64, 32, 1, 3));
    const MipLevels src(levels);
    SamplerOptions o;
    for (int k = 0; k < 6; ++k) {
        const std::vector<Image> only{levels[size_t(k)]};
        const MipLevels level(only);
        Footprint fp;
        fp.s = 0.3141;
        fp.t = 0.618;
        fp.dsdx = std::ldexp(1.0, k) / 64;  // 2^k texels of level 0 per pixel
        fp.dtdy = std::ldexp(1.0, k) / 32;
        EXPECT_EQ(sample1(src, SampleMethod::Trilinear, o, fp), sample1(level, SampleMethod::Bilinear, o, fp)) << k;
        EXPECT_EQ(sample1(src, SampleMethod::NearestMip, o, fp), sample1(level, SampleMethod::Point, o, fp)) << k;
    }
}

TEST(Sampler, IsotropicFootprintMakesAnisoEqualTrilinear)
{
    const std::vector<Image> levels = pyramid_of(testutil::random_image(64, 64, 2, 5));
    const MipLevels src(levels);
    SamplerOptions o;
    for (double d : {0.3, 1.0, 2.7, 9.0}) {
        Footprint fp;
        fp.s = 0.41;
        fp.t = 0.77;
        fp.dsdx = d / 64;
        fp.dtdy = d / 64;
        float a[2], b[2];
        sample(src, SampleMethod::Trilinear, o, fp, a);
        for (SampleMethod m : {SampleMethod::Aniso2, SampleMethod::Aniso16}) {
            sample(src, m, o, fp, b);
            EXPECT_FLOAT_EQ(a[0], b[0]) << d;
            EXPECT_FLOAT_EQ(a[1], b[1]) << d;
        }
    }
    // An anisotropic footprint takes several probes (more texels) and differs.
    Footprint thin;
    thin.s = 0.41;
    thin.t = 0.77;
    thin.dsdx = 8.0 / 64;
    thin.dtdy = 1.0 / 64;
    uint64_t tri = 0, an = 0;
    float a[2], b[2];
    sample(src, SampleMethod::Trilinear, o, thin, a, &tri);
    sample(src, SampleMethod::Aniso16, o, thin, b, &an);
    EXPECT_EQ(an, 8 * 4u);  // 8 probes at level log2(8/8) = 0 exactly: one bilinear (4 texels) each
    EXPECT_GT(an, tri);
}

TEST(Sampler, EwaOfAConstantIsThatConstant)
{
    Image flat(32, 16, 3);
    for (size_t i = 0; i < flat.size(); ++i)
        flat.data()[i] = 0.625f;
    const std::vector<Image> levels = pyramid_of(flat);
    const MipLevels src(levels);
    SamplerOptions o;
    for (auto [dsdx, dtdx, dsdy, dtdy] : std::vector<std::array<double, 4>>{
             {0, 0, 0, 0}, {0.01, 0, 0, 0.01}, {0.3, 0.1, -0.02, 0.004}, {1e-9, 0, 0, 5}, {50, 3, 2, 40}}) {
        Footprint fp{0.37, 0.81, dsdx, dtdx, dsdy, dtdy};
        float v[3];
        sample(src, SampleMethod::Ewa, o, fp, v);
        for (float c : v)
            EXPECT_NEAR(c, 0.625f, 1e-6f);
    }
}

TEST(Sampler, EveryMethodIsFiniteForAnyFootprint)
{
    const std::vector<Image> levels = pyramid_of(testutil::random_image(32, 32, 1, 7));
    const MipLevels src(levels);
    const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
    const std::vector<Footprint> nasty{
        {0.5, 0.5, 0, 0, 0, 0},           {0.5, 0.5, 1e30, 0, 0, 1e30},  {0.5, 0.5, inf, 0, 0, inf},
        {0.5, 0.5, nan, nan, nan, nan},   {nan, nan, 0.01, 0, 0, 0.01},  {0.5, 0.999999, 1e-3, 0, 0, 1e6},
        {-3.2, 7.9, 0.02, 0.01, 0, 0.02}, {0.5, 0.5, 1e-300, 0, 0, 1e300}};
    for (const SampleMethodInfo& m : sample_method_table)
        for (WrapMode w : {WrapMode::Black, WrapMode::Clamp, WrapMode::Periodic, WrapMode::Mirror})
            for (LodFormula lod : {LodFormula::Max, LodFormula::Length})
                for (const Footprint& fp : nasty) {
                    SamplerOptions o{w, w, lod};
                    float v = -1;
                    sample(src, m.method, o, fp, &v);
                    ASSERT_TRUE(std::isfinite(v)) << m.name;
                }
    // Supersampling's points, every pattern, the same footprints.
    std::vector<PixelPoint> points;
    for (const PatternSamples p : {PatternSamples{SamplePattern::Grid, 4}, PatternSamples{SamplePattern::Jitter, 9},
                                   PatternSamples{SamplePattern::Random, 5}})
        for (WrapMode w : {WrapMode::Black, WrapMode::Clamp, WrapMode::Periodic, WrapMode::Mirror})
            for (const Footprint& fp : nasty) {
                pattern_points(p, 7, 3, 4, points);
                float v = -1;
                sample_points(src, points, {w, w, LodFormula::Max}, fp, &v);
                ASSERT_TRUE(std::isfinite(v)) << p.name();
            }
}

TEST(Sampler, HugeFootprintsReadTheTopLevel)
{
    const std::vector<Image> levels = pyramid_of(testutil::random_image(16, 16, 1, 9));
    const MipLevels src(levels);
    SamplerOptions o;
    Footprint fp{0.5, 0.5, 100, 0, 0, 100};
    for (SampleMethod m : {SampleMethod::Trilinear, SampleMethod::NearestMip, SampleMethod::Aniso8, SampleMethod::Ewa})
        EXPECT_NEAR(sample1(src, m, o, fp), levels.back().at(0, 0, 0), 1e-6) << info(m).name;
}
