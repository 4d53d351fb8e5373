// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// The resample job against the independent double reference (tests/reference.cpp):
// every filter up and down and every wrap mode, supersampling, point sampling,
// sRGB 8-bit within one code, clamping after negative lobes, and compare mode.

#include "mip/jobs/compare.h"
#include "mip/core/error.h"
#include "mip/jobs/resize.h"
#include "reference.h"
#include "test_util.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

using namespace mip;
using testutil::scratch;
namespace fs = std::filesystem;

namespace {

void write_float_exr(const std::string& path, const Image& img, std::vector<std::string> names)
{
    auto out = OIIO::ImageOutput::create(path);
    OIIO::ImageSpec spec(int(img.width()), int(img.height()), img.channels(), OIIO::TypeDesc::FLOAT);
    spec.channelnames = std::move(names);
    spec.alpha_channel = -1;
    ASSERT_TRUE(out->open(path, spec));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, img.data()));
    out->close();
}

std::vector<float> read_floats(const std::string& path, int* w = nullptr, int* h = nullptr)
{
    auto in = OIIO::ImageInput::open(path);
    EXPECT_TRUE(in);
    const OIIO::ImageSpec& s = in->spec();
    std::vector<float> px(size_t(s.image_pixels()) * size_t(s.nchannels));
    in->read_image(0, 0, 0, s.nchannels, OIIO::TypeDesc::FLOAT, px.data());
    if (w)
        *w = s.width;
    if (h)
        *h = s.height;
    return px;
}

// Colour channels (0..2, no alpha here) clamped to >= 0, as resample stores them.
void clamp_colour(ref::Image& img)
{
    for (size_t i = 0; i < img.px.size(); ++i)
        if (int(i % size_t(img.channels)) < 3)
            img.px[i] = std::max(0.0, img.px[i]);
}

}  // namespace

namespace {
using Size = std::pair<int64_t, int64_t>;
Size sz(int64_t w, int64_t h) { return {w, h}; }
SizeRequest req(int64_t w, int64_t h, double sx, double sy) { return {w, h, sx, sy}; }
}  // namespace

TEST(Resize, TargetSizes)
{
    EXPECT_EQ(target_size(500, 300, req(0, 0, 0.5, 0.5)), sz(250, 150));
    EXPECT_EQ(target_size(5, 3, req(0, 0, 0.5, 0.5)), sz(3, 2));  // round half up
    EXPECT_EQ(target_size(500, 300, req(100, 0, 0, 0)), sz(100, 60));
    EXPECT_EQ(target_size(500, 300, req(0, 30, 0, 0)), sz(50, 30));
    EXPECT_EQ(target_size(500, 300, req(7, 9, 0, 0)), sz(7, 9));
    EXPECT_EQ(target_size(10, 10, req(0, 0, 3.0, 0.25)), sz(30, 3));
    EXPECT_THROW(target_size(10, 10, req(0, 0, 0.01, 0.01)), UsageError);  // rounds to zero
    EXPECT_THROW(target_size(10, 10, req(0, 0, -1, -1)), UsageError);
    EXPECT_THROW(target_size(10, 10, req(-5, 4, 0, 0)), UsageError);
    EXPECT_THROW(target_size(1000, 10, req(0, 0, 0, 0)), UsageError);
    EXPECT_THROW(target_size(1000, 10, req(1, 0, 0, 0)), UsageError);  // height rounds to zero
}

TEST(Resize, FloatOutputsMatchTheReferenceEveryFilterWrapAndDirection)
{
    const Image img = testutil::random_image(37, 29, 4, 2024, -0.2f, 6.0f);
    const std::string input = scratch("rs_in.exr");
    write_float_exr(input, img, {"R", "G", "B", "Z"});
    const std::vector<std::pair<int64_t, int64_t>> sizes{{12, 9}, {81, 50}, {37 * 2, 11}, {5, 64}};
    double worst = 0;
    for (const FilterInfo& f : filter_table)
        for (const WrapInfo& w : wrap_table)
            for (auto [ow, oh] : sizes) {
                ResizeOptions job;
                job.input = input;
                job.output = scratch("rs_out.exr");
                job.size = {ow, oh, 0, 0};
                job.resample.filter = f.kind;
                job.resample.wrap_x = job.resample.wrap_y = w.mode;
                job.data_type = PixelType::Float;
                resize_file(job);
                ref::Image expect = ref::resample(testutil::to_ref(img), ow, oh, std::string(f.name),
                                                  std::string(w.name), std::string(w.name));
                clamp_colour(expect);
                const std::vector<float> got = read_floats(job.output);
                ASSERT_EQ(got.size(), expect.px.size());
                for (size_t i = 0; i < got.size(); ++i) {
                    const double err = std::abs(got[i] - expect.px[i]) / std::max(1.0, std::abs(expect.px[i]));
                    worst = std::max(worst, err);
                    ASSERT_LE(err, 2e-5) << f.name << " " << w.name << " " << ow << "x" << oh << " at " << i;
                }
            }
    std::printf("worst relative error, filters: %.3g\n", worst);
}

