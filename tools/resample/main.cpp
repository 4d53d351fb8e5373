// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// resample: filtered resizing and supersampling in linear light, for shell
// pipelines, with mipkit's exact filter semantics. The work is in libmip
// (mip/resize.h, mip/compare.h); this file is the command line.

#include "mip/color/color.h"
#include "mip/core/choice.h"
#include "mip/jobs/compare.h"
#include "mip/core/error.h"
#include "mip/core/filter.h"
#include "mip/io/image_io.h"
#include "mip/core/json.h"
#include "mip/core/pixel_type.h"
#include "mip/jobs/resize.h"
#include "mip/jobs/resize_options.h"
#include "mip/version.h"
#include "mip/core/wrap.h"

#include "common/cli.h"
#include "common/option_cli.h"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

namespace {

struct Options {
    std::string input;
    std::string output;
    std::string size;   // WxH
    std::string scale;  // F or FxG
    int64_t width = 0;
    int64_t height = 0;
    mip::ResizeOptions job;  // every option of mip/jobs/resize_options.h
    bool compare = false;
    std::optional<double> time_budget;  // --compare only; default 2 s
    mip::ErrorTarget target;            // --compare only
    bool json = false;
    bool verbose = false;
    bool quiet = false;
};


void add_options(CLI::App& app, Options& o)
{
    app.add_option("input", o.input, "Input image, or - for standard input")->required();
    app.add_option("-o,--output", o.output, "Output image, or - for standard output (with --format)");
    app.add_option("--size", o.size, "Output size WxH");
    app.add_option("--scale", o.scale, "Scale factor F, or FxG per axis (output = round(input x F))");
    app.add_option("--width", o.width, "Output width; the height keeps the aspect");
    app.add_option("--height", o.height, "Output height; the width keeps the aspect");
    mip::cli::add_table_options(app, o.job, mip::resize_option_table());
    app.add_flag("--compare", o.compare,
                 "Resize with every filter, point sampling and supersampling at N = 1, 2, 4, 8, and print each one's "
                 "time and error against a Kaiser-windowed sinc reference (no -o needed)");
    app.add_option("--time-budget", o.time_budget,
                   "With --compare: seconds of timed runs in all, the methods in turn after one untimed run "
                   "each, at least 5 runs each (default 2)")
        ->check(mip::cli::at_least(0, "a number of seconds, 0 or more"));
    mip::cli::add_target_options(app, o.target, "With --compare: ", "");
    app.add_flag("--json", o.json, "With --compare: print JSON on stdout");
    app.add_flag("-v,--verbose", o.verbose, "Say what was written");
    app.add_flag("-q,--quiet", o.quiet, "Print nothing but errors");
}

double parse_factor(const std::string& text)
{
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !(v > 0) || !std::isfinite(v))
        throw mip::UsageError("--scale '" + text + "': expected a positive number");
    return v;
}

int64_t parse_dimension(const std::string& text, const std::string& what)
{
    if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos)
        throw mip::UsageError("--size: " + what + " '" + text + "' is not a positive whole number");
    const long long v = std::atoll(text.c_str());
    if (v <= 0)
        throw mip::UsageError("--size: " + what + " is zero");
    return v;
}

mip::SizeRequest size_request(const Options& o)
{
    mip::SizeRequest r;
    const int given = int(!o.size.empty()) + int(!o.scale.empty()) + int(o.width != 0 || o.height != 0);
    if (given > 1)
        throw mip::UsageError("give one of --size, --scale, or --width/--height");
    if (o.width < 0 || o.height < 0)
        throw mip::UsageError("--width and --height must be positive");
    if (!o.size.empty()) {
        const size_t x = o.size.find_first_of("xX");
        if (x == std::string::npos)
            throw mip::UsageError("--size '" + o.size + "': expected WxH");
        r.width = parse_dimension(o.size.substr(0, x), "width");
        r.height = parse_dimension(o.size.substr(x + 1), "height");
    } else if (!o.scale.empty()) {
        const size_t x = o.scale.find_first_of("xX");
        r.scale_x = parse_factor(o.scale.substr(0, x));
        r.scale_y = x == std::string::npos ? r.scale_x : parse_factor(o.scale.substr(x + 1));
    } else {
        if (o.width > 0 && o.height > 0)
            throw mip::UsageError("--width and --height together: use --size WxH");
        r.width = o.width;
        r.height = o.height;
    }
    return r;
}

// "lanczos3", "point", "supersample 4": the method, as -v reports it.
std::string method_name(const mip::ResampleOptions& r)
{
    switch (r.method) {
    case mip::ResampleMethod::Filter: return std::string(mip::to_string(r.filter));
    case mip::ResampleMethod::Point: return "point";
    case mip::ResampleMethod::Supersample: return "supersample " + std::to_string(r.samples);
    }
    return {};
}

// With a target: 0 when some method meets it, else 1 with one line saying so.
int chosen(const std::vector<mip::CompareRow>& rows, const std::optional<size_t>& choice, const mip::ErrorTarget& target)
{
    if (!target.active() || choice)
        return 0;
    const mip::CompareRow* best = &rows.front();
    for (const mip::CompareRow& r : rows)
        if (r.rmse < best->rmse)
            best = &r;
    return mip::cli::unmet_target("resample", target, best->method, best->rmse);
}

