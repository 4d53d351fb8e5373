// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// mkmip's option table: the recorded options string keeps the text earlier
// versions wrote (so hashes and -u decisions carry over), every row's value
// is checked and named as the caller spells it, and help, defaults and names
// agree with the job's own defaults.

#include "mip/core/error.h"
#include "mip/jobs/texture_options.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>

using namespace mip;

namespace {

const TextureOption& row(std::string_view python)
{
    const TextureOption* option = find_texture_option(python);
    EXPECT_NE(option, nullptr) << python;
    return *option;
}

std::string usage_error(MakeTextureOptions& o, std::string_view python, const OptionValue& v, OptionSpelling s)
{
    try {
        set_option(o, row(python), v, s);
    } catch (const UsageError& e) {
        return e.what();
    }
    return "no error";
}

}  // namespace

TEST(TextureOptions, RecordedStringIsTheOneEarlierVersionsWrote)
{
    // The text mipkit 0.x wrote into every file's mipkit:options (see the
    // committed corpus in tests/fuzz/corpus/texture), field for field.
    MakeTextureOptions o;
    EXPECT_EQ(recorded_options(o, "srgb", PixelType::UInt8),
              "filter=box,swrap=clamp,twrap=clamp,tile=64x64,type=uint8,compression=zip,colorspace=srgb,mipmap=1,"
              "nan=error,coverage=none,normal=0,detect=");
    o.filter = FilterKind::Lanczos3;
    o.wrap_s = WrapMode::Periodic;
    o.wrap_t = WrapMode::Mirror;
    o.tile_width = 32;
    o.tile_height = 16;
    o.compression = "lzw";
    o.mipmap = false;
    o.nan = NanPolicy::Fill;
    o.alpha_coverage = 0.3f;
    o.normal_map = true;
    o.opaque_detect = o.monochrome_detect = true;
    o.threads = 3;        // not recorded: the bytes do not depend on it
    o.update = true;      // nor on these
    o.max_memory = 1 << 20;
    o.colorconfig = "x.ocio";
    EXPECT_EQ(recorded_options(o, "ACES - ACEScg", PixelType::Half),
              "filter=lanczos3,swrap=periodic,twrap=mirror,tile=32x16,type=half,compression=lzw,"
              "colorspace=ACES_-_ACEScg,mipmap=0,nan=fill,coverage=0.300000012,normal=1,detect=om");
    o.constant_detect = true;
    o.opaque_detect = false;
    EXPECT_NE(recorded_options(o, "srgb", PixelType::UInt8).find(",detect=cm"), std::string::npos);
}

TEST(TextureOptions, ValuesAreCheckedAndNamedAsSpelled)
{
    MakeTextureOptions o;
    EXPECT_EQ(usage_error(o, "tile", std::pair<int64_t, int64_t>(0, 64), OptionSpelling::Cli),
              "--tile: '0' is not a positive number");
    EXPECT_EQ(usage_error(o, "tile", std::pair<int64_t, int64_t>(64, -2), OptionSpelling::Python),
              "tile: '-2' is not a positive number");
    EXPECT_EQ(usage_error(o, "threads", int64_t(-3), OptionSpelling::Cli), "--threads: '-3' is not 0 (all cores) or more");
    EXPECT_EQ(usage_error(o, "alpha_coverage", 0.0, OptionSpelling::Python),
              "alpha_coverage: '0' is not a threshold in (0, 1]");
    EXPECT_EQ(usage_error(o, "max_memory", std::string("lots"), OptionSpelling::Cli),
              "--max-memory: not a size: 'lots' (such as 8G or 512M)");
    EXPECT_EQ(usage_error(o, "data_type", std::string("int8"), OptionSpelling::Cli).rfind("-d", 0), std::string::npos);
    EXPECT_EQ(usage_error(o, "data_type", std::string("int8"), OptionSpelling::Cli).rfind("--data-type: unknown data type 'int8'", 0), 0u);
    EXPECT_NE(usage_error(o, "filter", std::string("lanczso3"), OptionSpelling::Python).find("did you mean 'lanczos3'"),
              std::string::npos);
    EXPECT_EQ(usage_error(o, "mipmap", std::string("yes"), OptionSpelling::Python), "mipmap: expected True or False");
    // Whole numbers serve as numbers; names in any case.
    EXPECT_EQ(usage_error(o, "alpha_coverage", int64_t(1), OptionSpelling::Python), "no error");
    EXPECT_EQ(*o.alpha_coverage, 1.0f);
    EXPECT_EQ(usage_error(o, "filter", std::string("Mitchell"), OptionSpelling::Cli), "no error");
    EXPECT_EQ(o.filter, FilterKind::Mitchell);

    // validate() asks the same rows of options set directly in C++.
    MakeTextureOptions direct;
    direct.input = "in.png";
    direct.output = "out.tx";
    direct.alpha_coverage = 1.5f;
    try {
        validate(direct, OptionSpelling::Python);
        ADD_FAILURE() << "validate accepted alpha_coverage 1.5";
    } catch (const UsageError& e) {
        EXPECT_STREQ(e.what(), "alpha_coverage: '1.5' is not a threshold in (0, 1]");
    }
}

