// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// Supersampling patterns (ssN, jitterN, randomN), the convergence fit, and
// the names of OpenImageIO's methods.

#include "mip/color/color.h"
#include "mip/core/error.h"
#include "mip/strip/convergence.h"
#include "mip/strip/line_coverage.h"
#include "mip/strip/oiio_lookup.h"
#include "mip/strip/sample_pattern.h"
#include "mip/strip/strip.h"
#include "mip/strip/strip_report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <cstring>

using namespace mip;

TEST(SamplePattern, Names)
{
    EXPECT_EQ(parse_pattern("ss9")->count, 9);
    EXPECT_EQ(parse_pattern("SS4")->pattern, SamplePattern::Grid);
    EXPECT_EQ(parse_pattern("jitter256")->pattern, SamplePattern::Jitter);
    EXPECT_EQ(parse_pattern("random7")->count, 7);
    EXPECT_EQ(parse_pattern("ss1")->name(), "ss1");
    EXPECT_FALSE(parse_pattern("ss"));
    EXPECT_FALSE(parse_pattern("ssx"));
    EXPECT_FALSE(parse_pattern("bilinear"));
    EXPECT_THROW(parse_pattern("ss5"), UsageError);       // not a square
    EXPECT_THROW(parse_pattern("jitter8"), UsageError);   // not a square
    EXPECT_THROW(parse_pattern("random0"), UsageError);
    EXPECT_THROW(parse_pattern("random65537"), UsageError);
    EXPECT_THROW(parse_pattern("ss99999999999"), UsageError);
    EXPECT_EQ(parse_pattern("ss65536")->side(), 256);
}

TEST(SamplePattern, GridIsTheCellCentres)
{
    std::vector<PixelPoint> p;
    pattern_points({SamplePattern::Grid, 9}, 5, 3, 4, p);
    ASSERT_EQ(p.size(), 9u);
    for (int b = 0; b < 3; ++b)
        for (int a = 0; a < 3; ++a) {
            EXPECT_EQ(p[size_t(b * 3 + a)].x, (a + 0.5) / 3);
            EXPECT_EQ(p[size_t(b * 3 + a)].y, (b + 0.5) / 3);
        }
    pattern_points({SamplePattern::Grid, 1}, 5, 3, 4, p);
    EXPECT_EQ(p[0].x, 0.5);
    EXPECT_EQ(p[0].y, 0.5);
}

TEST(SamplePattern, JitterHasOnePointInEachCell)
{
    std::vector<PixelPoint> p;
    for (int64_t px = 0; px < 50; ++px) {
        pattern_points({SamplePattern::Jitter, 16}, 1, px, 7, p);
        for (int b = 0; b < 4; ++b)
            for (int a = 0; a < 4; ++a) {
                const PixelPoint q = p[size_t(b * 4 + a)];
                ASSERT_GE(q.x, a / 4.0);
                ASSERT_LT(q.x, (a + 1) / 4.0);
                ASSERT_GE(q.y, b / 4.0);
                ASSERT_LT(q.y, (b + 1) / 4.0);
            }
    }
}

TEST(SamplePattern, RandomIsUniformAndRepeats)
{
    std::vector<PixelPoint> p, again, other_seed, other_pixel;
    double sum = 0, sum2 = 0;
    int n = 0;
    for (int64_t py = 0; py < 40; ++py)
        for (int64_t px = 0; px < 40; ++px) {
            pattern_points({SamplePattern::Random, 25}, 1, px, py, p);
            for (const PixelPoint& q : p) {
                ASSERT_GE(q.x, 0.0);
                ASSERT_LT(q.x, 1.0);
                ASSERT_GE(q.y, 0.0);
                ASSERT_LT(q.y, 1.0);
                sum += q.x + q.y;
                sum2 += q.x * q.x + q.y * q.y;
                n += 2;
            }
        }
    // Uniform on [0, 1): mean 1/2, variance 1/12; 80,000 values put the
    // mean's standard error at 0.001.
    EXPECT_NEAR(sum / n, 0.5, 0.005);
    EXPECT_NEAR(sum2 / n - (sum / n) * (sum / n), 1.0 / 12, 0.003);
    // The same seed and pixel, the same points, in any order of calls.
    pattern_points({SamplePattern::Random, 25}, 9, 11, 12, p);
    pattern_points({SamplePattern::Random, 25}, 9, 12, 11, other_pixel);
    pattern_points({SamplePattern::Random, 25}, 10, 11, 12, other_seed);
    pattern_points({SamplePattern::Random, 25}, 9, 11, 12, again);
    for (size_t k = 0; k < p.size(); ++k) {
        EXPECT_EQ(p[k].x, again[k].x);
        EXPECT_EQ(p[k].y, again[k].y);
    }
    EXPECT_NE(p[0].x, other_seed[0].x);
    EXPECT_NE(p[0].x, other_pixel[0].x);
}

