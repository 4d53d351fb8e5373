// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/json.h"

#include "mip/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

using namespace mip;

TEST(Json, ParsesEveryKind)
{
    const Json j = Json::parse(R"( {"a": [1, -2, 3.5, 1e3, true, false, null], "s": "q\"\\\n\u00e9\ud83d\ude00", "o": {}} )");
    const auto& a = j.at("a").as_array();
    ASSERT_EQ(a.size(), 7u);
    EXPECT_EQ(a[0].as_int(), 1);
    EXPECT_EQ(a[1].as_int(), -2);
    EXPECT_DOUBLE_EQ(a[2].as_double(), 3.5);
    EXPECT_DOUBLE_EQ(a[3].as_double(), 1000.0);
    EXPECT_TRUE(a[4].as_bool());
    EXPECT_FALSE(a[5].as_bool());
    EXPECT_TRUE(a[6].is_null());
    EXPECT_EQ(j.at("s").as_string(), "q\"\\\n\xc3\xa9\xf0\x9f\x98\x80");
    EXPECT_TRUE(j.at("o").is_object());
    EXPECT_EQ(j.find("missing"), nullptr);
    EXPECT_THROW(j.at("missing"), Error);
}

TEST(Json, RejectsMalformedText)
{
    for (const char* bad : {"", "{", "[1,]", "{\"a\" 1}", "tru", "\"abc", "01x", "{} extra", "[1 2]", "\"\x01\""})
        EXPECT_THROW(Json::parse(bad), Error) << bad;
}

TEST(Json, RoundTripsExactly)
{
    Json o = Json::object();
    o.set("big", int64_t(9007199254740993));  // not representable as a double
    o.set("third", 1.0 / 3.0);
    o.set("tiny", 5e-324);
    o.set("text", "tab\there");
    o.set("list", Json::Array{Json(1), Json("x"), Json()});
    for (int indent : {-1, 2}) {
        const Json back = Json::parse(o.dump(indent));
        EXPECT_EQ(back.at("big").as_int(), 9007199254740993);
        EXPECT_EQ(back.at("third").as_double(), 1.0 / 3.0);
        EXPECT_EQ(back.at("tiny").as_double(), 5e-324);
        EXPECT_EQ(back.at("text").as_string(), "tab\there");
        EXPECT_EQ(back.at("list").as_array().size(), 3u);
    }
    EXPECT_EQ(Json(std::nan("")).dump(), "null");
    EXPECT_THROW(Json(uint64_t(1) << 63), Error);
}
