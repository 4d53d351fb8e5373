// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// texstrip's pieces: the exact checkerboard integral, the plane's geometry, line
// coverage, the tile cache, and the renders' ordering and determinism. The
// references here are closed forms, hand counts and brute-force integrals that
// share no code with what they check.

#include "mip/strip/checker.h"
#include "strip/checker_cells.h"
#include "mip/core/error.h"
#include "mip/color/color.h"
#include "mip/strip/line_coverage.h"
#include "mip/strip/plane_view.h"
#include "mip/texture/pyramid.h"
#include "mip/strip/sampler.h"
#include "mip/strip/strip.h"
#include "mip/strip/strip_report.h"
#include "mip/texture/texture_writer.h"
#include "mip/strip/tile_cache.h"
#include "test_util.h"
#include "texture_file_util.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>

using namespace mip;

namespace {

// The checkerboard itself: 1 where floor(U) + floor(V) is even.
double checker_at(double U, double V) { return (int64_t(std::floor(U)) + int64_t(std::floor(V))) % 2 == 0 ? 1.0 : 0.0; }

// Midpoint rule over an n x n grid of the trapezoid's (V, fraction across) space.
double brute_checker_mean(const CheckerTrapezoid& r, int n)
{
    double sum = 0, area = 0;
    for (int j = 0; j < n; ++j) {
        const double V = r.v0 + (j + 0.5) / n * (r.v1 - r.v0);
        const double ul = r.left_a + r.left_b * V, ur = r.right_a + r.right_b * V;
        for (int i = 0; i < n; ++i) {
            const double U = ul + (i + 0.5) / n * (ur - ul);
            sum += checker_at(U, V) * (ur - ul);
            area += ur - ul;
        }
    }
    return sum / area;
}

}  // namespace

TEST(Checker, TriangleWave)
{
    EXPECT_DOUBLE_EQ(checker_triangle(0), 0);
    EXPECT_DOUBLE_EQ(checker_triangle(0.25), 0.25);
    EXPECT_DOUBLE_EQ(checker_triangle(1), 1);
    EXPECT_DOUBLE_EQ(checker_triangle(1.75), 0.25);
    EXPECT_DOUBLE_EQ(checker_triangle(-0.5), 0.5);
    EXPECT_DOUBLE_EQ(checker_triangle(1e6 + 0.5), 0.5);
}

TEST(Checker, RectangleByHand)
{
    // U in [0.25, 1.5], V in [0.5, 1.25]: white (even) 0.375 + 0.125 of 0.9375.
    const CheckerTrapezoid r{0.5, 1.25, 0.25, 0, 1.5, 0};
    EXPECT_NEAR(checker_mean(r, 1, 0).mean, 0.5 / 0.9375, 1e-15);
    // Whole 2x2 blocks average to exactly one half; the colours are honoured.
    EXPECT_NEAR(checker_mean({-3, 5, -7, 0, 1, 0}, 1, 0).mean, 0.5, 1e-15);
    EXPECT_NEAR(checker_mean({0, 1, 0, 0, 1, 0}, 0.8, 0.2).mean, 0.8, 1e-15);
    EXPECT_NEAR(checker_mean({1, 2, 0, 0, 1, 0}, 0.8, 0.2).mean, 0.2, 1e-15);
}

TEST(Checker, SlantedTrapezoidsMatchBruteForce)
{
    const CheckerTrapezoid cases[] = {
        {0.3, 7.9, -2.2, 0.31, 1.7, 0.52},      // sides of different slopes
        {10.1, 11.05, 3.3, -0.9, 4.0, -0.4},     // steep, narrow
        {-5.5, 40.2, 0.5, 0.0, 0.5, 0.03},       // a sliver opening from a point
        {100.2, 180.7, -50.1, -0.57, -49.0, -0.56},
    };
    for (const CheckerTrapezoid& r : cases) {
        const double exact = checker_mean(r, 1, 0).mean;
        EXPECT_NEAR(exact, brute_checker_mean(r, 3000), 2e-3) << r.v0;
    }
}

