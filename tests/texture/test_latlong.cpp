// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// Lat-long environment maps (mkmip --envlatl): levels filtered on the sphere.
// The box filter's levels are checked against the exact solid-angle means of
// a function known in closed form, the other filters' taps across the poles
// against the function itself continued past them, OpenImageIO's
// TextureSystem::environment() against every level, and maketx's output of
// the same input against the same means (its pole error is printed).

#include "mip/core/error.h"
#include "mip/jobs/make_texture.h"
#include "mip/resample/axis_weights.h"
#include "mip/texture/latlong.h"
#include "mip/texture/pyramid.h"
#include "job_util.h"
#include "test_util.h"

#include <Imath/ImathVec.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/texture.h>
#include <OpenImageIO/ustring.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <vector>

using namespace mip;
using namespace jobtest;

namespace {

constexpr double pi = 3.14159265358979323846;

// Latitude of the top edge of row y (of h) and longitude of column x's left
// edge (of w), as OIIO's lat-long maps are read (t = 0 north).
double latitude(double y, int h) { return pi / 2 - pi * y / h; }
double longitude(double x, int w) { return 2 * pi * x / w; }

// f = 1 + 0.5 sin(lat) + 0.3 cos(lat) cos(lon) + 0.2 sin^2(lat)
//       + 0.25 sin(lat) cos(lat) sin(lon) + [lat > 62.3 degrees]:
// low-order spherical harmonics and a polar cap whose edge cuts rows.
constexpr double cap_latitude = 62.3 * pi / 180;

// The exact mean of f over latitudes [a, b] (a < b) and longitudes [p, q],
// weighted by solid angle (cos(lat) dlat dlon).
double exact_mean(double a, double b, double p, double q)
{
    const double s1 = std::sin(b) - std::sin(a);                                  // int cos
    const double s_sin = (std::sin(b) * std::sin(b) - std::sin(a) * std::sin(a)) / 2;  // int sin cos
    const double s_cos2 = (b - a) / 2 + (std::sin(2 * b) - std::sin(2 * a)) / 4;  // int cos^2
    const double s_sin2 = (std::pow(std::sin(b), 3) - std::pow(std::sin(a), 3)) / 3;  // int sin^2 cos
    const double s_sincos2 = -(std::pow(std::cos(b), 3) - std::pow(std::cos(a), 3)) / 3;  // int sin cos^2
    const double ca = std::max(a, cap_latitude), cb = std::max(b, cap_latitude);
    const double s_cap = std::sin(cb) - std::sin(ca);
    const double dl = q - p, c1 = std::sin(q) - std::sin(p), c2 = std::cos(p) - std::cos(q);
    const double integral = dl * s1 + 0.5 * dl * s_sin + 0.3 * c1 * s_cos2 + 0.2 * dl * s_sin2 +
                            0.25 * c2 * s_sincos2 + dl * s_cap;
    return integral / (dl * s1);
}

double exact_texel(int x, int y, int w, int h)
{
    return exact_mean(latitude(y + 1, h), latitude(y, h), longitude(x, w), longitude(x + 1, w));
}

// Level 0: every texel the exact mean of f over it, one float channel.
std::vector<float> exact_level(int w, int h)
{
    std::vector<float> px(size_t(w) * size_t(h));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            px[size_t(y * w + x)] = float(exact_texel(x, y, w, h));
    return px;
}

// The largest |level - exact mean| over every texel of every level, and the
// row of the level where it is.
struct WorstTexel {
    double error = 0;
    int level = -1, row = -1, rows = 0;
};
WorstTexel worst_texel(const std::vector<Level>& levels)
{
    WorstTexel worst;
    for (size_t l = 0; l < levels.size(); ++l) {
        const Level& level = levels[l];
        for (int y = 0; y < level.h; ++y)
            for (int x = 0; x < level.w; ++x) {
                const double e = std::abs(level.at(x, y, 0) - exact_texel(x, y, level.w, level.h));
                if (e > worst.error)
                    worst = {e, int(l), y, level.h};
            }
    }
    return worst;
}

bool have_maketx() { return std::system("command -v maketx >/dev/null 2>&1") == 0; }

}  // namespace