TEST(Convergence, LogLogSlopeOfAPowerLaw)
{
    const std::vector<double> n{1, 4, 9, 16, 64, 256};
    std::vector<double> e;
    for (double v : n)
        e.push_back(0.3 * std::pow(v, -0.75));
    EXPECT_NEAR(*log_log_slope(n, e), -0.75, 1e-12);
    // Pairs with a zero, negative or non-finite value are left out.
    std::vector<double> gaps = e;
    gaps[1] = 0;
    gaps[2] = NAN;
    gaps[3] = -1;
    EXPECT_NEAR(*log_log_slope(n, gaps), -0.75, 1e-12);
    EXPECT_FALSE(log_log_slope(std::vector<double>{4}, std::vector<double>{1}));
    EXPECT_FALSE(log_log_slope(std::vector<double>{4, 4}, std::vector<double>{1, 2}));
}

// The textbook case: edges aligned with the pixel grid, each pixel cut by one
// vertical or horizontal edge at a position spread evenly over the pixel.
// Coverage estimated by point tests (the lines scene's rect_contains) at each
// pattern's points, against the exact area (rect_coverage). A regular grid
// of k x k quantises the edge's position to 1/k: rms 1/(k sqrt 12), slope
// exactly -1/2. Random points: binomial, rms sqrt(u(1-u)/N), slope -1/2.
// Jittered: only the k cells the edge crosses vary, each by 1/N: rms
// sqrt(k/6)/N, slope -3/4.
TEST(Convergence, EdgesAlignedWithThePixelGridFallAsTheTextbookSays)
{
    constexpr int pixels = 4000;
    const double golden = (std::sqrt(5.0) - 1) / 2;
    std::vector<LineRect> rects;
    for (int k = 0; k < pixels; ++k) {
        const double u = std::fmod(0.5 + k * golden, 1.0);
        const int64_t px = k % 200, py = k / 200;
        // A wide axis-aligned rectangle whose one edge cuts pixel (px, py) at u.
        LineSegment edge = k % 2 ? LineSegment{double(px) + u - 5, double(py) - 5, double(px) + u - 5, double(py) + 6, 10}
                                 : LineSegment{double(px) - 5, double(py) + u - 5, double(px) + 6, double(py) + u - 5, 10};
        rects.push_back(line_rect(edge));
    }
    std::vector<PixelPoint> points;
    for (const SamplePatternInfo& pattern : sample_pattern_table) {
        std::vector<double> n, rms;
        for (int count : convergence_counts) {
            const PatternSamples p{pattern.pattern, count};
            double sum = 0;
            for (int k = 0; k < pixels; ++k) {
                const int64_t px = k % 200, py = k / 200;
                pattern_points(p, 1, px, py, points);
                int inside = 0;
                for (const PixelPoint& q : points)
                    inside += rect_contains(rects[size_t(k)], double(px) + q.x, double(py) + q.y);
                const double d = double(inside) / count - rect_coverage(rects[size_t(k)], px, py);
                sum += d * d;
            }
            n.push_back(count);
            rms.push_back(std::sqrt(sum / pixels));
        }
        const double slope = *log_log_slope(n, rms);
        const double want = pattern.pattern == SamplePattern::Jitter ? -0.75 : -0.5;
        // Stated tolerance: 0.05 (the grid's is exact up to the spread of
        // positions; the random patterns' error estimates carry about 1%).
        EXPECT_NEAR(slope, want, 0.05) << pattern.name;
        if (pattern.pattern == SamplePattern::Grid)
            EXPECT_NEAR(rms[0], 1 / std::sqrt(12.0), 0.01);
        else
            EXPECT_NEAR(rms[0], 1 / std::sqrt(6.0), 0.02) << pattern.name;  // one random point: E u(1-u) = 1/6
    }
}

namespace {

StripOptions quick(StripScene scene)
{
    StripOptions o;
    o.scene = scene;
    o.camera.width = 160;
    o.camera.rows = 40;
    o.timing.budget_seconds = 0;
    o.timing.min_runs = 1;
    o.convergence = true;
    return o;
}

}  // namespace