TEST(Checker, ParallelogramsMatchBruteForce)
{
    const CheckerParallelogram cases[] = {
        {0.3, 0.7, 2.5, 0, 0, 1.5},        // an axis-aligned rectangle
        {5.2, -3.1, 3.0, 1.0, -0.5, 2.0},  // rotated and sheared
        {-10.4, 7.7, 0.2, 9.0, 4.0, 0.1},  // long and thin, tilted
        {1e5 + 0.25, -2e5, 1.0, 1.0, -1.0, 1.0},  // a diamond far out
    };
    for (const CheckerParallelogram& p : cases) {
        double sum = 0;
        const int n = 2000;
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const double a = (i + 0.5) / n - 0.5, b = (j + 0.5) / n - 0.5;
                sum += checker_at(p.cu + a * p.e1u + b * p.e2u, p.cv + a * p.e1v + b * p.e2v);
            }
        EXPECT_NEAR(checker_parallelogram_mean(p, 1, 0).mean, sum / (double(n) * n), 2e-3) << p.cu;
    }
    // The rectangle by hand: U in [-0.95, 1.55], V in [-0.05, 1.45]; its even
    // checks are [0, 1] x [0, 1], [-0.95, 0] x [-0.05, 0], [1, 1.55] x [-0.05, 0]
    // and [-0.95, 0] x [1, 1.45], [1, 1.55] x [1, 1.45]: 1 + 0.0475 + 0.0275 +
    // 0.4275 + 0.2475 = 1.75 of 3.75.
    EXPECT_NEAR(checker_parallelogram_mean(cases[0], 1, 0).mean, 1.75 / 3.75, 1e-14);
    // No area: the check at the centre.
    EXPECT_EQ(checker_parallelogram_mean({0.5, 1.5, 1, 1, 2, 2}, 1, 0).mean, 0.0);
    EXPECT_EQ(checker_parallelogram_mean({0.5, 0.5, 0, 0, 0, 0}, 1, 0).mean, 1.0);
}

namespace {

// The integral of sq(V) T(a + b V) over [v0, v1], cell by cell and kink by
// kink: T is linear between the V where a + b V is a whole number.
double brute_side(double a, double b, double v0, double v1)
{
    std::vector<double> cuts{v0, v1};
    for (double n = std::ceil(v0); n < v1; ++n)
        cuts.push_back(n);
    if (b != 0) {
        const double x0 = a + b * v0, x1 = a + b * v1;
        for (double k = std::ceil(std::min(x0, x1)); k < std::max(x0, x1); ++k)
            cuts.push_back((k - a) / b);
    }
    std::sort(cuts.begin(), cuts.end());
    double sum = 0;
    for (size_t i = 0; i + 1 < cuts.size(); ++i) {
        const double va = std::max(v0, cuts[i]), vb = std::min(v1, cuts[i + 1]);
        if (!(vb > va))
            continue;
        const double mid = 0.5 * (va + vb);
        const double sign = (int64_t(std::floor(mid)) % 2 == 0) ? 1.0 : -1.0;
        sum += sign * 0.5 * (checker_triangle(a + b * va) + checker_triangle(a + b * vb)) * (vb - va);
    }
    return sum;
}

}  // namespace

