// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// mkmip's job end to end on real photos: every level of the written file, read
// back through OpenImageIO, against the independent double-precision reference of
// the published semantics (tests/reference.cpp), for every filter and wrap mode.

#include "mip/core/error.h"
#include "mip/jobs/make_texture.h"
#include "reference.h"
#include "test_util.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

using namespace mip;
namespace fs = std::filesystem;

namespace {

struct StoredLevel {
    int64_t width, height;
    int channels;
    std::vector<float> px;  // as stored, integers normalised
};

std::vector<StoredLevel> read_levels(const std::string& path)
{
    auto in = OIIO::ImageInput::open(path);
    EXPECT_TRUE(in) << OIIO::geterror();
    std::vector<StoredLevel> levels;
    if (!in)
        return levels;
    for (int l = 0; in->seek_subimage(0, l); ++l) {
        const OIIO::ImageSpec& s = in->spec();
        StoredLevel level{s.width, s.height, s.nchannels, std::vector<float>(size_t(s.image_pixels()) * size_t(s.nchannels))};
        EXPECT_TRUE(in->read_image(0, l, 0, s.nchannels, OIIO::TypeDesc::FLOAT, level.px.data()));
        levels.push_back(std::move(level));
    }
    return levels;
}

// The image as the file stores it (integer codes normalised), without OIIO's
// premultiplication.
ref::Image read_as_stored(const std::string& path, int* alpha)
{
    OIIO::ImageSpec hints;
    hints.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(path, &hints);
    const OIIO::ImageSpec& s = in->spec();
    std::vector<float> px(size_t(s.image_pixels()) * size_t(s.nchannels));
    in->read_image(0, 0, 0, s.nchannels, OIIO::TypeDesc::FLOAT, px.data());
    *alpha = s.alpha_channel;
    ref::Image out{s.width, s.height, s.nchannels, {}};
    out.px.assign(px.begin(), px.end());
    return out;
}

// The reference for an sRGB 8-bit input: decode, premultiply in linear light.
ref::Image decode_srgb(ref::Image img, int alpha)
{
    for (int64_t y = 0; y < img.height; ++y)
        for (int64_t x = 0; x < img.width; ++x) {
            const double a = alpha >= 0 ? img.at(x, y, alpha) : 1.0;
            for (int c = 0; c < img.channels; ++c)
                if (c != alpha && c < 3)
                    img.at(x, y, c) = ref::srgb_decode(img.at(x, y, c)) * a;
        }
    return img;
}

double encoded(double linear, bool color)
{
    return color ? ref::srgb_encode(linear) : linear;
}

int code8(double v)
{
    v = std::floor(v * 255.0 + 0.5);
    return int(std::min(255.0, std::max(0.0, v)));
}

const char* photos[] = {"photo_512.png", "photo_500.png", "cutout_301x203.png"};

}  // namespace

TEST(MakeTexture, EveryLevelOfRealPhotosMatchesTheReference)
{
    const std::string dir = testutil::scratch_dir();
    fs::create_directories(dir);
    int worst_code = 0;
    double worst_float = 0;
    for (const char* photo : photos) {
        int alpha = -1;
        const ref::Image stored = read_as_stored(testutil::data_dir() + "/" + photo, &alpha);
        const ref::Image linear = decode_srgb(stored, alpha);
        for (const FilterInfo& f : filter_table)
            for (const WrapInfo& w : wrap_table) {
                const auto expect = ref::pyramid(linear, std::string(f.name), std::string(w.name), std::string(w.name));
                MakeTextureOptions job;
                job.input = testutil::data_dir() + "/" + photo;
                job.filter = f.kind;
                job.wrap_s = job.wrap_t = w.mode;
                job.threads = 2;

                // 8-bit TIFF: within one code everywhere.
                job.output = dir + "/ref8.tx";
                make_texture(job);
                const auto got8 = read_levels(job.output);
                ASSERT_EQ(got8.size(), expect.size());

                // Float EXR: within 1e-5 relative (of the value, or of full scale
                // for values below 1).
                job.output = dir + "/reff.exr";
                job.data_type = PixelType::Float;
                make_texture(job);
                const auto gotf = read_levels(job.output);
                ASSERT_EQ(gotf.size(), expect.size());

                for (size_t l = 0; l < expect.size(); ++l) {
                    const ref::Image& e = expect[l];
                    ASSERT_EQ(got8[l].width, e.width);
                    ASSERT_EQ(got8[l].height, e.height);
                    for (int64_t y = 0; y < e.height; ++y)
                        for (int64_t x = 0; x < e.width; ++x)
                            for (int c = 0; c < e.channels; ++c) {
                                const bool color = c != alpha && c < 3;
                                // Stored values are clamped: colour >= 0, alpha in [0, 1].
                                double v = e.at(x, y, c);
                                v = color ? std::max(0.0, v) : (c == alpha ? std::clamp(v, 0.0, 1.0) : v);
                                const double want = encoded(v, color);
                                const size_t i = size_t((y * e.width + x) * e.channels + c);
                                const int diff = std::abs(int(std::lround(got8[l].px[i] * 255.0)) - code8(want));
                                worst_code = std::max(worst_code, diff);
                                ASSERT_LE(diff, 1) << photo << " " << f.name << " " << w.name << " level " << l
                                                   << " (" << x << "," << y << "," << c << ")";
                                const double err = std::abs(gotf[l].px[i] - want) / std::max(1.0, std::abs(want));
                                worst_float = std::max(worst_float, err);
                                ASSERT_LE(err, 1e-5) << photo << " " << f.name << " " << w.name << " level " << l;
                            }
                }
            }
    }
    std::printf("worst 8-bit difference: %d code(s); worst float relative error: %.3g\n", worst_code, worst_float);
}

