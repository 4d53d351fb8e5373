// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// mkmip: image in, tiled MIP-mapped texture out. All the work is in libmip
// (mip/make_texture.h); this file is the command line.

#include "mip/core/error.h"
#include "mip/core/filter.h"
#include "mip/jobs/batch.h"
#include "mip/jobs/make_texture.h"
#include "mip/core/pixel_type.h"
#include "mip/texture/texture_writer.h"
#include "mip/version.h"
#include "mip/core/json.h"
#include "mip/core/nonfinite.h"
#include "mip/core/wrap.h"

#include "common/cli.h"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <unistd.h>
#include <string>
#include <vector>

namespace {

struct Options {
    std::vector<std::string> inputs;
    std::string output;
    std::string format;  // batch: tx or exr
    std::string relative_to;  // batch: mirror the tree below this directory
    std::string filter = "box";
    std::string wrap;  // both axes; --swrap/--twrap override
    std::string swrap;
    std::string twrap;
    std::vector<int> tile{64, 64};
    std::string data_type;  // empty: the input's
    std::string compression = "zip";
    std::string colorspace;
    std::string colorconfig;
    bool nomipmap = false;
    std::string nan = "error";
    float alpha_coverage = -1;
    bool normal_map = false;
    bool constant_detect = false;
    bool opaque_detect = false;
    bool monochrome_detect = false;
    bool update = false;
    bool keep_mtime = false;
    std::string depfile;
    bool json = false;
    int threads = 0;
    int64_t max_memory = 0;
    bool verbose = false;
    bool quiet = false;
};

std::string filter_help()
{
    std::string text = "Downsampling filter (default box):" + mip::filter_list_text();
    return text;
}

void add_options(CLI::App& app, Options& o)
{
    const auto wraps = mip::cli::table_check(mip::parse_wrap, mip::wrap_names(), "wrap mode");
    app.add_option("inputs", o.inputs, "Input image(s), any format OpenImageIO reads")->required();
    app.add_option("-o,--output", o.output,
                   "Output texture: .tx/.tif/.tiff (tiled TIFF) or .exr (tiled OpenEXR); with several inputs, "
                   "or ending in /, a directory that gets one NAME.tx (or NAME.exr) per input")
        ->required();
    app.add_option("--format", o.format, "Batch outputs: tx or exr (default tx)")
        ->check(CLI::IsMember({"tx", "exr"}));
    app.add_option("--relative-to", o.relative_to,
                   "Batch outputs mirror the source tree below SRC: SRC/a/b/x.png becomes DIR/a/b/x.tx "
                   "(default: DIR/x.tx, by base name)")
        ->type_name("SRC");
    app.add_option("--filter", o.filter, filter_help())
        ->check(mip::cli::table_check(mip::parse_filter, mip::filter_names(), "filter"));
    app.add_option("--wrap", o.wrap,
                   "Wrap mode of both axes, used when filtering and recorded in the file: " +
                       mip::wrap_names() + " (default clamp)")
        ->check(wraps);
    app.add_option("--swrap", o.swrap, "Wrap mode of the horizontal axis (default: --wrap)")->check(wraps);
    app.add_option("--twrap", o.twrap, "Wrap mode of the vertical axis (default: --wrap)")->check(wraps);
    app.add_option("--tile", o.tile, "Tile width and height (default 64 64)")
        ->expected(2)
        ->check(mip::cli::positive());
    app.add_option("-d,--data-type", o.data_type,
                   "Output data type: " + mip::pixel_type_names() +
                       " (default: the input's; half for .exr from 8/16-bit input)")
        ->check(mip::cli::table_check(mip::parse_pixel_type, mip::pixel_type_names(), "data type"));
    std::string compressions;
    for (const mip::FileFormatInfo& f : mip::file_format_table)
        compressions += "\n  " + std::string(f.name) + ": " + std::string(f.compressions);
    app.add_option("--compression", o.compression, "Tile compression (default zip):" + compressions);
    app.add_option("--colorspace", o.colorspace,
                   "Colour space of the input: srgb, linear, raw, or a name in the OCIO config "
                   "(default: the file's tag; else srgb for 8/16-bit, linear for half/float)");
    app.add_option("--colorconfig", o.colorconfig,
                   "OpenColorIO config file (default: $OCIO, else mipkit's built-in config)");
    app.add_flag("--nomipmap", o.nomipmap, "Write level 0 only (tiled, no MIP levels)");
    std::string nans;
    for (const mip::NanPolicyInfo& n : mip::nan_policy_table)
        nans += "\n  " + std::string(n.name) + ": " + std::string(n.description);
    app.add_option("--nan", o.nan, "NaN and Inf in the input (default error):" + nans)
        ->check(mip::cli::table_check(mip::parse_nan_policy, mip::nan_policy_names(), "NaN policy"));
    app.add_option("--alpha-coverage", o.alpha_coverage,
                   "Scale each level's alpha so the fraction of texels with alpha >= T matches level 0's "
                   "(alpha-tested foliage and fences keep their density)")
        ->check(mip::cli::number_in(0, 1, true, "a threshold in (0, 1]"));
    app.add_flag("--normal-map", o.normal_map,
                 "RGB are unit vectors ((n+1)/2 in integer files, signed in float files): filtered as vectors "
                 "and renormalised in every level; no colour transfer");
    app.add_flag("--constant-detect", o.constant_detect,
                 "A constant image becomes one small level with oiio:ConstantColor");
    app.add_flag("--opaque-detect", o.opaque_detect, "Drop an alpha channel that is 1 everywhere");
    app.add_flag("--monochrome-detect", o.monochrome_detect, "Write an image whose R = G = B as one channel");
    app.add_flag("-u,--update", o.update,
                 "Skip a conversion whose output records the same hash of input pixels, options and "
                 "mipkit version (file times are never compared); a skipped output older than its newest "
                 "input takes that input's modification time, so make sees it current");
    app.add_flag("--keep-mtime", o.keep_mtime,
                 "With -u, leave a skipped output's modification time as it is (for ninja's restat = 1)");
    app.add_option("--depfile", o.depfile,
                   "Write a make-syntax dependency file: the output and the files it depends on");
    app.add_flag("--json", o.json, "Describe every file as one JSON document on stdout");
    app.add_option("--threads", o.threads, "Worker threads, 0 = all cores (default 0)")
        ->check(mip::cli::at_least(0, "0 (all cores) or more"));
    mip::cli::add_memory_cap_option(app, o.max_memory);
    app.add_flag("-v,--verbose", o.verbose, "Say what was written or found up to date");
    app.add_flag("-q,--quiet", o.quiet, "No progress line and no messages but errors");
}

mip::WrapMode wrap_of(const std::string& axis, const std::string& both)
{
    const std::string& name = !axis.empty() ? axis : both;
    return name.empty() ? mip::WrapMode::Clamp : *mip::parse_wrap(name);
}

mip::MakeTextureOptions job_options(const Options& o)
{
    mip::MakeTextureOptions job;
    job.filter = *mip::parse_filter(o.filter);
    job.wrap_s = wrap_of(o.swrap, o.wrap);
    job.wrap_t = wrap_of(o.twrap, o.wrap);
    job.tile_width = o.tile[0];
    job.tile_height = o.tile[1];
    if (!o.data_type.empty())
        job.data_type = mip::parse_pixel_type(o.data_type);
    job.compression = o.compression;
    job.colorspace = o.colorspace;
    job.colorconfig = o.colorconfig;
    job.mipmap = !o.nomipmap;
    job.nan = *mip::parse_nan_policy(o.nan);
    if (o.alpha_coverage >= 0)
        job.alpha_coverage = o.alpha_coverage;
    job.normal_map = o.normal_map;
    job.constant_detect = o.constant_detect;
    job.opaque_detect = o.opaque_detect;
    job.monochrome_detect = o.monochrome_detect;
    job.update = o.update;
    job.keep_mtime = o.keep_mtime;
    job.threads = o.threads;
    job.max_memory = o.max_memory;
    return job;
}

// With several inputs, or -o DIR/ or an existing directory, the outputs are
// DIR/NAME.tx.
bool is_batch(const Options& o)
{
    std::error_code ec;
    return o.inputs.size() > 1 || (!o.output.empty() && o.output.back() == '/') ||
           std::filesystem::is_directory(o.output, ec);
}

// One job per input (a batch: DIR/NAME.tx, mip/jobs/batch.h). A batch's
// directory need not exist yet: run() makes it once every job is valid.
std::vector<mip::MakeTextureOptions> plan_jobs(const Options& o)
{
    if (is_batch(o))
        return mip::batch_jobs(o.inputs, o.output, o.format, job_options(o), o.relative_to);
    if (!o.format.empty() || !o.relative_to.empty())
        throw mip::UsageError(std::string(o.format.empty() ? "--relative-to" : "--format") +
                              " names batch outputs; a single output's path is given by -o");
    mip::MakeTextureOptions job = job_options(o);
    job.input = o.inputs.front();
    job.output = o.output;
    mip::validate(job);
    return {job};
}

// A progress line on a terminal, for work that takes more than about a second.
class Progress {
public:
    explicit Progress(bool enabled) : m_enabled(enabled && isatty(STDERR_FILENO)) {}
    ~Progress() { clear(); }
    void update(double fraction, std::string_view what)
    {
        if (!m_enabled)
            return;
        std::lock_guard lock(m_mutex);
        const double elapsed = std::chrono::duration<double>(Clock::now() - m_start).count();
        if (elapsed < 1.0)
            return;
        std::fprintf(stderr, "\rmkmip: %3d%% %-30.30s", int(100 * fraction), std::string(what).c_str());
        std::fflush(stderr);
        m_shown = true;
    }
    void clear()
    {
        std::lock_guard lock(m_mutex);
        if (m_shown) {
            std::fprintf(stderr, "\r%50s\r", "");
            m_shown = false;
        }
    }

private:
    using Clock = std::chrono::steady_clock;
    bool m_enabled;
    bool m_shown = false;
    Clock::time_point m_start = Clock::now();
    std::mutex m_mutex;
};

std::string summary(const mip::MakeTextureResult& r)
{
    const auto& [w, h] = r.level_sizes.front();
    char line[512];
    std::snprintf(line, sizeof line, "%lldx%lld, %zu level%s, %d channel%s, %s, %s, %s filter", (long long)w,
                  (long long)h, r.level_sizes.size(), r.level_sizes.size() == 1 ? "" : "s", r.channels,
                  r.channels == 1 ? "" : "s", std::string(mip::to_string(r.data_type)).c_str(), r.colorspace.c_str(),
                  r.filter.c_str());
    std::string text = line;
    if (r.replaced)
        text += ", " + std::to_string(r.replaced) + " non-finite value" + (r.replaced == 1 ? "" : "s") + " replaced";
    if (r.clamped)
        text += ", " + std::to_string(r.clamped) + " value" + (r.clamped == 1 ? "" : "s") + " clamped";
    for (const std::string& d : r.detected)
        text += ", " + d;
    return text;
}

int run(const Options& o)
{
    std::vector<mip::MakeTextureOptions> jobs = plan_jobs(o);
    if (is_batch(o))
        mip::make_output_directory(o.output);
    Progress progress(!o.quiet);
    std::vector<double> done(jobs.size(), 0.0);
    std::mutex done_mutex;
    for (size_t i = 0; i < jobs.size(); ++i)
        jobs[i].progress = [&, i](double fraction, std::string_view phase) {
            double total = 0;
            {
                std::lock_guard lock(done_mutex);
                done[i] = fraction;
                for (double d : done)
                    total += d;
            }
            progress.update(total / double(done.size()),
                            jobs.size() == 1 ? std::string(phase) : std::to_string(jobs.size()) + " files");
        };
    const mip::BatchResult batch = jobs.size() == 1 ? [&] {
        mip::BatchResult one;
        one.results.resize(1);
        one.errors.resize(1);
        try {
            one.results[0] = mip::make_texture(jobs[0]);
        } catch (const mip::UsageError&) {
            throw;
        } catch (const mip::Error& e) {
            one.errors[0] = e.what();
        }
        return one;
    }() : mip::make_textures(jobs, o.threads);
    progress.clear();

    int failed = 0;
    mip::Json files = mip::Json::array();
    std::vector<std::pair<std::string, std::vector<std::string>>> rules;
    for (size_t i = 0; i < jobs.size(); ++i) {
        if (!batch.errors[i].empty()) {
            ++failed;
            std::fprintf(stderr, "mkmip: %s\n", batch.errors[i].c_str());
            files.push_back(mip::describe_failure(jobs[i], batch.errors[i]));
            continue;
        }
        const mip::MakeTextureResult& r = batch.results[i];
        if (o.verbose && !o.quiet) {
            if (r.skipped)
                std::fprintf(stderr, "mkmip: %s: up to date\n", r.output.c_str());
            else
                std::fprintf(stderr, "mkmip: wrote %s: %s\n", r.output.c_str(), summary(r).c_str());
        }
        rules.emplace_back(r.output, r.dependencies);
        files.push_back(mip::describe(r));
    }
    if (!o.depfile.empty() && !rules.empty())
        mip::write_depfile(o.depfile, rules);
    if (o.json) {
        mip::Json doc = mip::Json::object();
        doc["files"] = std::move(files);
        doc["failed"] = failed;
        doc["peak_memory_bytes"] = mip::peak_memory_bytes();
        std::printf("%s\n", doc.dump(2).c_str());
    }
    return failed ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv)
{
    CLI::App app("mkmip: make a tiled, MIP-mapped texture (TIFF or OpenEXR) from an image, "
                 "filtering in linear light.",
                 "mkmip");
    app.set_version_flag("--version", "mkmip (mipkit) " MIP_VERSION_STRING);
    Options options;
    add_options(app, options);
    return mip::cli::main(app, argc, argv, [&] { return run(options); });
}