// Deep trapezoids go by the series: the mean stays within checker_tolerance of
// the cell-by-cell integral, for slopes of either sign, tiny and steep.
TEST(Checker, DeepTrapezoidsAgreeWithCellByCell)
{
    uint64_t seed = 12345;
    const auto uniform = [&](double lo, double hi) {
        seed = seed * 6364136223846793005ull + 1442695040888963407ull;
        return lo + (hi - lo) * double(seed >> 11) * 0x1.0p-53;
    };
    int cases = 0, series = 0;
    for (double depth : {400.0, 5000.0, 60000.0})
        for (double slope : {1e-4, 0.013, 0.3, -0.57, 2.7, -9.1})
            for (int k = 0; k < 3; ++k) {
                CheckerTrapezoid r;
                r.v0 = uniform(-2e4, 2e4);
                r.v1 = r.v0 + depth * uniform(0.9, 1.1);
                r.left_a = uniform(-500, 500);
                r.left_b = slope;
                r.right_a = r.left_a + uniform(0.3, 40);
                r.right_b = slope * uniform(1.0, 1.02) + uniform(0, 1e-3);
                const double w0 = (r.right_a + r.right_b * r.v0) - (r.left_a + r.left_b * r.v0);
                const double w1 = (r.right_a + r.right_b * r.v1) - (r.left_a + r.left_b * r.v1);
                if (!(w0 > 0 && w1 > 0))
                    continue;
                const double area = 0.5 * (w0 + w1) * (r.v1 - r.v0);
                const double brute = 0.5 + 0.5 *
                    (brute_side(r.right_a, r.right_b, r.v0, r.v1) - brute_side(r.left_a, r.left_b, r.v0, r.v1)) / area;
                const CheckerMean m = checker_mean(r, 1, 0);
                EXPECT_FALSE(m.capped);
                EXPECT_NEAR(m.mean, brute, checker_tolerance + 1e-12) << depth << " " << slope << " " << k;
                ++cases;
                // Whether the series took the left side's whole cells (as checker.cpp decides).
                const double cells = std::floor(r.v1) - std::ceil(r.v0);
                series += detail::alternating_cells_terms(r.left_b, cells, checker_tolerance * area) * 4 <
                          cells * (1 + std::abs(r.left_b));
            }
    EXPECT_GE(cases, 30);
    EXPECT_GE(series, 10);
}

// The cost does not grow with the depth: a trapezoid 2^40 cells deep (beyond
// the old cut at 2^22) is not capped, and its mean is the checkerboard's
// mean to within what its cut ends allow.
// One side's whole cells by the series against cell by cell.
TEST(Checker, SeriesMatchesCellByCell)
{
    int compared = 0;
    for (double b : {0.37, -1.3, 0.002, 5.5})
        for (double n0 : {0.0, 7.0, -12345.0, 1e7 + 1})
            for (double N : {1.0, 2.0, 37.0, 20000.0}) {
                const double a = 0.123 + 0.01 * N;
                double series = 0;
                if (!detail::alternating_cells(a, b, n0, N, 1e-9, 1 << 22, series)) {
                    // Only when the bound asks for more terms than allowed.
                    EXPECT_GT(detail::alternating_cells_terms(b, N, 1e-9), double(1 << 22));
                    continue;
                }
                // The brute force's own rounding: a + b V to an ulp at each cut.
                const double ulp = std::ldexp(1.0, std::ilogb(std::abs(a) + std::abs(b) * (std::abs(n0) + N)) - 52);
                EXPECT_NEAR(series, brute_side(a, b, n0, n0 + N), 1e-9 + 4 * N * (1 + std::abs(b)) * ulp)
                    << b << " " << n0 << " " << N;
                ++compared;
            }
    EXPECT_GE(compared, 56);
}

TEST(Checker, DepthBeyondTheCapGoesByTheSeries)
{
    const CheckerTrapezoid r{-3.25, std::ldexp(1.0, 40), 0.4, 0.31, 7.9, 0.33};
    const CheckerMean m = checker_mean(r, 1, 0);
    EXPECT_FALSE(m.capped);
    EXPECT_NEAR(m.mean, 0.5, 1e-6);
    EXPECT_TRUE(std::isfinite(m.mean));
}

// Far from the origin with gentle slopes, where a + b V keeps few digits below
// the point: a handful of crossings, so a handful of runs (a cap of 64 is not
// reached), and the mean as cell by cell.
TEST(Checker, FarGentleSidesMatchCellByCell)
{
    for (double b : {1e-3, -7e-4, 2.5e-5})
        for (double v0 : {5e6, -3.3e7, 1e9 + 0.5}) {
            const CheckerTrapezoid r{v0, v0 + 3000, 8e6 + 0.3, b, 8e6 + 50.7, b * 1.1};
            const CheckerMean m = checker_mean(r, 1, 0, 64);
            EXPECT_FALSE(m.capped) << b << " " << v0;
            const double w0 = (r.right_a + r.right_b * r.v0) - (r.left_a + r.left_b * r.v0);
            const double w1 = (r.right_a + r.right_b * r.v1) - (r.left_a + r.left_b * r.v1);
            const double area = 0.5 * (w0 + w1) * (r.v1 - r.v0);
            const double brute =
                0.5 + 0.5 * (brute_side(r.right_a, r.right_b, r.v0, r.v1) - brute_side(r.left_a, r.left_b, r.v0, r.v1)) /
                          area;
            EXPECT_NEAR(m.mean, brute, 1e-6) << b << " " << v0;
        }
}