TEST(Resize, SupersamplingAndPointMatchTheirDefinitions)
{
    const Image img = testutil::random_image(23, 17, 3, 99, 0.0f, 2.0f);
    double worst = 0;
    for (const WrapInfo& w : wrap_table)
        for (int n : {1, 2, 3, 4, 8})
            for (auto [ow, oh] : std::vector<std::pair<int64_t, int64_t>>{{6, 5}, {23, 17}, {50, 9}, {1, 1}}) {
                ResampleOptions o;
                o.method = ResampleMethod::Supersample;
                o.samples = n;
                o.wrap_x = o.wrap_y = w.mode;
                const Image got = resample(img.view(), ow, oh, o);
                const ref::Image expect = ref::supersample(testutil::to_ref(img), ow, oh, n, std::string(w.name),
                                                           std::string(w.name));
                for (size_t i = 0; i < got.size(); ++i) {
                    const double err = std::abs(got.data()[i] - expect.px[i]) / std::max(1.0, std::abs(expect.px[i]));
                    worst = std::max(worst, err);
                    ASSERT_LE(err, 2e-5) << w.name << " N=" << n << " " << ow << "x" << oh;
                }
            }
    for (auto [ow, oh] : std::vector<std::pair<int64_t, int64_t>>{{6, 5}, {50, 9}, {23, 17}}) {
        ResampleOptions o;
        o.method = ResampleMethod::Point;
        const Image got = resample(img.view(), ow, oh, o);
        const ref::Image expect = ref::point(testutil::to_ref(img), ow, oh);
        for (size_t i = 0; i < got.size(); ++i)
            ASSERT_EQ(got.data()[i], float(expect.px[i]));
    }
    std::printf("worst relative error, supersampling: %.3g\n", worst);
}

TEST(Resize, SupersamplingConvergesToTheAreaMeanOfTheBilinearImage)
{
    // With bilinear reconstruction, N x N supersampling converges (as N grows) to
    // the footprint average of the bilinearly interpolated image: per axis, input j
    // weighs (1/s) * integral over [i s, (i+1) s) of the tent centred at j + 0.5.
    // That limit is box filtering of the reconstruction, slightly softer than the
    // exact area box of the texels; at N = 2 and a 4:1 step the samples fall
    // midway between texel pairs and give the area box exactly.
    const int64_t n = 32, m = 8;
    const Image img = testutil::random_image(n, n, 1, 5);
    auto tent_integral = [](double lo, double hi, double c) {
        // integral of max(0, 1 - |x - c|) over [lo, hi]
        auto F = [c](double x) {  // antiderivative, 0 at c - 1, 1 at c + 1
            const double t = std::clamp(x - c, -1.0, 1.0);
            return t <= 0 ? 0.5 * (1 + t) * (1 + t) : 1 - 0.5 * (1 - t) * (1 - t);
        };
        return F(hi) - F(lo);
    };
    const double s = double(n) / double(m);
    std::vector<std::vector<std::pair<int64_t, double>>> w(static_cast<size_t>(m));
    for (int64_t i = 0; i < m; ++i)
        for (int64_t j = -2; j < n + 2; ++j) {
            const double wt = tent_integral(double(i) * s, double(i + 1) * s, double(j) + 0.5) / s;
            if (wt > 0)
                w[size_t(i)].emplace_back(std::clamp<int64_t>(j, 0, n - 1), wt);
        }
    Image limit(m, m, 1);
    for (int64_t y = 0; y < m; ++y)
        for (int64_t x = 0; x < m; ++x) {
            double acc = 0;
            for (auto [jy, wy] : w[size_t(y)])
                for (auto [jx, wx] : w[size_t(x)])
                    acc += wy * wx * img.at(jx, jy, 0);
            limit.at(x, y, 0) = float(acc);
        }
    ResampleOptions o;
    o.method = ResampleMethod::Supersample;
    double previous = 1e9;
    for (int samples : {1, 3, 5, 9, 17, 33}) {
        o.samples = samples;
        const Image ss = resample(img.view(), m, m, o);
        double err = 0;
        for (size_t i = 0; i < ss.size(); ++i)
            err = std::max(err, double(std::abs(ss.data()[i] - limit.data()[i])));
        std::printf("supersample %2d: max |error| against the limit %.3g\n", samples, err);
        EXPECT_LE(err, previous + 1e-7) << samples;
        previous = err;
    }
    EXPECT_LT(previous, 1e-3);

    o.samples = 2;
    const Image two = resample(img.view(), m, m, o);
    const Image box = resample(img.view(), m, m, {FilterKind::Box, WrapMode::Clamp, WrapMode::Clamp, 1});
    for (size_t i = 0; i < two.size(); ++i)
        EXPECT_NEAR(two.data()[i], box.data()[i], 1e-6);
}

