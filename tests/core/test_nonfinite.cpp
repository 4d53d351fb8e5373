// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// Non-finite values found and replaced in float images.

#include "mip/core/error.h"
#include "mip/core/nonfinite.h"
#include "job_util.h"
#include "test_util.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <limits>

using namespace mip;
using namespace jobtest;

TEST(NonFinite, NonFiniteScanAndReplace)
{
    Image img(3, 3, 1);
    for (size_t i = 0; i < 9; ++i)
        img.data()[i] = float(i);
    img.at(1, 1, 0) = std::numeric_limits<float>::quiet_NaN();
    img.at(2, 2, 0) = std::numeric_limits<float>::infinity();
    const NonFiniteScan scan = scan_nonfinite(img.view(), 2);
    EXPECT_EQ(scan.count, 2u);
    EXPECT_EQ(scan.first_x, 1);
    EXPECT_EQ(scan.first_y, 1);
    Image fill = img;
    EXPECT_EQ(replace_nonfinite(fill.view(), NanPolicy::Fill, 2), 2u);
    // Centre: finite neighbours 0 1 2 3 5 6 7 (8 is Inf) -> mean 24/7.
    EXPECT_FLOAT_EQ(fill.at(1, 1, 0), 24.0f / 7.0f);
    // Corner (2,2): neighbours (1,1) NaN, (2,1)=5, (1,2)=7 -> 6.
    EXPECT_FLOAT_EQ(fill.at(2, 2, 0), 6.0f);
    Image black = img;
    EXPECT_EQ(replace_nonfinite(black.view(), NanPolicy::Black, 1), 2u);
    EXPECT_EQ(black.at(1, 1, 0), 0.0f);
}