TEST(Checker, DepthCapIsReported)
{
    const CheckerTrapezoid r{0, 100, 0, -0.5, 1, 0.5};
    EXPECT_FALSE(checker_mean(r, 1, 0).capped);
    EXPECT_TRUE(checker_mean(r, 1, 0, 10).capped);
}

TEST(PlaneView, HorizonAndDerivatives)
{
    PlaneCamera cam;
    const PlaneView view(cam);
    const double k = std::tan(30.0 * std::numbers::pi / 180) / 512;
    EXPECT_NEAR(view.horizon(), 96 - std::tan(3.0 * std::numbers::pi / 180) / k, 1e-9);
    double s, t;
    EXPECT_FALSE(view.texture_at(10, view.horizon() - 1e-6, s, t));
    EXPECT_TRUE(view.texture_at(10, view.horizon() + 1e-3, s, t));
    // The bottom edge of the band is t = 0; the centre column is s = 1/2.
    ASSERT_TRUE(view.texture_at(512, 192, s, t));
    EXPECT_NEAR(s, 0.5, 1e-12);
    EXPECT_NEAR(t, 0.0, 1e-12);
    // Analytic derivatives against central differences of the projection.
    for (int64_t py : {60, 100, 191})
        for (int64_t px : {0, 300, 1023}) {
            Footprint fp;
            ASSERT_TRUE(view.footprint(px, py, fp));
            const double x = double(px) + 0.5, y = double(py) + 0.5, h = 1e-4;
            double s0, t0, s1, t1;
            view.texture_at(x - h, y, s0, t0);
            view.texture_at(x + h, y, s1, t1);
            EXPECT_NEAR(fp.dsdx, (s1 - s0) / (2 * h), 1e-6 * std::abs(fp.dsdx) + 1e-12);
            EXPECT_NEAR(fp.dtdx, (t1 - t0) / (2 * h), 1e-9);
            view.texture_at(x, y - h, s0, t0);
            view.texture_at(x, y + h, s1, t1);
            EXPECT_NEAR(fp.dsdy, (s1 - s0) / (2 * h), 1e-6 * std::abs(fp.dsdy) + 1e-9);
            EXPECT_NEAR(fp.dtdy, (t1 - t0) / (2 * h), 1e-6 * std::abs(fp.dtdy));
        }
}

TEST(PlaneView, PixelTrapezoidHasThePixelCornersAsCorners)
{
    const PlaneView view(PlaneCamera{});
    for (int64_t py : {51, 120, 191})
        for (int64_t px : {0, 512, 1000}) {
            const PixelRegion r = view.region(px, py);
            ASSERT_TRUE(r.bounded);
            for (int corner = 0; corner < 4; ++corner) {
                const double x = double(px) + corner % 2, y = double(py) + corner / 2;
                double s, t;
                ASSERT_TRUE(view.texture_at(x, y, s, t));
                const bool far = corner / 2 == 0;
                EXPECT_NEAR(t, far ? r.st.v1 : r.st.v0, 1e-9 * std::max(1.0, t));
                const double edge = corner % 2 == 0 ? r.st.left_a + r.st.left_b * t : r.st.right_a + r.st.right_b * t;
                EXPECT_NEAR(s, edge, 1e-9 * std::max(1.0, std::abs(s)));
            }
        }
    // The row the horizon cuts is part sky, part plane.
    const int64_t cut = int64_t(std::floor(view.horizon()));
    const PixelRegion r = view.region(3, cut);
    EXPECT_FALSE(r.bounded);
    EXPECT_NEAR(r.below, double(cut + 1) - view.horizon(), 1e-12);
    EXPECT_EQ(view.region(3, 0).below, 0.0);
}