TEST(Resize, EightBitSrgbLanczos3WithinOneCode)
{
    for (const char* photo : {"photo_500.png", "photo_512.png"}) {
        ResizeOptions job;
        job.input = testutil::data_dir() + "/" + photo;
        job.output = scratch("rs8.png");
        job.size = {0, 0, 0.37, 0.41};
        job.resample.filter = FilterKind::Lanczos3;
        const ResizeResult r = resize_file(job);
        // Reference: decode exactly, resample in double, clamp, encode, round.
        OIIO::ImageSpec hints;
        auto in = OIIO::ImageInput::open(job.input);
        const OIIO::ImageSpec& s = in->spec();
        ref::Image lin{s.width, s.height, s.nchannels, std::vector<double>(size_t(s.image_pixels()) * 3)};
        std::vector<float> px(lin.px.size());
        in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, px.data());
        for (size_t i = 0; i < px.size(); ++i)
            lin.px[i] = ref::srgb_decode(px[i]);
        const ref::Image expect = ref::resample(lin, r.out_width, r.out_height, "lanczos3", "clamp", "clamp");
        const std::vector<float> got = read_floats(job.output);
        int worst = 0;
        for (size_t i = 0; i < got.size(); ++i) {
            const double e = ref::srgb_encode(std::min(1.0, std::max(0.0, expect.px[i])));
            const int want = int(std::floor(e * 255 + 0.5));
            worst = std::max(worst, std::abs(int(std::lround(got[i] * 255)) - want));
        }
        EXPECT_LE(worst, 1) << photo;
    }
}

TEST(Resize, NegativeLobesAreClampedForColourNotForData)
{
    // A hard black/white step: lanczos3 undershoots below zero beside it.
    Image step(16, 4, 3);
    for (int64_t y = 0; y < 4; ++y)
        for (int64_t x = 8; x < 16; ++x)
            for (int c = 0; c < 3; ++c)
                step.at(x, y, c) = 1.0f;
    const std::string input = scratch("step.exr");
    write_float_exr(input, step, {"R", "G", "B"});
    ResizeOptions job;
    job.input = input;
    job.output = scratch("step_out.exr");
    job.size = {37, 4, 0, 0};
    job.resample.filter = FilterKind::Lanczos3;
    job.data_type = PixelType::Float;
    const ResizeResult colour = resize_file(job);
    EXPECT_GT(colour.clamped, 0u);
    float lowest = 1;
    for (float v : read_floats(job.output))
        lowest = std::min(lowest, v);
    EXPECT_EQ(lowest, 0.0f);
    job.colorspace = "raw";
    const ResizeResult data = resize_file(job);
    EXPECT_EQ(data.clamped, 0u);
    lowest = 1;
    for (float v : read_floats(job.output))
        lowest = std::min(lowest, v);
    EXPECT_LT(lowest, -0.01f);
}