TEST(TextureOptions, WrapIsOverriddenPerAxisInTableOrder)
{
    MakeTextureOptions o;
    for (const TextureOption& option : texture_option_table()) {
        if (option.python == "wrap")
            set_option(o, option, std::string("mirror"), OptionSpelling::Cli);
        if (option.python == "twrap")
            set_option(o, option, std::string("periodic"), OptionSpelling::Cli);
    }
    EXPECT_EQ(o.wrap_s, WrapMode::Mirror);
    EXPECT_EQ(o.wrap_t, WrapMode::Periodic);
}

TEST(TextureOptions, NamesHelpAndDefaultsAgree)
{
    std::set<std::string> python, cli;
    const MakeTextureOptions fresh;
    for (const TextureOption& option : texture_option_table()) {
        EXPECT_TRUE(python.insert(std::string(option.python)).second) << option.python;
        EXPECT_TRUE(cli.insert(option_name(option, OptionSpelling::Cli)).second) << option.cli;
        // The flag is the keyword with dashes (a negated flag: "no" before it).
        std::string dashed = "--" + std::string(option.cli_negates ? "no" : "") + std::string(option.python);
        for (char& c : dashed)
            if (c == '_')
                c = option.cli_negates ? '\0' : '-';
        dashed.erase(std::remove(dashed.begin(), dashed.end(), '\0'), dashed.end());
        EXPECT_EQ(option_name(option, OptionSpelling::Cli), dashed);
        // No {keyword} left unresolved; the help names other options as spelled.
        for (OptionSpelling s : {OptionSpelling::Cli, OptionSpelling::Python})
            EXPECT_EQ(option_help(option, s).find('{'), std::string::npos) << option.python;
        // Where a fresh job holds a name or count, the help gives it as the default.
        const auto value = option.get(fresh);
        if (value && option.kind != OptionKind::Flag) {
            EXPECT_NE(option.help.find("(default " + option_value_text(*value) + ")"), std::string::npos)
                << option.python << ": " << option.help;
        }
        // Setting the default back changes nothing that is recorded.
        if (value) {
            MakeTextureOptions again;
            set_option(again, option, *value, OptionSpelling::Python);
            EXPECT_EQ(recorded_options(again, "srgb", PixelType::UInt8), recorded_options(fresh, "srgb", PixelType::UInt8));
        }
    }
    EXPECT_EQ(option_help(row("swrap"), OptionSpelling::Cli), "Wrap mode of the horizontal axis (default: that of --wrap)");
    EXPECT_EQ(option_help(row("swrap"), OptionSpelling::Python), "Wrap mode of the horizontal axis (default: that of wrap)");
    EXPECT_EQ(option_name(row("data_type"), OptionSpelling::Cli), "--data-type");
}