TEST(PlaneView, HorizonOutsideTheBandIsAUsageError)
{
    PlaneCamera cam;
    cam.pitch_deg = 7;  // beyond the 6.2 degrees the default band shows
    EXPECT_THROW(PlaneView{cam}, UsageError);
    cam.pitch_deg = -7;
    EXPECT_THROW(PlaneView{cam}, UsageError);
    cam.pitch_deg = 3;
    cam.height = 0;
    EXPECT_THROW(PlaneView{cam}, UsageError);
}

TEST(StripReference, ExactCheckerMatchesFineSupersamplingNearTheCamera)
{
    // Near the camera a pixel's footprint is nearly affine, so the texture-space
    // mean over its trapezoid and a dense screen-space average of the analytic
    // checkerboard agree to within the perspective's variation over the pixel.
    StripOptions o;
    o.methods = {"point"};
    o.camera.rows = 192;
    const StripResult r = render_strip(o, ColorConfig());
    const PlaneView view(o.camera);
    double worst = 0, mean_contrast = 0;
    int count = 0;
    for (int64_t py : {150, 170, 191})
        for (int64_t px : {0, 137, 300, 511, 777, 1023}) {
            const int n = 400;
            double sum = 0;
            for (int b = 0; b < n; ++b)
                for (int a = 0; a < n; ++a) {
                    double s, t;
                    view.texture_at(double(px) + (a + 0.5) / n, double(py) + (b + 0.5) / n, s, t);
                    sum += checker_at(8 * s, 8 * t);
                }
            const double exact = r.reference_band.pixels.at(px, py, 0);
            worst = std::max(worst, std::abs(sum / (n * n) - exact));
            mean_contrast += std::abs(exact - 0.5);
            ++count;
        }
    // Screen area per texture area goes as D^3 (plane_view.h), about 2 % across a
    // bottom-row pixel here; a check edge through a pixel turns that into up to
    // about half a percent of difference. A footprint off by a texel would be
    // tens of percent.
    EXPECT_LT(worst, 6e-3);
    EXPECT_GT(mean_contrast / count, 0.1);  // the pixels tested are not all flat grey
}

TEST(Lines, CoverageByHandAndByTotalArea)
{
    // An axis-aligned 1.5 x 0.5 bar from (0.25, 1.0) to (1.75, 1.0).
    const LineRect bar = line_rect({0.25, 1.0, 1.75, 1.0, 0.5});
    EXPECT_NEAR(rect_coverage(bar, 0, 0), 0.75 * 0.25, 1e-15);
    EXPECT_NEAR(rect_coverage(bar, 1, 1), 0.75 * 0.25, 1e-15);
    EXPECT_NEAR(rect_coverage(bar, 2, 0), 0.0, 1e-15);
    EXPECT_TRUE(rect_contains(bar, 1.0, 1.0));
    EXPECT_FALSE(rect_contains(bar, 1.0, 1.3));
    // A slanted line's coverage summed over all pixels is its area.
    const LineSegment slant{3.3, 2.1, 40.7, 17.9, 1.3};
    const LineRect rect = line_rect(slant);
    const PixelBox box = rect_bounds(rect, 0);
    double total = 0;
    for (int64_t y = box.y0; y < box.y1; ++y)
        for (int64_t x = box.x0; x < box.x1; ++x)
            total += rect_coverage(rect, x, y);
    EXPECT_NEAR(total, std::hypot(40.7 - 3.3, 17.9 - 2.1) * 1.3, 1e-9);
}

TEST(Lines, DiscStripCoverage)
{
    const double R = 1 / std::sqrt(std::numbers::pi);
    EXPECT_NEAR(disc_strip_coverage(0, 100), 1.0, 1e-15);
    EXPECT_NEAR(disc_strip_coverage(R + 0.5, 1.0), 0.0, 1e-9);
    // Half-plane: a strip from the centre outwards covers half the disc.
    EXPECT_NEAR(disc_strip_coverage(50, 100), 0.5, 1e-12);
    // A very thin strip through the centre covers about width x diameter.
    EXPECT_NEAR(disc_strip_coverage(0, 1e-6), 1e-6 * 2 * R, 1e-12);
    const GuptaSproullTable table(1.0);
    EXPECT_DOUBLE_EQ(table.lookup(0), disc_strip_coverage(0, 1.0));
    EXPECT_DOUBLE_EQ(table.lookup(0.26), disc_strip_coverage(4.0 / gupta_sproull_steps, 1.0));
    EXPECT_EQ(table.lookup(table.reach()), 0.0);
}

