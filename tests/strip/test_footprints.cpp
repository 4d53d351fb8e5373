// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// Footprint scenes: the file format, the reference's sample grid, a scene that
// is not a plane (a sphere through a pinhole), the plane's own footprints fed
// back, and the sampler's reduction of coordinates by whole periods.

#include "mip/color/color.h"
#include "mip/core/error.h"
#include "mip/io/image_io.h"
#include "mip/strip/footprints.h"
#include "mip/strip/plane_view.h"
#include "mip/strip/sampler.h"
#include "mip/strip/strip.h"
#include "mip/texture/pyramid.h"
#include "mip/texture/texture_writer.h"
#include "test_util.h"
#include "texture_file_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

using namespace mip;

namespace {

// A unit sphere 3 units in front of a pinhole camera (60 degrees across),
// latitude-longitude mapped; derivatives by central differences of the
// neighbouring half-pixel rays, s unwrapped across its seam.
FootprintMap sphere_footprints(int64_t width, int64_t rows)
{
    const double k = std::tan(std::numbers::pi / 6) / (double(width) / 2);
    const auto st_at = [&](double x, double y, double& s, double& t) {
        const double dx = (x - double(width) / 2) * k, dy = (double(rows) / 2 - y) * k, dz = -1;
        const double n = std::sqrt(dx * dx + dy * dy + dz * dz);
        const double d[3] = {dx / n, dy / n, dz / n};
        // |o + u d - c|^2 = 1 with o = 0, c = (0, 0, -3).
        const double b = -3 * d[2];  // d . c
        const double disc = b * b - (9 - 1);
        if (disc < 0)
            return false;
        const double u = b - std::sqrt(disc);
        const double p[3] = {u * d[0], u * d[1], u * d[2] + 3};
        s = std::atan2(p[0], p[2]) / (2 * std::numbers::pi) + 0.5;
        t = std::acos(std::clamp(p[1], -1.0, 1.0)) / std::numbers::pi;
        return true;
    };
    FootprintMap map(width, rows);
    for (int64_t py = 0; py < rows; ++py)
        for (int64_t px = 0; px < width; ++px) {
            const double x = double(px) + 0.5, y = double(py) + 0.5;
            Footprint fp;
            double s[4], t[4];
            if (!st_at(x, y, fp.s, fp.t) || !st_at(x - 0.5, y, s[0], t[0]) || !st_at(x + 0.5, y, s[1], t[1]) ||
                !st_at(x, y - 0.5, s[2], t[2]) || !st_at(x, y + 0.5, s[3], t[3]))
                continue;  // background (the rim too)
            const auto unwrap = [](double d) { return d - std::round(d); };
            fp.dsdx = unwrap(s[1] - s[0]);
            fp.dtdx = t[1] - t[0];
            fp.dsdy = unwrap(s[3] - s[2]);
            fp.dtdy = t[3] - t[2];
            map.set(px, py, fp);
        }
    return map;
}

void write_constant_texture(const std::string& path, float value)
{
    Image level0(96, 64, 3);
    for (int64_t y = 0; y < level0.height(); ++y)
        std::fill_n(level0.row(y), level0.width() * 3, value);
    const std::vector<Image> levels = build_pyramid(std::move(level0), PyramidOptions{});
    const ColorConfig colors;
    TextureWriteOptions w;
    w.data_type = PixelType::Float;
    w.tile_width = w.tile_height = 32;
    w.colorspace = colors.resolve("linear");
    w.wrap_s = WrapMode::Periodic;
    w.wrap_t = WrapMode::Clamp;
    testutil::write_texture(path, levels, colors, w);
}

int64_t count_footprints(const FootprintMap& map)
{
    int64_t n = 0;
    for (int64_t y = 0; y < map.rows(); ++y)
        for (int64_t x = 0; x < map.width(); ++x) {
            Footprint fp;
            n += map.footprint(x, y, fp);
        }
    return n;
}

}  // namespace

