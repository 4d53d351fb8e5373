// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// mkmip's --nan policies: error, black, fill.

#include "mip/core/error.h"
#include "mip/jobs/make_texture.h"
#include "mip/core/nonfinite.h"
#include "job_util.h"
#include "test_util.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

using namespace mip;
using namespace jobtest;

TEST(NanPolicy, NanPolicies)
{
    std::vector<float> px(16 * 8 * 3, 0.5f);
    px[size_t((3 * 16 + 5) * 3 + 1)] = std::numeric_limits<float>::quiet_NaN();
    px[size_t((6 * 16 + 2) * 3 + 0)] = -std::numeric_limits<float>::infinity();
    const std::string input = scratch("nan.exr");
    write_image(input, 16, 8, 3, px, OIIO::TypeDesc::FLOAT);
    MakeTextureOptions job;
    job.input = input;
    job.output = scratch("nan_out.exr");
    fs::remove(job.output);
    try {
        make_texture(job);
        ADD_FAILURE() << "NaN accepted";
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("2 non-finite values"), std::string::npos) << what;
        EXPECT_NE(what.find("x=5 y=3 channel 1"), std::string::npos) << what;
    }
    EXPECT_FALSE(fs::exists(job.output));
    job.nan = NanPolicy::Fill;
    const MakeTextureResult r = make_texture(job);
    EXPECT_EQ(r.replaced, 2u);
    for (const Level& l : read_levels(job.output))
        for (float v : l.px) {
            ASSERT_TRUE(std::isfinite(v));
            EXPECT_NEAR(v, 0.5f, 1e-6f);  // filled from 0.5 neighbours
        }
    job.nan = NanPolicy::Black;
    EXPECT_EQ(make_texture(job).replaced, 2u);
    EXPECT_EQ(read_levels(job.output)[0].at(5, 3, 1), 0.0f);
}