namespace {

// A 150 x 100 sRGB uint8 texture in 32 x 32 tiles; returns the levels written.
std::vector<Image> write_test_texture(const std::string& path)
{
    Image level0 = testutil::random_image(150, 100, 3, 7);
    PyramidOptions p;
    std::vector<Image> levels = build_pyramid(std::move(level0), p);
    const ColorConfig colors;
    TextureWriteOptions w;
    w.tile_width = w.tile_height = 32;
    w.colorspace = colors.resolve("srgb");
    w.wrap_s = WrapMode::Periodic;
    w.wrap_t = WrapMode::Mirror;
    testutil::write_texture(path, levels, colors, w);
    return levels;
}

}  // namespace

TEST(TileCache, TexelsAreTheFilesDecodedTexels)
{
    const std::string path = testutil::scratch("tile_cache.tx");
    const std::vector<Image> levels = write_test_texture(path);
    const ColorConfig colors;
    TileCache cache(path, colors, uint64_t(64) << 20);
    ASSERT_EQ(cache.levels(), int(levels.size()));
    EXPECT_EQ(cache.wrap_s(), WrapMode::Periodic);
    EXPECT_EQ(cache.wrap_t(), WrapMode::Mirror);
    // 8-bit sRGB storage: each texel is within half a code of what was written
    // (checked in the encoded domain, by the sRGB formula).
    for (int l = 0; l < cache.levels(); ++l) {
        ASSERT_EQ(cache.width(l), levels[size_t(l)].width());
        ASSERT_EQ(cache.height(l), levels[size_t(l)].height());
        for (int64_t y = 0; y < cache.height(l); ++y)
            for (int64_t x = 0; x < cache.width(l); ++x)
                for (int c = 0; c < 3; ++c) {
                    const double got = linear_to_srgb(cache.texel(l, x, y)[c]);
                    const double want = linear_to_srgb(std::clamp(levels[size_t(l)].at(x, y, c), 0.0f, 1.0f));
                    ASSERT_NEAR(got, want, 0.5 / 255 + 1e-6) << l << " " << x << " " << y;
                }
    }
    // Tiles: level 0 is 5 x 4 of 32 x 32, level 1 (75 x 50) 3 x 2, level 2
    // (37 x 25) 2 x 1, then 1 each for 18x12, 9x6, 4x3, 2x1, 1x1.
    EXPECT_EQ(cache.stats().tiles_in_file, 20u + 6 + 2 + 5);
    EXPECT_EQ(cache.stats().tiles_read, 20u + 6 + 2 + 5);
}

// A tiled file of one level is one level: for a plain tiled TIFF (as
// oiiotool --tile writes it) OpenImageIO 2.4 reports level 0 again for every
// level after it, and the cache once took levels until memory ran out.
TEST(TileCache, OneLevelFileIsOneLevel)
{
    const ColorConfig colors;
    const std::string plain = testutil::scratch("one_level_plain.tif");
    {
        OIIO::ImageSpec spec(37, 19, 3, OIIO::TypeDesc::FLOAT);
        spec.tile_width = spec.tile_height = 16;
        const std::vector<float> pixels(size_t(37 * 19 * 3), 0.25f);
        auto out = OIIO::ImageOutput::create(plain);
        ASSERT_TRUE(out && out->open(plain, spec) && out->write_image(OIIO::TypeDesc::FLOAT, pixels.data()));
        out->close();
    }
    const std::string made = testutil::scratch("one_level.tx");
    TextureWriteOptions w;
    w.tile_width = w.tile_height = 16;
    w.colorspace = colors.resolve("linear");
    w.data_type = PixelType::Half;
    testutil::write_texture(made, {testutil::random_image(37, 19, 3, 5)}, colors, w);
    for (const std::string& path : {plain, made}) {
        const TileCache cache(path, colors, uint64_t(1) << 20);
        EXPECT_EQ(cache.levels(), 1) << path;
        EXPECT_EQ(cache.width(0), 37);
        EXPECT_EQ(cache.height(0), 19);
        EXPECT_FLOAT_EQ(path == plain ? cache.texel(0, 36, 18)[2] : 0.25f, 0.25f);
    }
}