TEST(Resize, StraightAlphaRoundTripsThroughPremultiplication)
{
    // RGBA PNG in, PNG out: filtered premultiplied in linear light, stored straight.
    ResizeOptions job;
    job.input = testutil::data_dir() + "/cutout_301x203.png";
    job.output = scratch("cut.png");
    job.size = {301, 203, 0, 0};
    job.resample.method = ResampleMethod::Point;  // identity: must give the input back
    resize_file(job);
    OIIO::ImageSpec hints;
    hints.attribute("oiio:UnassociatedAlpha", 1);
    auto a = OIIO::ImageInput::open(job.input, &hints);
    auto b = OIIO::ImageInput::open(job.output, &hints);
    std::vector<unsigned char> pa(size_t(301 * 203 * 4)), pb(pa.size());
    a->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, pa.data());
    b->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, pb.data());
    int worst = 0;
    for (size_t i = 0; i < pa.size(); ++i) {
        if (i % 4 != 3 && pa[i - i % 4 + 3] == 0)
            continue;  // colour under alpha 0 is not kept
        worst = std::max(worst, std::abs(int(pa[i]) - int(pb[i])));
    }
    EXPECT_LE(worst, 1);
}

TEST(Compare, ReferenceKernelAndRows)
{
    EXPECT_DOUBLE_EQ(reference_kernel(0.0), 1.0);
    for (int k = 1; k < 8; ++k)
        EXPECT_NEAR(reference_kernel(k), 0.0, 1e-15);
    EXPECT_EQ(reference_kernel(8.0), 0.0);
    const ColorConfig colors;
    // A constant image: every method reproduces it, so every error is ~0.
    Image flat(40, 30, 3);
    for (size_t i = 0; i < flat.size(); ++i)
        flat.data()[i] = 0.25f;
    CompareOptions o;
    o.timing = {0.0, 1, 1};
    const auto rows = compare_methods(flat.view(), 13, 11, -1, colors.resolve("srgb"), colors, o);
    ASSERT_EQ(rows.size(), filter_table.size() + 1 + 4);
    for (const CompareRow& r : rows) {
        EXPECT_LT(r.rmse, 1e-6) << r.method;
    }
    // A real photo: the windowed sincs are closest to the reference, point sampling far off.
    const Image photo = [] {
        auto in = OIIO::ImageInput::open(testutil::data_dir() + "/photo_512.png");
        Image img(512, 512, 3);
        in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, img.data());
        return img;
    }();
    const auto real = compare_methods(photo.view(), 160, 160, -1, colors.resolve("linear"), colors, o);
    auto find = [&](const std::string& name) {
        for (const CompareRow& r : real)
            if (r.method == name)
                return r;
        ADD_FAILURE() << name;
        return CompareRow{};
    };
    EXPECT_LT(find("lanczos3").rmse, find("box").rmse);
    EXPECT_LT(find("lanczos3").rmse, find("point").rmse);
    EXPECT_LT(find("supersample 8").rmse, find("supersample 1").rmse);
    for (const CompareRow& r : real)
        EXPECT_NEAR(r.psnr, -20 * std::log10(r.rmse), 1e-9) << r.method;
}

// A zip TIFF output (its strips compressed on the pool) holds exactly the
// values of the uncompressed one, as OpenImageIO decodes them, for 8-bit,
// 16-bit (both predicted) and float, a last strip shorter than the others,
// and the same bytes at 1 and 3 threads.
TEST(Resize, ZipTiffStripsHoldTheUncompressedValuesAtAnyThreadCount)
{
    for (const char* type : {"uint8", "uint16", "float"}) {
        ResizeOptions job;
        job.input = testutil::data_dir() + "/photo_500.png";
        job.size = {301, 203, 0, 0};  // 4 strips of 64 rows, the last of 11
        job.data_type = parse_pixel_type(type);
        job.compression = "none";
        job.output = scratch(std::string("strips_none_") + type + ".tif");
        resize_file(job);
        std::string bytes[2];
        for (int k = 0; k < 2; ++k) {
            job.compression = "zip";
            job.resample.threads = k == 0 ? 1 : 3;
            job.output = scratch(std::string("strips_zip_") + type + std::to_string(k) + ".tif");
            resize_file(job);
            bytes[k] = testutil::read_file(job.output);
        }
        EXPECT_EQ(bytes[0], bytes[1]) << type;
        int w = 0, h = 0;
        const std::vector<float> plain = read_floats(scratch(std::string("strips_none_") + type + ".tif"), &w, &h);
        const std::vector<float> zipped = read_floats(job.output);
        EXPECT_EQ(w, 301);
        EXPECT_EQ(h, 203);
        EXPECT_EQ(plain, zipped) << type;
        // It did compress.
        EXPECT_LT(bytes[0].size(), fs::file_size(scratch(std::string("strips_none_") + type + ".tif"))) << type;
    }
}
