// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// Constant, opaque and monochrome detection.

#include "mip/core/error.h"
#include "mip/jobs/make_texture.h"
#include "job_util.h"
#include "test_util.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <filesystem>

using namespace mip;
using namespace jobtest;

TEST(Detect, Detection)
{
    // Constant RGBA, opaque: one small level, alpha dropped, one channel.
    std::vector<unsigned char> px(size_t(200 * 100 * 4));
    for (size_t i = 0; i < px.size(); i += 4) {
        px[i] = px[i + 1] = px[i + 2] = 90;
        px[i + 3] = 255;
    }
    write_image(scratch("flat.png"), 200, 100, 4, px, OIIO::TypeDesc::UINT8, 3);
    MakeTextureOptions job;
    job.input = scratch("flat.png");
    job.output = scratch("flat.tx");
    job.constant_detect = job.opaque_detect = job.monochrome_detect = true;
    const MakeTextureResult r = make_texture(job);
    EXPECT_EQ(r.detected, (std::vector<std::string>{"opaque", "monochrome", "constant"}));
    const auto levels = read_levels(job.output);
    ASSERT_EQ(levels.size(), 1u);
    EXPECT_EQ(levels[0].w, 64);
    EXPECT_EQ(levels[0].h, 64);
    EXPECT_EQ(levels[0].c, 1);
    EXPECT_NEAR(levels[0].px[0] * 255, 90.0f, 1e-3);
    EXPECT_NE(attribute(job.output, "oiio:ConstantColor").find("0.352941"), std::string::npos)
        << attribute(job.output, "oiio:ConstantColor");
    // Not constant, not opaque, colourful: nothing detected, all kept.
    job.input = testutil::data_dir() + "/cutout_301x203.png";
    const MakeTextureResult none = make_texture(job);
    EXPECT_TRUE(none.detected.empty());
    EXPECT_EQ(read_levels(job.output)[0].c, 4);
}