TEST(TileCache, ReadsOnlyWhatIsTouchedAndHonoursTheBound)
{
    const std::string path = testutil::scratch("tile_cache_bound.tx");
    write_test_texture(path);
    const ColorConfig colors;
    {
        TileCache cache(path, colors, uint64_t(64) << 20);
        cache.texel(0, 0, 0);
        cache.texel(0, 31, 31);  // the same tile
        EXPECT_EQ(cache.stats().tiles_read, 1u);
        cache.texel(0, 149, 99);  // the last, partial, tile
        cache.texel(2, 36, 24);
        EXPECT_EQ(cache.stats().tiles_read, 3u);
        EXPECT_GT(cache.stats().bytes_read, 0u);
        EXPECT_LT(cache.stats().bytes_read, std::filesystem::file_size(path));
    }
    {
        // Room for one decoded tile (32 x 32 x 3 floats): every new pass evicts.
        TileCache cache(path, colors, 32 * 32 * 3 * sizeof(float));
        cache.texel(0, 0, 0);
        cache.collect();
        cache.texel(0, 40, 0);
        cache.collect();  // evicts (0, 0), used longer ago
        cache.texel(0, 40, 0);
        EXPECT_EQ(cache.stats().tiles_read, 2u);
        cache.texel(0, 0, 0);  // read again
        EXPECT_EQ(cache.stats().tiles_read, 3u);
        EXPECT_EQ(cache.stats().evictions, 1u);
    }
}

TEST(TileCache, TrilinearViewReadsTheTilesOfItsLevels)
{
    const std::string path = testutil::scratch("tile_cache_view.tx");
    write_test_texture(path);
    const ColorConfig colors;
    TileCache cache(path, colors, uint64_t(64) << 20);
    // Footprints of exactly 4 level-0 texels (level 2, no blending) at level-2
    // texel centres of the top-left tile of level 2: only level 2 is read, and
    // bilinear's neighbours stay in the two tiles of that level (37 x 25 in 32 x 32).
    const SamplerOptions o{WrapMode::Clamp, WrapMode::Clamp, LodFormula::Max};
    float v[3];
    for (int y = 0; y < 25; ++y)
        for (int x = 0; x < 30; ++x) {
            Footprint fp;
            fp.s = (x + 0.5) / 37;
            fp.t = (y + 0.5) / 25;
            fp.dsdx = 4.0 / 150;
            fp.dtdy = 4.0 / 100;
            sample(cache, SampleMethod::Trilinear, o, fp, v);
        }
    EXPECT_EQ(cache.stats().tiles_read, 1u);
    std::vector<bool> seen;
    cache.mark_read(seen);
    EXPECT_EQ(seen.size(), 33u);
    EXPECT_TRUE(seen[20 + 6]);  // level 2's first tile
    EXPECT_EQ(std::count(seen.begin(), seen.end(), true), 1);
}

TEST(TileCache, NotATiledTextureIsAnError)
{
    const ColorConfig colors;
    EXPECT_THROW(TileCache(testutil::data_dir() + "/photo_512.png", colors, 1 << 20), Error);
    EXPECT_THROW(TileCache(testutil::scratch("missing.tx"), colors, 1 << 20), Error);
}

namespace {

const StripBand& band(const StripResult& r, const std::string& name)
{
    for (const StripBand& b : r.bands)
        if (b.name == name)
            return b;
    throw std::runtime_error("no band " + name);
}

}  // namespace