TEST(Footprints, FileRoundTripsAndBackgroundStays)
{
    FootprintMap map(5, 3);
    map.set(0, 0, {0.25, 0.75, 1.0 / 256, 0, -3.5e-3, 2.0 / 256});
    map.set(4, 2, {1e6 + 0.5, -7.25, 1e-30, 1e30, INFINITY, -0.0});
    const std::string path = testutil::scratch("footprints_round_trip.exr");
    write_footprints(path, map);
    const FootprintMap back = read_footprints(path);
    ASSERT_EQ(back.width(), 5);
    ASSERT_EQ(back.rows(), 3);
    for (int64_t y = 0; y < 3; ++y)
        for (int64_t x = 0; x < 5; ++x) {
            Footprint a, b;
            const bool has = map.footprint(x, y, a);
            ASSERT_EQ(has, back.footprint(x, y, b)) << x << " " << y;
            if (!has)
                continue;
            // float storage: each value exactly as float, infinities kept
            EXPECT_EQ(float(a.s), float(b.s));
            EXPECT_EQ(float(a.t), float(b.t));
            EXPECT_EQ(float(a.dsdx), float(b.dsdx));
            EXPECT_EQ(float(a.dtdx), float(b.dtdx));
            EXPECT_EQ(float(a.dsdy), float(b.dsdy));
            EXPECT_EQ(float(a.dtdy), float(b.dtdy));
        }
}

TEST(Footprints, ChannelsAreFoundByName)
{
    // Seven channels in another order, one of them not a footprint's.
    const std::vector<std::string> names{"Z", "dtdy", "t", "s", "dsdx", "dtdx", "dsdy"};
    Image img(2, 1, 7);
    for (int64_t x = 0; x < 2; ++x)
        for (int c = 0; c < 7; ++c)
            img.at(x, 0, c) = float(10 * x + c);
    const ColorConfig colors;
    ImageWriteOptions w;
    w.data_type = PixelType::Float;
    w.colorspace = colors.resolve("raw");
    w.channel_names = names;
    const std::string path = testutil::scratch("footprints_named.exr");
    write_image(path, img.view(), colors, w);
    const FootprintMap map = read_footprints(path);
    Footprint fp;
    ASSERT_TRUE(map.footprint(1, 0, fp));
    EXPECT_EQ(fp.s, 13);
    EXPECT_EQ(fp.t, 12);
    EXPECT_EQ(fp.dsdx, 14);
    EXPECT_EQ(fp.dtdx, 15);
    EXPECT_EQ(fp.dsdy, 16);
    EXPECT_EQ(fp.dtdy, 11);
}

TEST(Footprints, MissingChannelIsAnErrorNamingFileAndChannel)
{
    Image img(2, 2, 3);
    const ColorConfig colors;
    ImageWriteOptions w;
    w.data_type = PixelType::Float;
    w.colorspace = colors.resolve("raw");
    w.channel_names = {"s", "t", "dsdx"};
    const std::string path = testutil::scratch("footprints_short.exr");
    write_image(path, img.view(), colors, w);
    try {
        read_footprints(path);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()).rfind(path + ": no channel 'dtdx'", 0), 0u) << e.what();
    }
    EXPECT_THROW(read_footprints(testutil::scratch("no_such_footprints.exr")), Error);
}

TEST(Footprints, GridTakesTwoSamplesPerTexelWithinTheCap)
{
    Footprint fp;
    fp.dsdx = 10.0 / 256;  // 10 texels along x at 256 wide
    fp.dtdy = 0.1 / 128;   // a tenth of a texel along y
    FootprintGrid g = footprint_grid(fp, 256, 128, 1024);
    EXPECT_EQ(g.along_x, 20);
    EXPECT_EQ(g.along_y, 2);
    EXPECT_FALSE(g.capped);
    // 3-4-5: the side's length is its hypotenuse in texels.
    fp.dsdx = 3.0 / 256;
    fp.dtdx = 4.0 / 128;
    g = footprint_grid(fp, 256, 128, 1024);
    EXPECT_EQ(g.along_x, 10);
    // Over the cap: cut, both sides alike, within it.
    fp.dsdx = 100.0 / 256;
    fp.dtdx = 0;
    fp.dtdy = 50.0 / 128;
    g = footprint_grid(fp, 256, 128, 1024);
    EXPECT_TRUE(g.capped);
    EXPECT_LE(g.along_x * g.along_y, 1024);
    EXPECT_NEAR(double(g.along_x) / g.along_y, 2.0, 0.1);
    fp.dsdx = 1e300;
    g = footprint_grid(fp, 256, 128, 16);
    EXPECT_TRUE(g.capped);
    EXPECT_GE(g.along_x, 1);
    EXPECT_GE(g.along_y, 1);
    EXPECT_LE(g.along_x * g.along_y, 16);
}