TEST(Latlong, RowSolidAnglesAreTheSpheresBands)
{
    // Rows of n add up to the sphere (4 pi over 2 pi of longitude, in units
    // of n / pi per texel width): 2 n / pi; a row near a pole is smaller than
    // one at the equator by cos(latitude).
    for (int64_t n : {1, 2, 7, 64, 4096}) {
        double sum = 0;
        for (int64_t r = 0; r < n; ++r)
            sum += latlong_rows_solid_angle(double(r), double(r + 1), n);
        EXPECT_NEAR(sum, 2.0 * double(n) / pi, 1e-9 * double(n)) << n;
    }
    const double pole = latlong_rows_solid_angle(0, 1, 4096), equator = latlong_rows_solid_angle(2047, 2048, 4096);
    EXPECT_NEAR(pole / equator, std::cos(latitude(0.5, 4096)), 1e-9);
}

TEST(Latlong, EveryFiltersTapsSumToOneAtEverySize)
{
    // Down to maps of one and two rows, where a wide filter's taps cross both
    // poles.
    for (FilterKind filter : {FilterKind::Box, FilterKind::Triangle, FilterKind::Gaussian, FilterKind::Mitchell,
                              FilterKind::CatmullRom, FilterKind::Lanczos3, FilterKind::Kaiser})
        for (int64_t n : {2, 3, 4, 5, 8, 33, 128}) {
            const int64_t m = next_level_size(n);
            for (int64_t i = 0; i < m; ++i) {
                double sum = 0;
                for (const KernelTap& t : latlong_row_taps(n, m, i, filter))
                    sum += t.weight;
                EXPECT_NEAR(sum, 1.0, 1e-12) << to_string(filter) << " " << n << " row " << i;
            }
        }
}

TEST(Latlong, BoxLevelsAreTheExactSolidAngleMeans)
{
    // Every texel of every level within 1e-5 of the exact mean of f over it,
    // in both containers; a 2:1 power-of-two map and one whose rows go 48, 24,
    // 12, 6, 3, 1.
    for (auto [w, h] : std::vector<std::pair<int, int>>{{256, 128}, {96, 48}}) {
        const std::string input = scratch("latlong_exact.exr");
        write_image(input, w, h, 1, exact_level(w, h), OIIO::TypeDesc::FLOAT);
        for (const char* name : {"latlong_exact_out.exr", "latlong_exact_out.tx"}) {
            MakeTextureOptions job;
            job.input = input;
            job.output = scratch(name);
            job.envlatl = true;
            job.data_type = PixelType::Float;
            make_texture(job);
            const std::vector<Level> levels = read_levels(job.output);
            ASSERT_EQ(levels.size(), level_sizes(w, h).size());
            const WorstTexel worst = worst_texel(levels);
            EXPECT_LT(worst.error, 1e-5) << name << " " << w << "x" << h << " level " << worst.level << " row "
                                         << worst.row;
            EXPECT_EQ(attribute(job.output, "textureformat"), "LatLong Environment") << name;
            EXPECT_EQ(attribute(job.output, "wrapmodes"), "periodic,clamp") << name;
        }
    }
}

TEST(Latlong, FlatFilteringMissesTheMeansAtThePoles)
{
    // The same levels filtered as a flat image are off by far more than the
    // tolerance near the poles: the test above can fail.
    const int w = 256, h = 128;
    Image level0(w, h, 1);
    const std::vector<float> px = exact_level(w, h);
    std::copy(px.begin(), px.end(), level0.data());
    PyramidOptions flat;
    flat.wrap_s = WrapMode::Periodic;
    const std::vector<Image> levels = build_pyramid(std::move(level0), flat);
    std::vector<Level> read;
    for (const Image& l : levels)
        read.push_back({int(l.width()), int(l.height()), 1, std::vector<float>(l.data(), l.data() + l.size())});
    EXPECT_GT(worst_texel(read).error, 1e-3);
}

