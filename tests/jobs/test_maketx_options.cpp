// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// maketx's options mkmip takes: --sharpen against OpenImageIO's own unsharp
// mask, --resize against the box filter's exact area weights, --nchannels and
// --chnames, --shadow.

#include "mip/core/error.h"
#include "mip/jobs/make_texture.h"
#include "job_util.h"
#include "test_util.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace mip;
using namespace jobtest;

namespace {

std::string float_input(const std::string& name, int w, int h, int channels, uint32_t seed)
{
    const Image image = testutil::random_image(w, h, channels, seed, 0.0f, 1.0f);
    const std::string path = scratch(name);
    write_image(path, w, h, channels, std::vector<float>(image.data(), image.data() + image.size()),
                OIIO::TypeDesc::FLOAT);
    return path;
}

std::vector<Level> make(MakeTextureOptions job, const std::string& input, const std::string& output)
{
    job.input = input;
    job.output = scratch(output);
    job.data_type = job.data_type.value_or(PixelType::Float);
    make_texture(job);
    return read_levels(job.output);
}

}  // namespace

TEST(MaketxOptions, SharpenIsOpenImageIOsUnsharpMask)
{
    // Level 1 with --sharpen 0.7 is OpenImageIO's unsharp_mask (gaussian,
    // width 3, contrast 0.7) of level 1 without it, away from the edges
    // (where mkmip reads the wrap modes); level 0 is not sharpened. Raw
    // data, so that nothing is clamped to the input's range on the way out.
    const std::string input = float_input("sharpen_in.exr", 64, 48, 3, 9);
    MakeTextureOptions job;
    job.colorspace = "raw";  // data: nothing clamped to the input's range
    const std::vector<Level> plain = make(job, input, "sharpen_plain.exr");
    job.sharpen = 0.7;
    const std::vector<Level> sharp = make(job, input, "sharpen_on.exr");
    EXPECT_EQ(plain[0].px, sharp[0].px);
    const Level& l1 = plain[1];
    OIIO::ImageBuf src(OIIO::ImageSpec(l1.w, l1.h, 3, OIIO::TypeDesc::FLOAT), const_cast<float*>(l1.px.data()));
    const OIIO::ImageBuf theirs = OIIO::ImageBufAlgo::unsharp_mask(src, "gaussian", 3.0f, 0.7f, 0.0f);
    double worst = 0, changed = 0;
    for (int y = 1; y + 1 < l1.h; ++y)
        for (int x = 1; x + 1 < l1.w; ++x)
            for (int c = 0; c < 3; ++c) {
                const float v = theirs.getchannel(x, y, 0, c);
                worst = std::max(worst, double(std::abs(sharp[1].at(x, y, c) - v)));
                changed = std::max(changed, double(std::abs(sharp[1].at(x, y, c) - l1.at(x, y, c))));
            }
    EXPECT_LT(worst, 1e-5);
    EXPECT_GT(changed, 0.05);
}

TEST(MaketxOptions, ResizeGoesUpToPowersOfTwoWithTheFilter)
{
    // 3x5 -> 4x8 with the box: each texel the mean of what its footprint (one
    // input texel wide, centred on it) covers, exactly.
    const int w = 3, h = 5;
    const std::string input = float_input("resize_in.exr", w, h, 1, 4);
    const std::vector<Level> in = read_levels(input);
    MakeTextureOptions job;
    job.colorspace = "linear";
    job.resize = true;
    const std::vector<Level> out = make(job, input, "resize_out.exr");
    ASSERT_EQ(out[0].w, 4);
    ASSERT_EQ(out[0].h, 8);
    // Overlaps of [c - 1/2, c + 1/2], c = (i + 0.5) n / m, with input texels, clamped.
    const auto weights = [](int n, int m, int i) {
        std::vector<double> wts(size_t(n), 0.0);
        const double c = (i + 0.5) * n / m, lo = c - 0.5, hi = c + 0.5;
        for (int j = int(std::floor(lo)); j < hi; ++j) {
            const double overlap = std::min(hi, j + 1.0) - std::max(lo, double(j));
            if (overlap > 0)
                wts[size_t(std::clamp(j, 0, n - 1))] += overlap;
        }
        return wts;
    };
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 4; ++x) {
            const std::vector<double> wx = weights(w, 4, x), wy = weights(h, 8, y);
            double expected = 0;
            for (int j = 0; j < h; ++j)
                for (int i = 0; i < w; ++i)
                    expected += wx[size_t(i)] * wy[size_t(j)] * in[0].at(i, j, 0);
            EXPECT_NEAR(out[0].at(x, y, 0), expected, 1e-6) << x << "," << y;
        }
}