TEST(Convergence, EveryPatternAtEveryCountOnBothScenes)
{
    for (StripScene scene : {StripScene::Lines, StripScene::Plane}) {
        StripOptions o = quick(scene);
        if (scene == StripScene::Lines)
            o.camera.width = 240;  // the lines scene needs 80x30 at least
        const StripResult r = render_strip(o, ColorConfig());
        ASSERT_EQ(r.bands.size(), convergence_methods().size());
        ASSERT_EQ(r.convergence.size(), sample_pattern_table.size());
        for (size_t i = 0; i < r.convergence.size(); ++i) {
            const ConvergenceSeries& c = r.convergence[i];
            EXPECT_EQ(c.pattern, sample_pattern_table[i].name);
            ASSERT_EQ(c.points.size(), convergence_counts.size());
            for (size_t k = 0; k < c.points.size(); ++k) {
                EXPECT_EQ(c.points[k].samples, convergence_counts[k]);
                EXPECT_TRUE(std::isfinite(c.points[k].rmse) && c.points[k].rmse > 0) << c.points[k].method;
            }
            ASSERT_TRUE(c.slope);
            // Error falls with samples on both scenes, for every pattern.
            EXPECT_LT(*c.slope, -0.3) << c.pattern;
            EXPECT_LT(c.points.back().rmse, c.points.front().rmse);
        }
        // The chart: a second panel with a line per pattern.
        const std::string svg = strip_plot_svg(r);
        EXPECT_NE(svg.find("vs samples per pixel"), std::string::npos);
        EXPECT_NE(svg.find("jitterN: slope"), std::string::npos);
    }
}

TEST(Convergence, SameBandsForAnyThreadCountAndSeedMatters)
{
    StripOptions o = quick(StripScene::Lines);
    o.camera.width = 240;
    o.convergence = false;
    o.methods = {"jitter16", "random9"};
    o.threads = 1;
    const StripResult one = render_strip(o, ColorConfig());
    o.threads = 3;
    const StripResult three = render_strip(o, ColorConfig());
    o.seed = 2;
    const StripResult reseeded = render_strip(o, ColorConfig());
    for (size_t b = 0; b < one.bands.size(); ++b) {
        const Image& a = one.bands[b].pixels;
        EXPECT_EQ(std::memcmp(a.data(), three.bands[b].pixels.data(), size_t(a.width() * a.height() * 3) * 4), 0);
        EXPECT_NE(std::memcmp(a.data(), reseeded.bands[b].pixels.data(), size_t(a.width() * a.height() * 3) * 4), 0);
    }
}

TEST(OiioLookup, Names)
{
    EXPECT_FALSE(parse_oiio_lookup("trilinear"));
    const OiioLookup tri = *parse_oiio_lookup("oiio-trilinear");
    EXPECT_EQ(tri.mip, OiioMip::Trilinear);
    EXPECT_EQ(tri.interp, OiioInterp::Bilinear);
    const OiioLookup a8 = *parse_oiio_lookup("OIIO-aniso8");
    EXPECT_EQ(a8.mip, OiioMip::Aniso);
    EXPECT_EQ(a8.anisotropy, 8);
    EXPECT_EQ(a8.full_name(), "oiio-aniso8-bilinear");
    const OiioLookup cubic = *parse_oiio_lookup("oiio-onelevel-bicubic");
    EXPECT_EQ(cubic.mip, OiioMip::OneLevel);
    EXPECT_EQ(cubic.interp, OiioInterp::Bicubic);
    const OiioLookup d = *parse_oiio_lookup("oiio-default");
    EXPECT_EQ(d.mip, OiioMip::Default);
    EXPECT_EQ(d.interp, OiioInterp::SmartBicubic);
    EXPECT_EQ(d.anisotropy, 32);
    EXPECT_EQ(parse_oiio_lookup("oiio-default-smartbicubic")->full_name(), "oiio-default-smartbicubic");
    EXPECT_THROW(parse_oiio_lookup("oiio-fast"), UsageError);
    EXPECT_THROW(parse_oiio_lookup("oiio-trilinear-sharp"), UsageError);
    EXPECT_THROW(parse_oiio_lookup("oiio-nomip"), UsageError);  // needs its interpolation
    EXPECT_THROW(parse_oiio_lookup("oiio-aniso0"), UsageError);
}

TEST(OiioLookup, NeedsATextureFile)
{
    StripOptions o;
    o.camera.width = 64;
    o.camera.rows = 16;
    o.methods = {"trilinear", "oiio-trilinear"};
    EXPECT_THROW(render_strip(o, ColorConfig()), UsageError);
}
