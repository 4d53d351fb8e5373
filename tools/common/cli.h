// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// What every mipkit tool's command line shares: CLI11 checks backed by libmip's
// enum tables, and one main loop that maps errors to exit statuses (0 ok, 1 a
// failed job, 2 a usage error) with one line "tool: message" on stderr.

#include "mip/core/choice.h"
#include "mip/core/error.h"
#include "mip/core/names.h"
#include "mip/io/memory_cap.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

namespace mip::cli {

// Accepts a value when parse(value) is true (a std::optional or a bool).
template <class Parse>
CLI::Validator table_check(Parse parse, std::string names, std::string what)
{
    return CLI::Validator(
        [parse, names, what](std::string& value) -> std::string {
            if (parse(value))
                return {};
            return "unknown " + what + " '" + value + "' (one of: " + names + ")" +
                   mip::did_you_mean(value, mip::split_names(names));
        },
        "", what);
}

// A number in [low, high] ((low, high] when low_open), said in words when it
// is not: "--threads: '-1' is not 0 (all cores) or more" (CLI11's own checks
// print the range's bounds to 300 digits).
inline CLI::Validator number_in(double low, double high, bool low_open, std::string wanted)
{
    return CLI::Validator(
        [=](std::string& value) -> std::string {
            double v = 0;
            if (!CLI::detail::lexical_cast(value, v) || !(low_open ? v > low : v >= low) || !(v <= high))
                return "'" + value + "' is not " + wanted;
            return {};
        },
        "", wanted);
}
inline CLI::Validator at_least(double low, std::string wanted) { return number_in(low, HUGE_VAL, false, wanted); }
inline CLI::Validator positive(std::string wanted = "a positive number")
{
    return number_in(0, HUGE_VAL, true, wanted);
}

// --max-memory SIZE into `bytes` (0 when not given: the library's default cap).
inline CLI::Option* add_memory_cap_option(CLI::App& app, int64_t& bytes)
{
    CLI::Option* option = app.add_option_function<std::string>(
        "--max-memory", [&bytes](const std::string& value) { bytes = *mip::parse_byte_size(value); },
        mip::memory_cap_help());
    option->type_name("SIZE");
    option->check(CLI::Validator(
        [](std::string& value) -> std::string {
            return mip::parse_byte_size(value) ? std::string() : "not a size: '" + value + "' (such as 8G or 512M)";
        },
        "", "size"));
    return option;
}

// --target-rmse E and --target-psnr DB into `target` (mip/core/choice.h);
// `scope` opens each help text ("With --compare: "), `over` says what the
// choice is made over.
inline void add_target_options(CLI::App& app, mip::ErrorTarget& target, const std::string& scope,
                               const std::string& over)
{
    app.add_option("--target-rmse", target.rmse,
                   scope + "print the method with the lowest median time whose rmse is at most E" + over +
                       "; exit 1 when no method meets it")
        ->type_name("E")
        ->check(positive());
    app.add_option("--target-psnr", target.psnr, scope + "as --target-rmse, for a PSNR of at least DB (peak 1)")
        ->type_name("DB");
}

// No method met the target: one line naming the most accurate, exit status 1.
inline int unmet_target(const std::string& tool, const mip::ErrorTarget& target, const std::string& best,
                        double best_rmse)
{
    std::fprintf(stderr, "%s: no method meets %s (the most accurate, %s, has rmse %.3e)\n", tool.c_str(),
                 target.text().c_str(), best.c_str(), best_rmse);
    return 1;
}

// " (did you mean --NAME?)" for the first argument of argv that looks like a
// long option app does not have, when one of app's is near it.
inline std::string option_suggestion(const CLI::App& app, int argc, char** argv)
{
    std::vector<std::string> names;
    for (const CLI::Option* option : app.get_options())
        for (const std::string& n : option->get_lnames())
            names.push_back("--" + n);
    for (int i = 1; i < argc; ++i) {
        std::string arg = argv[i];
        if (arg == "--")
            break;
        if (arg.rfind("--", 0) != 0)
            continue;
        arg = arg.substr(0, arg.find('='));
        if (std::find(names.begin(), names.end(), arg) != names.end())
            continue;
        const std::string near = mip::nearest_name(arg, names);
        return near.empty() ? std::string() : " (did you mean " + near + "?)";
    }
    return {};
}

// Parses argv into the options already added to app, then calls run().
template <class Run>
int main(CLI::App& app, int argc, char** argv, Run run)
{
    const std::string tool = app.get_name();
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ExtrasError& e) {
        std::fprintf(stderr, "%s: %s%s (see %s --help)\n", tool.c_str(), e.what(),
                     option_suggestion(app, argc, argv).c_str(), tool.c_str());
        return 2;
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "%s: %s (see %s --help)\n", tool.c_str(), e.what(), tool.c_str());
        return 2;
    }
    try {
        return run();
    } catch (const mip::UsageError& e) {
        std::fprintf(stderr, "%s: %s\n", tool.c_str(), e.what());
        return 2;
    } catch (const mip::Error& e) {
        std::fprintf(stderr, "%s: %s\n", tool.c_str(), e.what());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: %s\n", tool.c_str(), e.what());
        return 1;
    }
}

}  // namespace mip::cli