// A sphere is not a plane: the scene runs, measures every footprint, and with
// a constant texture every method and the reference give the constant.
TEST(FootprintScene, ConstantTextureOnASphereHasNoError)
{
    const FootprintMap map = sphere_footprints(96, 64);
    const int64_t footprints = count_footprints(map);
    ASSERT_GT(footprints, 1000);
    const std::string fp_path = testutil::scratch("sphere_footprints.exr");
    write_footprints(fp_path, map);
    const std::string texture = testutil::scratch("constant.exr");
    write_constant_texture(texture, 0.375f);
    StripOptions o;
    o.texture = texture;
    o.footprints = fp_path;
    o.reference_spp = 64;
    o.timing.budget_seconds = 0;
    o.timing.min_runs = 1;
    const StripResult r = render_strip(o, ColorConfig());
    EXPECT_EQ(r.scene, "footprints");
    EXPECT_EQ(r.measured_pixels, footprints);
    ASSERT_EQ(r.bands.size(), default_strip_methods(StripScene::Plane).size());
    for (const StripBand& b : r.bands) {
        EXPECT_EQ(b.rmse, 0.0) << b.name;
        for (double part : b.part_rmse)
            EXPECT_EQ(part, 0.0) << b.name;
    }
    // Where it looks, the reference is the constant; elsewhere the sky.
    for (int64_t y = 0; y < map.rows(); ++y)
        for (int64_t x = 0; x < map.width(); ++x) {
            Footprint fp;
            const float want = map.footprint(x, y, fp) ? 0.375f : strip_sky[0];
            ASSERT_EQ(r.reference_band.pixels.at(x, y, 0), want) << x << " " << y;
        }
    // Levels and tiles: point reads level 0 only; trilinear reads more than
    // one level (the rim's footprints are large); the scene's share is counted.
    const auto band = [&](const char* name) -> const StripBand& {
        for (const StripBand& b : r.bands)
            if (b.name == name)
                return b;
        throw std::runtime_error(name);
    };
    const std::vector<LevelTiles>& point = band("point").level_tiles;
    ASSERT_EQ(point.size(), 7u);  // 96x64 .. 1x1
    EXPECT_GT(point[0].touched, 0u);
    for (size_t l = 1; l < point.size(); ++l)
        EXPECT_EQ(point[l].touched, 0u) << l;
    int trilinear_levels = 0;
    for (const LevelTiles& l : band("trilinear").level_tiles)
        trilinear_levels += l.touched > 0;
    EXPECT_GE(trilinear_levels, 2);
    uint64_t any = 0, all = 0;
    for (const LevelTiles& l : r.level_tiles) {
        EXPECT_LE(l.touched, l.tiles);
        any += l.touched;
        all += l.tiles;
    }
    EXPECT_EQ(any, r.tiles->tiles_read);
    EXPECT_EQ(all, r.tiles->tiles_in_file);
    EXPECT_EQ(r.resident_bytes, any * 32 * 32 * 3 * 4);
}

