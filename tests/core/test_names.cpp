// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/core/filter.h"
#include "mip/core/names.h"
#include "mip/core/nonfinite.h"
#include "mip/core/pixel_type.h"
#include "mip/core/wrap.h"

#include <gtest/gtest.h>

using namespace mip;

TEST(Names, TableNamesMatchInAnyCase)
{
    EXPECT_EQ(parse_filter("Lanczos3"), FilterKind::Lanczos3);
    EXPECT_EQ(parse_filter("CATMULL-ROM"), FilterKind::CatmullRom);
    EXPECT_EQ(parse_wrap("Periodic"), WrapMode::Periodic);
    EXPECT_EQ(parse_pixel_type("HALF"), PixelType::Half);
    EXPECT_EQ(parse_nan_policy("Black"), NanPolicy::Black);
    EXPECT_FALSE(parse_filter("lanczos"));
    EXPECT_FALSE(parse_filter("lanczos3 "));
    EXPECT_TRUE(same_name("sRGB", "srgb"));
    EXPECT_FALSE(same_name("srgb", "srgb2"));
}

TEST(Names, TheNearestNameIsOfferedForASlip)
{
    const std::vector<std::string> options{"--constant-detect", "--opaque-detect", "--monochrome-detect",
                                           "--colorspace", "--colorconfig"};
    EXPECT_EQ(nearest_name("--constant-color-detect", options), "--constant-detect");
    EXPECT_EQ(nearest_name("--colourspace", options), "--colorspace");
    EXPECT_EQ(nearest_name("--colorconfgi", options), "--colorconfig");  // a swap counts once
    EXPECT_EQ(nearest_name("--bogus", options), "");
    EXPECT_EQ(nearest_name("zz", {"srgb", "linear", "raw"}), "");
    const std::vector<std::string> filters = split_names(filter_names());
    EXPECT_EQ(filters.size(), filter_table.size());
    EXPECT_EQ(nearest_name("lanczoz3", filters), "lanczos3");
    EXPECT_EQ(nearest_name("Mitchel", filters), "mitchell");
    EXPECT_EQ(did_you_mean("perodic", split_names(wrap_names())), " (did you mean 'periodic'?)");
    EXPECT_EQ(did_you_mean("xyzzy", split_names(wrap_names())), "");
}