TEST(MaketxOptions, ChannelsAreKeptAddedAndNamed)
{
    const std::string input = float_input("channels_in.exr", 16, 8, 3, 2);
    const std::vector<Level> in = read_levels(input);
    MakeTextureOptions job;
    job.colorspace = "linear";
    job.nchannels = 2;
    const std::vector<Level> two = make(job, input, "channels_two.exr");
    ASSERT_EQ(two[0].c, 2);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 16; ++x)
            for (int c = 0; c < 2; ++c)
                EXPECT_EQ(two[0].at(x, y, c), in[0].at(x, y, c));
    job.nchannels = 4;
    job.chnames = "c0,c1,c2,c3";  // OpenEXR sorts channels by name
    const std::vector<Level> four = make(job, input, "channels_four.exr");
    ASSERT_EQ(four[0].c, 4);
    EXPECT_EQ(four[0].at(5, 5, 3), 0.0f);
    auto spec = OIIO::ImageInput::open(scratch("channels_four.exr"))->spec();
    EXPECT_EQ(spec.channelnames, (std::vector<std::string>{"c0", "c1", "c2", "c3"}));
    job.chnames = "a,b";
    EXPECT_THROW(make(job, input, "channels_bad.exr"), Error);
}

TEST(MaketxOptions, ShadowMapsAreOneLevelOfDepth)
{
    const std::string input = float_input("depth_in.exr", 32, 16, 1, 6);
    MakeTextureOptions job;
    job.shadow = true;
    job.filter = FilterKind::Lanczos3;
    const std::vector<Level> out = make(job, input, "depth.tx");
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(attribute(scratch("depth.tx"), "textureformat"), "Shadow");
    EXPECT_EQ(out[0].px, read_levels(input)[0].px);
    EXPECT_THROW(make(job, float_input("depth3.exr", 8, 8, 3, 1), "depth3.tx"), Error);
    job.normal_map = true;
    EXPECT_THROW(make(job, input, "depth_n.tx"), UsageError);
}

TEST(MaketxOptions, AttributesGoWhereEachContainerKeepsThem)
{
    // OpenEXR: any name, read back by OpenImageIO as written; TIFF: its tags.
    const std::string input = float_input("attrib_in.exr", 16, 16, 3, 8);
    MakeTextureOptions job;
    job.attributes = {{"Artist", "A. Painter"}, {"studio:shot", "sq010 sh020"}};
    make(job, input, "attrib.exr");
    EXPECT_EQ(attribute(scratch("attrib.exr"), "studio:shot"), "sq010 sh020");
    EXPECT_EQ(attribute(scratch("attrib.exr"), "Artist"), "A. Painter");
    job.attributes = {{"Artist", "A. Painter"}, {"Copyright", "(c) 2026"}};
    make(job, input, "attrib.tx");
    EXPECT_EQ(attribute(scratch("attrib.tx"), "Artist"), "A. Painter");
    EXPECT_EQ(attribute(scratch("attrib.tx"), "Copyright"), "(c) 2026");
    job.attributes = {{"studio:shot", "x"}};
    EXPECT_THROW(make(job, input, "attrib2.tx"), UsageError);  // TIFF has no tag for it
    job.attributes = {{"wrapmodes", "black,black"}};
    EXPECT_THROW(make(job, input, "attrib3.exr"), UsageError);  // mkmip's own
}

TEST(MaketxOptions, MipimagesAreTheCallersLevels)
{
    // Level 1 from the caller's file, as it is; level 2 from it, as mkmip
    // makes level 1 of that file alone; a wrong size refused; the key covers
    // the caller's level, so update mode re-makes the texture when it changes.
    const std::string input = float_input("mip_in.exr", 64, 32, 3, 12);
    const std::string own = float_input("mip_l1.exr", 32, 16, 3, 13);
    MakeTextureOptions job;
    job.colorspace = "raw";
    job.filter = FilterKind::Lanczos3;
    job.mipimages = {own};
    const std::vector<Level> levels = make(job, input, "mip_out.exr");
    ASSERT_EQ(levels.size(), 7u);
    EXPECT_EQ(levels[1].px, read_levels(own)[0].px);
    MakeTextureOptions alone = job;
    alone.mipimages.clear();
    const std::vector<Level> from_own = make(alone, own, "mip_alone.exr");
    for (size_t k = 2; k < levels.size(); ++k)
        EXPECT_EQ(levels[k].px, from_own[k - 1].px) << "level " << k;
    // Two levels given.
    const std::string own2 = float_input("mip_l2.exr", 16, 8, 3, 14);
    job.mipimages = {own, own2};
    EXPECT_EQ(make(job, input, "mip_two.exr")[2].px, read_levels(own2)[0].px);
    // The wrong size: nothing written.
    job.mipimages = {own2};
    EXPECT_THROW(make(job, input, "mip_bad.exr"), Error);
    EXPECT_FALSE(fs::exists(scratch("mip_bad.exr")));
    // Update mode: up to date while nothing changes; the caller's level changed, made again.
    job.mipimages = {own};
    job.update = true;
    job.input = input;
    job.output = scratch("mip_out.exr");
    job.data_type = PixelType::Float;
    EXPECT_TRUE(make_texture(job).skipped);
    float_input("mip_l1.exr", 32, 16, 3, 99);
    EXPECT_FALSE(make_texture(job).skipped);
    job.mipimages = {own};
    job.nchannels = 2;
    EXPECT_THROW(validate(job), UsageError);
}