// The plane's footprints fed back: the methods that sample at the footprint
// see the same footprints (rounded to float), so they give the same bands and
// fetch alike. Their errors differ by what the references differ by (the
// parallelogram, a first-order footprint, against the exact projected
// trapezoid): within 12% for every method whose error is well above that.
TEST(FootprintScene, PlaneFootprintsGiveThePlanesNumbers)
{
    StripOptions o;
    o.camera.width = 256;
    o.camera.rows = 64;
    o.methods = {"point", "nearest-mip", "trilinear", "aniso4", "aniso16", "ewa"};
    o.reference_spp = 4096;
    o.timing.budget_seconds = 0;
    o.timing.min_runs = 1;
    const StripResult plane = render_strip(o, ColorConfig());
    const std::string path = testutil::scratch("plane_footprints.exr");
    const FootprintMap map = FootprintMap::of_plane(PlaneView(o.camera));
    write_footprints(path, map);
    o.footprints = path;
    const StripResult fed = render_strip(o, ColorConfig());
    ASSERT_EQ(fed.bands.size(), plane.bands.size());
    // The references' own difference, where both measure.
    double d2 = 0;
    int64_t n = 0;
    for (int64_t y = 0; y < map.rows(); ++y)
        for (int64_t x = 0; x < map.width(); ++x) {
            Footprint fp;
            if (!map.footprint(x, y, fp))
                continue;
            const double d = double(plane.reference_band.pixels.at(x, y, 0)) - fed.reference_band.pixels.at(x, y, 0);
            d2 += d * d;
            ++n;
        }
    const double reference_gap = std::sqrt(d2 / double(n));
    EXPECT_LT(reference_gap, 0.02);
    int compared = 0;
    for (size_t i = 0; i < plane.bands.size(); ++i) {
        const StripBand& a = plane.bands[i];
        const StripBand& b = fed.bands[i];
        int64_t differ = 0;
        for (int64_t k = 0; k < a.pixels.width() * a.pixels.height() * 3; ++k)
            differ += std::abs(a.pixels.data()[k] - b.pixels.data()[k]) > 1e-5f;
        EXPECT_LT(double(differ), 0.002 * double(a.pixels.width() * a.pixels.height() * 3)) << a.name;
        EXPECT_NEAR(b.cost_per_pixel, a.cost_per_pixel, 0.002 * a.cost_per_pixel) << a.name;
        if (a.rmse > 3 * reference_gap) {
            EXPECT_NEAR(b.rmse, a.rmse, 0.12 * a.rmse) << a.name;
            ++compared;
        }
    }
    EXPECT_GE(compared, 4);
}

// Whole periods: a footprint moved by whole periods of a periodic axis (pairs
// of them on a mirrored one) samples exactly alike; far off a clamped axis
// reads the edge.
TEST(Sampler, WholePeriodsAreReducedExactly)
{
    Image level0 = testutil::random_image(16, 8, 3, 11);
    const std::vector<Image> levels = build_pyramid(std::move(level0), PyramidOptions{});
    const MipLevels src(levels);
    const SamplerOptions periodic{WrapMode::Periodic, WrapMode::Mirror, LodFormula::Max};
    for (const SampleMethodInfo& m : sample_method_table) {
        const Footprint base{0.3125, 0.6875, 3.0 / 16, 0.5 / 8, -0.25 / 16, 2.0 / 8};
        float want[3], got[3];
        sample(src, m.method, periodic, base, want);
        for (double shift : {1.0, -3.0, 1024.0, 1048576.0}) {
            Footprint moved = base;
            moved.s += shift;
            moved.t += 2 * shift;
            sample(src, m.method, periodic, moved, got);
            for (int c = 0; c < 3; ++c)
                ASSERT_EQ(got[c], want[c]) << m.name << " " << shift;
        }
    }
    const SamplerOptions clamp{WrapMode::Clamp, WrapMode::Clamp, LodFormula::Max};
    float edge[3], far[3];
    sample(src, SampleMethod::Point, clamp, {0.999, 0.5, 0, 0, 0, 0}, edge);
    sample(src, SampleMethod::Point, clamp, {3e12, 0.5, 0, 0, 0, 0}, far);
    for (int c = 0; c < 3; ++c)
        EXPECT_EQ(far[c], edge[c]);
}