TEST(Latlong, WideFiltersReadAcrossThePoles)
{
    // Level 1 of point samples of a smooth function (x = cos(lat) cos(lon),
    // odd across a pole, plus z^2) equals the filter applied to the function
    // itself continued past the poles: row t beyond a pole is the latitude
    // pi/2 - pi (t + 0.5)/h taken on round the sphere, its weight the filter's
    // times |sin| of its edges' latitudes' difference. Maps of 2 rows cross both poles.
    const auto g = [](double lat, double lon) {
        return std::cos(lat) * std::cos(lon) + 0.5 * std::sin(lat) * std::sin(lat);
    };
    for (FilterKind filter : {FilterKind::Lanczos3, FilterKind::Mitchell, FilterKind::Gaussian})
        for (int h : {2, 4, 16}) {
            const int w = 2 * h, m = h / 2, mw = w / 2;
            Image level0(w, h, 1);
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x)
                    level0.at(x, y, 0) = float(g(latitude(y + 0.5, h), longitude(x + 0.5, w)));
            PyramidOptions options;
            options.filter = filter;
            options.wrap_s = WrapMode::Periodic;
            options.latlong = true;
            const Image level1 = next_level(level0.view(), options);
            for (int i = 0; i < m; ++i) {
                // Unwrapped, unweighted taps of the filter (axis_weights.h), then solid angles.
                std::vector<KernelTap> rows = kernel_taps(h, m, i, filter);
                double total = 0;
                for (KernelTap& t : rows) {
                    t.weight *= std::abs(std::sin(latitude(double(t.index), h)) - std::sin(latitude(double(t.index + 1), h)));
                    total += t.weight;
                }
                for (int x = 0; x < mw; ++x) {
                    double value = 0;
                    for (const KernelTap& t : rows)
                        for (const KernelTap& u : kernel_taps(w, mw, x, filter))
                            value += t.weight / total * u.weight *
                                     g(latitude(double(t.index) + 0.5, h), longitude(double(u.index) + 0.5, w));
                    EXPECT_NEAR(level1.at(x, i, 0), value, 2e-6) << to_string(filter) << " h=" << h << " " << x << "," << i;
                }
            }
        }
}

TEST(Latlong, TextureSystemEnvironmentReadsEveryLevel)
{
    // environment() in the direction of a texel's centre, its footprint sized
    // to pick one level, closest: that texel, at every level, in both
    // containers (centre-sampled, the pole at t = 0 up: what the files say by
    // saying nothing).
    const int w = 64, h = 32;
    const std::string input = scratch("latlong_ts.exr");
    write_image(input, w, h, 1, exact_level(w, h), OIIO::TypeDesc::FLOAT);
    for (const char* name : {"latlong_ts.exr", "latlong_ts.tx"}) {
        MakeTextureOptions job;
        job.input = input;
        job.output = scratch(std::string("out_") + name);
        job.envlatl = true;
        job.data_type = PixelType::Float;
        make_texture(job);
        const std::vector<Level> levels = read_levels(job.output);
        OIIO::TextureSystem* ts = OIIO::TextureSystem::create(false);
        const OIIO::ustring file(job.output);
        OIIO::TextureOpt opt;
        opt.interpmode = OIIO::TextureOpt::InterpClosest;
        opt.mipmode = OIIO::TextureOpt::MipModeOneLevel;
        for (size_t l = 0; l < levels.size(); ++l) {
            const Level& level = levels[l];
            // OIIO picks the first level whose rows are finer than the
            // footprint's angle: a small angle between the derivatives,
            // widened by swidth and twidth to 1.5 of this level's rows.
            const double small = 1e-3;
            opt.swidth = opt.twidth = float(1.5 * pi / level.h / small);
            for (auto [x, y] : std::vector<std::pair<int, int>>{{0, 0}, {level.w - 1, level.h - 1}, {level.w / 3, level.h / 2}}) {
                const double s = (x + 0.5) / level.w, t = (y + 0.5) / level.h;
                const double lat = pi * (0.5 - t), lon = 2 * pi * (s - 0.5);
                // OIIO's default (its latlong_up "y"): +y up, s = 0.5 toward +z.
                const Imath::V3f r(float(-std::cos(lat) * std::sin(lon)), float(std::sin(lat)),
                                   float(std::cos(lat) * std::cos(lon)));
                // Two directions at `small` from r, perpendicular to it.
                Imath::V3f a = r.cross(Imath::V3f(0, 1, 0));
                if (a.length() < 1e-3f)
                    a = r.cross(Imath::V3f(1, 0, 0));
                a.normalize();
                const Imath::V3f b = r.cross(a).normalized();
                const float k = float(std::tan(small));
                float value = -1;
                ASSERT_TRUE(ts->environment(file, opt, r, a * k, b * k, 1, &value)) << ts->geterror();
                EXPECT_EQ(value, level.at(x, y, 0)) << name << " level " << l << " texel " << x << "," << y;
            }
        }
        OIIO::TextureSystem::destroy(ts);
    }
}

