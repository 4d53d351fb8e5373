// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// The option tables (mkmip's and resample's): the recorded options string keeps the text earlier
// versions wrote (so hashes and -u decisions carry over), every row's value
// is checked and named as the caller spells it, and help, defaults and names
// agree with the job's own defaults.

#include "mip/core/error.h"
#include "mip/jobs/resize_options.h"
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
            EXPECT_EQ(option_help(option, texture_option_table(), s).find('{'), std::string::npos) << option.python;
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
    EXPECT_EQ(option_help(row("swrap"), texture_option_table(), OptionSpelling::Cli), "Wrap mode of the horizontal axis (default: that of --wrap)");
    EXPECT_EQ(option_help(row("swrap"), texture_option_table(), OptionSpelling::Python), "Wrap mode of the horizontal axis (default: that of wrap)");
    EXPECT_EQ(option_name(row("data_type"), OptionSpelling::Cli), "--data-type");
}

// Both tables: one row per name, flags spelt as the keywords are, every
// {keyword} in the help resolved, and a fresh job's value given in the help
// as the default.
template <class Job>
void check_table(const std::vector<OptionRow<Job>>& table)
{
    std::set<std::string> names;
    const Job fresh;
    for (const OptionRow<Job>& row : table) {
        const std::string flag = option_name(row, OptionSpelling::Cli);
        EXPECT_TRUE(names.insert(flag).second) << flag;
        EXPECT_EQ(flag.rfind("--", 0), 0u) << flag;
        for (OptionSpelling s : {OptionSpelling::Cli, OptionSpelling::Python})
            EXPECT_EQ(option_help(row, table, s).find('{'), std::string::npos) << flag;
        const auto value = row.get(fresh);
        if (value && row.kind != OptionKind::Flag) {
            EXPECT_NE(row.help.find("(default " + option_value_text(*value) + ")"), std::string::npos)
                << flag << ": " << row.help;
        }
        if (row.kind == OptionKind::Choice) {
            EXPECT_NE(row.names, nullptr) << flag;
        }
    }
}

TEST(ResizeOptions, TheTableDrivesTheToolAndItsChecks)
{
    check_table(resize_option_table());
    check_table(texture_option_table());
    ResizeOptions o;
    EXPECT_EQ(std::get<std::string>(*find_resize_option("filter")->get(o)), "lanczos3");
    // A filter, then supersampling, which replaces it (table order: filter first).
    set_option(o, *find_resize_option("filter"), std::string("point"), OptionSpelling::Cli);
    EXPECT_EQ(o.resample.method, ResampleMethod::Point);
    set_option(o, *find_resize_option("supersample"), int64_t(4), OptionSpelling::Cli);
    EXPECT_EQ(o.resample.method, ResampleMethod::Supersample);
    EXPECT_EQ(o.resample.samples, 4);
    try {
        set_option(o, *find_resize_option("supersample"), int64_t(0), OptionSpelling::Python);
        ADD_FAILURE() << "supersample 0 accepted";
    } catch (const UsageError& e) {
        EXPECT_STREQ(e.what(), "supersample: '0' is not a positive number");
    }
    try {
        set_option(o, *find_resize_option("filter"), std::string("sinc"), OptionSpelling::Cli);
        ADD_FAILURE() << "filter sinc accepted";
    } catch (const UsageError& e) {
        EXPECT_EQ(std::string(e.what()).rfind("--filter: unknown filter 'sinc' (one of: box, ", 0), 0u) << e.what();
    }
    // The output file's options are the tool's alone: found by flag, no keyword.
    const ResizeOption* format = find_resize_option("format");
    ASSERT_NE(format, nullptr);
    EXPECT_TRUE(format->python.empty());
    EXPECT_EQ(option_name(*format, OptionSpelling::Python), "--format");
    // resize_file asks the rows of options set in C++.
    ResizeOptions direct;
    direct.input = "in.png";
    direct.output = "out.png";
    direct.resample.threads = -2;
    try {
        resize_file(direct);
        ADD_FAILURE() << "threads -2 accepted";
    } catch (const UsageError& e) {
        EXPECT_STREQ(e.what(), "--threads: '-2' is not 0 (all cores) or more");
    }
}