int run_compare(const Options& o)
{
    const mip::SizeRequest request = size_request(o);
    const mip::ColorConfig colors = mip::ColorConfig::load(o.job.colorconfig);
    mip::ReadOptions read{o.job.resample.threads, true};
    read.max_bytes = mip::memory_cap(o.job.max_memory);
    mip::LinearImage image = mip::load_linear(o.input, colors, o.job.colorspace, read);
    const auto [w, h] = mip::target_size(image.pixels.width(), image.pixels.height(), request);
    mip::check_memory_cap(o.input, w, h, image.pixels.channels(), read.max_bytes);
    const mip::ColorSpace& space = image.space;
    mip::CompareOptions options;
    options.wrap_x = o.job.resample.wrap_x;
    options.wrap_y = o.job.resample.wrap_y;
    options.threads = o.job.resample.threads;
    options.timing.budget_seconds = o.time_budget.value_or(2.0);
    const auto rows = mip::compare_methods(image.pixels.view(), w, h, image.alpha_channel, space, colors, options);
    std::vector<mip::Candidate> candidates;
    for (const mip::CompareRow& r : rows)
        candidates.push_back({r.ms, r.rmse, 0.0});
    const std::optional<size_t> choice = mip::cheapest_meeting(candidates, o.target);
    if (o.json) {
        mip::Json out = mip::Json::object();
        out["input"] = o.input;
        out["width"] = image.pixels.width();
        out["height"] = image.pixels.height();
        out["out_width"] = w;
        out["out_height"] = h;
        out["colorspace"] = space.name;
        out["reference"] = "kaiser-windowed sinc, radius 8, beta 8, double precision";
        mip::Json list = mip::Json::array();
        for (const mip::CompareRow& r : rows) {
            mip::Json row = mip::Json::object();
            row["filter"] = r.method;
            row["ms"] = r.ms;
            row["ms_min"] = r.ms_min;
            row["ms_max"] = r.ms_max;
            row["runs"] = r.runs;
            row["rmse"] = r.rmse;
            row["psnr"] = std::isfinite(r.psnr) ? mip::Json(r.psnr) : mip::Json();
            list.push_back(std::move(row));
        }
        out["filters"] = std::move(list);
        if (o.target.active()) {
            mip::Json c = mip::Json::object();
            c["name"] = choice ? mip::Json(rows[*choice].method) : mip::Json();
            if (choice) {
                c["rmse"] = rows[*choice].rmse;
                c["psnr"] = std::isfinite(rows[*choice].psnr) ? mip::Json(rows[*choice].psnr) : mip::Json();
                c["ms"] = rows[*choice].ms;
            }
            c["target"] = o.target.text();
            out["choice"] = std::move(c);
        }
        std::printf("%s\n", out.dump(2).c_str());
        return chosen(rows, choice, o.target);
    }
    std::printf("%s %lldx%lld -> %lldx%lld (%s), against a Kaiser-windowed sinc (radius 8, beta 8) in double\n",
                o.input.c_str(), (long long)image.pixels.width(), (long long)image.pixels.height(), (long long)w,
                (long long)h, space.name.c_str());
    std::printf("%-16s %10s %10s %10s %5s %12s %10s\n", "method", "ms", "ms_min", "ms_max", "runs", "rmse",
                "psnr_db");
    for (const mip::CompareRow& r : rows)
        std::printf("%-16s %10.2f %10.2f %10.2f %5d %12.3e %10.2f\n", r.method.c_str(), r.ms, r.ms_min, r.ms_max,
                    r.runs, r.rmse, r.psnr);
    if (o.target.active())
        std::printf("choice (%s): %s\n", o.target.text().c_str(), choice ? rows[*choice].method.c_str() : "none");
    return chosen(rows, choice, o.target);
}

int run(const Options& o)
{
    if (o.json && !o.compare)
        throw mip::UsageError("--json goes with --compare");
    if ((o.time_budget || o.target.active()) && !o.compare)
        throw mip::UsageError("--time-budget, --target-rmse and --target-psnr go with --compare");
    if (o.compare && !o.output.empty())
        throw mip::UsageError("--compare measures the methods and writes no image: drop -o, or drop --compare to "
                              "write " + o.output);
    if (o.compare)
        return run_compare(o);
    mip::ResizeOptions job = o.job;
    job.input = o.input;
    job.output = o.output;
    job.size = size_request(o);
    const mip::ResizeResult r = mip::resize_file(job);
    if (r.clamped && !o.quiet && o.verbose)
        std::fprintf(stderr, "resample: %llu value%s clamped into the colour range after filtering\n",
                     (unsigned long long)r.clamped, r.clamped == 1 ? "" : "s");
    if (o.verbose && !o.quiet)
        std::fprintf(stderr, "resample: wrote %s: %lldx%lld -> %lldx%lld, %d channel%s, %s, %s, %s\n",
                     o.output.c_str(), (long long)r.in_width, (long long)r.in_height, (long long)r.out_width,
                     (long long)r.out_height, r.channels, r.channels == 1 ? "" : "s",
                     std::string(mip::to_string(r.data_type)).c_str(), r.colorspace.c_str(),
                     method_name(job.resample).c_str());
    return 0;
}

}  // namespace

int main(int argc, char** argv)
{
    CLI::App app("resample: resize images with exact filters in linear light; supersampling; compare filters.",
                 "resample");
    app.set_version_flag("--version", "resample (mipkit) " MIP_VERSION_STRING);
    Options options;
    add_options(app, options);
    return mip::cli::main(app, argc, argv, [&] { return run(options); });
}