TEST(Latlong, MaketxsLevelsMissTheMeansAtThePoles)
{
    // The same inputs through maketx --envlatl --filter box (OpenImageIO
    // 2.4), against the same exact means. Its box weighs rows by the sine of
    // their centres' colatitude, exact for whole rows; but a level of an odd
    // number of rows takes the middle one's bilinear sample (48 rows: 6 -> 3
    // -> 1), and in OpenEXR it declares its samples on the border and makes
    // each level's pole rows their mean and its first and last columns
    // theirs. Printed for the man page.
    if (!have_maketx())
        GTEST_SKIP() << "maketx not installed";
    struct Case {
        int w, h;
        const char* ext;
    };
    for (const Case& c : {Case{256, 128, ".tx"}, Case{96, 48, ".tx"}, Case{256, 128, ".exr"}}) {
        const std::string input = scratch("latlong_maketx_in.exr"), ours = scratch(std::string("latlong_ours") + c.ext),
                          theirs = scratch(std::string("latlong_maketx") + c.ext);
        write_image(input, c.w, c.h, 1, exact_level(c.w, c.h), OIIO::TypeDesc::FLOAT);
        ASSERT_EQ(std::system(("maketx --envlatl -d float --filter box " + input + " -o " + theirs + " >/dev/null").c_str()), 0);
        MakeTextureOptions job;
        job.input = input;
        job.output = ours;
        job.envlatl = true;
        job.data_type = PixelType::Float;
        make_texture(job);
        const WorstTexel a = worst_texel(read_levels(ours)), b = worst_texel(read_levels(theirs));
        std::printf("lat-long %dx%d%s, box, every level: mkmip's largest error %.2g; maketx's %.3g (level %d, row %d of %d)\n",
                    c.w, c.h, c.ext, a.error, b.error, b.level, b.row, b.rows);
        EXPECT_LT(a.error, 1e-5);
        if (c.w == 256 && std::string(c.ext) == ".tx")
            EXPECT_LT(b.error, 1e-5);  // the case maketx gets right
        else
            EXPECT_GT(b.error, 1000 * a.error);
    }
}

TEST(Latlong, LightProbeIsMaketxsMapping)
{
    // A smooth probe (channels: u, v and a wave) made lat-long by mkmip and by
    // maketx --lightprobe: level 0 agrees to float rounding, both being
    // bilinear reads of the probe at the same points (maketx's TIFF: its
    // OpenEXR averages the pole rows and the seam's columns, above).
    if (!have_maketx())
        GTEST_SKIP() << "maketx not installed";
    const int n = 64;
    std::vector<float> probe(size_t(n * n * 3));
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            float* p = &probe[size_t((y * n + x) * 3)];
            const double u = (x + 0.5) / n, v = (y + 0.5) / n;
            p[0] = float(u), p[1] = float(v), p[2] = float(0.5 + 0.25 * std::sin(9 * u) * std::cos(7 * v));
        }
    const std::string input = scratch("probe.exr"), ours = scratch("probe_ours.exr"),
                      theirs = scratch("probe_maketx.tx");
    write_image(input, n, n, 3, probe, OIIO::TypeDesc::FLOAT);
    ASSERT_EQ(std::system(("maketx --lightprobe -d float " + input + " -o " + theirs + " >/dev/null").c_str()), 0);
    MakeTextureOptions job;
    job.input = input;
    job.output = ours;
    job.lightprobe = true;
    job.data_type = PixelType::Float;
    make_texture(job);
    const std::vector<Level> a = read_levels(ours), b = read_levels(theirs);
    ASSERT_FALSE(a.empty());
    ASSERT_FALSE(b.empty());
    ASSERT_EQ(a[0].w, n);
    ASSERT_EQ(a[0].h, n / 2);
    ASSERT_EQ(b[0].w, a[0].w);
    ASSERT_EQ(b[0].h, a[0].h);
    double worst = 0;
    for (size_t i = 0; i < a[0].px.size(); ++i)
        worst = std::max(worst, double(std::abs(a[0].px[i] - b[0].px[i])));
    EXPECT_LT(worst, 1e-4);
    EXPECT_EQ(attribute(ours, "textureformat"), "LatLong Environment");
}

TEST(Latlong, EnvironmentOptionsAreChecked)
{
    MakeTextureOptions job;
    job.input = "in.exr";
    job.output = scratch("never.exr");
    job.envlatl = true;
    job.wrap_s = WrapMode::Mirror;
    EXPECT_THROW(validate(job), UsageError);
    job.wrap_s = WrapMode::Periodic;
    job.wrap_t = WrapMode::Periodic;
    EXPECT_THROW(validate(job), UsageError);
    job.wrap_t = WrapMode::Clamp;
    EXPECT_NO_THROW(validate(job));
    job.normal_map = true;
    EXPECT_THROW(validate(job), UsageError);
    job.normal_map = false;
    job.lightprobe = true;
    job.bump_slopes = true;
    EXPECT_THROW(validate(job), UsageError);
}
