// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// What mipkit's reports rely on from mip/json.h (nlohmann-json's
// ordered_json): keys in insertion order, numbers that read back exactly,
// non-finite values as null, and parse errors as one mip::Error.

#include "mip/core/json.h"

#include "mip/core/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>

using namespace mip;

TEST(Json, KeysKeepTheirInsertionOrder)
{
    Json o = Json::object();
    o["zeta"] = 1;
    o["alpha"] = 2;
    o["mid"] = 3;
    EXPECT_EQ(o.dump(), R"({"zeta":1,"alpha":2,"mid":3})");
    // Pretty printing as the tools print: two spaces, one member a line.
    EXPECT_EQ(Json::object({{"a", Json::array({1, 2})}}).dump(2), "{\n  \"a\": [\n    1,\n    2\n  ]\n}");
}

TEST(Json, NumbersReadBackExactly)
{
    Json o = Json::object();
    o["big"] = int64_t(9007199254740993);  // not representable as a double
    o["unsigned"] = uint64_t(1) << 63;      // not representable as an int64_t
    o["third"] = 1.0 / 3.0;
    o["tiny"] = 5e-324;
    o["whole"] = 2.0;
    o["text"] = "tab\there";
    for (int indent : {-1, 2}) {
        const Json back = parse_json(o.dump(indent));
        EXPECT_EQ(back.at("big").get<int64_t>(), 9007199254740993);
        EXPECT_EQ(back.at("unsigned").get<uint64_t>(), uint64_t(1) << 63);
        EXPECT_EQ(back.at("third").get<double>(), 1.0 / 3.0);
        EXPECT_EQ(back.at("tiny").get<double>(), 5e-324);
        EXPECT_TRUE(back.at("whole").is_number_float());  // a double stays a double
        EXPECT_EQ(back.at("text").get<std::string>(), "tab\there");
    }
    EXPECT_EQ(Json(std::nan("")).dump(), "null");
    EXPECT_EQ(Json(INFINITY).dump(), "null");
}

TEST(Json, MalformedTextIsOneErrorWithItsPlace)
{
    for (const char* bad : {"", "{", "[1,]", "{\"a\" 1}", "tru", "\"abc", "01x", "{} extra", "[1 2]", "\"\x01\""}) {
        try {
            parse_json(bad);
            ADD_FAILURE() << bad << " parsed";
        } catch (const Error& e) {
            const std::string what = e.what();
            EXPECT_EQ(what.rfind("JSON: ", 0), 0u) << what;
            EXPECT_NE(what.find("line 1, column"), std::string::npos) << what;
            EXPECT_EQ(what.find('\n'), std::string::npos) << what;
            EXPECT_EQ(what.find("[json.exception"), std::string::npos) << what;
        }
    }
}