TEST(Strip, CheckerboardErrorFallsWithBetterFiltering)
{
    StripOptions o;
    o.camera.width = 512;
    o.camera.rows = 96;
    o.methods = {"point", "trilinear", "aniso2", "aniso16"};
    const StripResult r = render_strip(o, ColorConfig());
    EXPECT_GT(band(r, "point").rmse, band(r, "trilinear").rmse);
    EXPECT_GT(band(r, "trilinear").rmse, band(r, "aniso16").rmse);
    EXPECT_GT(band(r, "aniso2").rmse, band(r, "aniso16").rmse);
    EXPECT_EQ(r.capped_pixels, 0u);
    for (const StripBand& b : r.bands)
        for (size_t i = 0; i < b.pixels.size(); ++i)
            ASSERT_TRUE(std::isfinite(b.pixels.data()[i]));
}

TEST(Strip, LinesSupersamplingConverges)
{
    StripOptions o;
    o.scene = StripScene::Lines;
    o.camera.width = 512;
    o.camera.rows = 192;
    const StripResult r = render_strip(o, ColorConfig());
    EXPECT_EQ(r.reference, "area");
    EXPECT_GT(band(r, "point").rmse, band(r, "ss4").rmse);
    EXPECT_GT(band(r, "ss4").rmse, band(r, "ss16").rmse);
    EXPECT_GT(band(r, "ss16").rmse, band(r, "ss64").rmse);
    // The distance table beats one sample and is within the supersampled range.
    EXPECT_LT(band(r, "gupta-sproull").rmse, band(r, "point").rmse);
}

TEST(Strip, BandsAreIdenticalForAnyThreadCount)
{
    const std::string path = testutil::scratch("strip_threads.tx");
    write_test_texture(path);
    for (const std::string& texture : {std::string(), path}) {
        StripOptions o;
        o.texture = texture;
        o.camera.width = 200;
        o.camera.rows = 40;
        o.reference_spp = 16;
        o.methods = {"trilinear", "aniso8", "ewa", "ss4"};
        o.cache_bytes = 32 * 32 * 3 * 4 * 3;  // a few tiles: eviction happens
        o.threads = 1;
        const StripResult a = render_strip(o, ColorConfig());
        o.threads = 2;
        const StripResult b = render_strip(o, ColorConfig());
        for (size_t i = 0; i < a.bands.size(); ++i) {
            ASSERT_EQ(0, std::memcmp(a.bands[i].pixels.data(), b.bands[i].pixels.data(),
                                     a.bands[i].pixels.size() * sizeof(float)));
            EXPECT_EQ(a.bands[i].rmse, b.bands[i].rmse);
            if (a.bands[i].tiles) {
                EXPECT_EQ(a.bands[i].tiles->tiles_read, b.bands[i].tiles->tiles_read);
            }
        }
        ASSERT_EQ(0, std::memcmp(a.reference_band.pixels.data(), b.reference_band.pixels.data(),
                                 a.reference_band.pixels.size() * sizeof(float)));
    }
}

TEST(Strip, UnknownMethodsAreUsageErrors)
{
    StripOptions o;
    o.methods = {"trilinear", "bicubic"};
    EXPECT_THROW(render_strip(o, ColorConfig()), UsageError);
    o.scene = StripScene::Lines;
    o.methods = {"ewa"};
    EXPECT_THROW(render_strip(o, ColorConfig()), UsageError);
    o.methods = {};
    o.camera.width = 40;
    o.camera.rows = 20;
    EXPECT_THROW(render_strip(o, ColorConfig()), UsageError);
}

TEST(Strip, ParetoFront)
{
    StripResult r;
    const auto add = [&](const char* name, double ms, double rmse) {
        StripBand b;
        b.name = name;
        b.ms = ms;
        b.rmse = rmse;
        r.bands.push_back(std::move(b));
    };
    add("slow-bad", 10, 0.5);
    add("fast", 1, 0.3);
    add("mid", 5, 0.1);
    add("slow-good", 20, 0.01);
    add("dominated", 6, 0.2);
    const std::vector<size_t> front = pareto_front(r);
    ASSERT_EQ(front.size(), 3u);
    EXPECT_EQ(r.bands[front[0]].name, "fast");
    EXPECT_EQ(r.bands[front[1]].name, "mid");
    EXPECT_EQ(r.bands[front[2]].name, "slow-good");
}