TEST(MakeTexture, HdrLinearFloatMatchesTheReference)
{
    // A linear float EXR with values up to 40 (no transfer): relative 1e-5.
    const std::string dir = testutil::scratch_dir();
    fs::create_directories(dir);
    Image img = testutil::random_image(67, 45, 4, 123, 0.0f, 40.0f);
    const std::string input = dir + "/hdr.exr";
    {
        auto out = OIIO::ImageOutput::create(input);
        OIIO::ImageSpec spec(67, 45, 4, OIIO::TypeDesc::FLOAT);
        spec.alpha_channel = -1;
        spec.channelnames = {"R", "G", "B", "Z"};
        ASSERT_TRUE(out->open(input, spec));
        ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, img.data()));
        out->close();
    }
    for (const FilterInfo& f : filter_table)
        for (const WrapInfo& w : wrap_table) {
            MakeTextureOptions job;
            job.input = input;
            job.output = dir + "/hdr_out.exr";
            job.filter = f.kind;
            job.wrap_s = job.wrap_t = w.mode;
            make_texture(job);
            const auto got = read_levels(job.output);
            const auto expect = ref::pyramid(testutil::to_ref(img), std::string(f.name), std::string(w.name), std::string(w.name));
            ASSERT_EQ(got.size(), expect.size());
            for (size_t l = 0; l < expect.size(); ++l)
                for (size_t i = 0; i < expect[l].px.size(); ++i) {
                    // Colour (channels 0..2) is stored clamped at 0; channel 3 is data.
                    const double want = i % 4 < 3 ? std::max(0.0, expect[l].px[i]) : expect[l].px[i];
                    ASSERT_LE(std::abs(got[l].px[i] - want), 1e-5 * std::max(1.0, std::abs(want)))
                        << f.name << " " << w.name << " level " << l << " value " << want;
                }
        }
}

TEST(MakeTexture, CheckerboardLevelOneIs188)
{
    const std::string dir = testutil::scratch_dir();
    fs::create_directories(dir);
    const std::string input = dir + "/checker.png";
    {
        std::vector<unsigned char> px(16 * 16 * 3);
        for (int y = 0; y < 16; ++y)
            for (int x = 0; x < 16; ++x)
                for (int c = 0; c < 3; ++c)
                    px[size_t((y * 16 + x) * 3 + c)] = ((x + y) & 1) ? 255 : 0;
        auto out = OIIO::ImageOutput::create(input);
        ASSERT_TRUE(out->open(input, OIIO::ImageSpec(16, 16, 3, OIIO::TypeDesc::UINT8)));
        ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, px.data()));
        out->close();
    }
    for (const FilterInfo& f : filter_table) {
        MakeTextureOptions job;
        job.input = input;
        job.output = dir + "/checker.tx";
        job.filter = f.kind;
        job.wrap_s = job.wrap_t = WrapMode::Periodic;
        make_texture(job);
        const auto levels = read_levels(job.output);
        ASSERT_EQ(levels.size(), 5u);
        for (size_t l = 1; l < levels.size(); ++l)
            for (float v : levels[l].px)
                EXPECT_NEAR(v * 255.0f, 188.0f, 1.01f) << f.name << " level " << l;
    }
}

TEST(MakeTexture, BadInputsThrowAndLeaveNoFile)
{
    const std::string dir = testutil::scratch_dir() + "/bad";
    fs::remove_all(dir);
    fs::create_directories(dir);
    MakeTextureOptions job;
    job.input = dir + "/missing.png";
    job.output = dir + "/out.tx";
    EXPECT_THROW(make_texture(job), Error);
    EXPECT_FALSE(fs::exists(job.output));
    job.input = testutil::data_dir() + "/photo_500.png";
    job.output = dir + "/out.jpg";
    EXPECT_THROW(make_texture(job), UsageError);
    job.output = dir + "/out.tx";
    job.compression = "piz";  // an EXR compression, not TIFF's
    EXPECT_THROW(make_texture(job), UsageError);
    job.compression = "zip";
    job.tile_width = 20;  // TIFF tiles are multiples of 16
    EXPECT_THROW(make_texture(job), UsageError);
    job.tile_width = 64;
    job.colorspace = "not-a-space";
    EXPECT_THROW(make_texture(job), UsageError);
    for (const auto& entry : fs::directory_iterator(dir))
        ADD_FAILURE() << "left behind: " << entry.path();
}
