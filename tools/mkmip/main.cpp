// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// mkmip: image in, tiled MIP-mapped texture out. All the work is in libmip
// (mip/make_texture.h); this file is the command line.

#include "mip/core/error.h"
#include "mip/jobs/batch.h"
#include "mip/jobs/udim_set.h"
#include "mip/jobs/make_texture.h"
#include "mip/jobs/texture_options.h"
#include "mip/version.h"
#include "mip/core/json.h"

#include "common/cli.h"
#include "maketx_spellings.h"
#include "common/option_cli.h"

#include <CLI/CLI.hpp>

#include <chrono>
#include <algorithm>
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
    std::string format;  // batch: tx, exr, dds or ktx2
    std::string relative_to;  // batch: mirror the tree below this directory
    bool udim = false;        // the inputs are one UDIM set
    mip::MakeTextureOptions job;  // every option of mip/jobs/texture_options.h
    std::string depfile;
    bool json = false;
    bool verbose = false;
    bool quiet = false;
};

void add_options(CLI::App& app, Options& o)
{
    app.add_option("inputs", o.inputs, "Input image(s), any format OpenImageIO reads")->required();
    app.add_option("-o,--output", o.output,
                   "Output texture: .tx/.tif/.tiff (tiled TIFF), .exr (tiled OpenEXR), .dds or .ktx2 (GPU blocks); with several inputs, "
                   "or ending in /, a directory that gets one NAME.tx (or NAME.exr, .dds, .ktx2: --format) per input")
        ->required();
    app.add_option("--format", o.format, "Batch outputs: tx, exr, dds or ktx2 (default tx)")
        ->check(CLI::IsMember({"tx", "exr", "dds", "ktx2"}));
    app.add_option("--relative-to", o.relative_to,
                   "Batch outputs mirror the source tree below SRC: SRC/a/b/x.png becomes DIR/a/b/x.tx "
                   "(default: DIR/x.tx, by base name)")
        ->type_name("SRC");
    app.add_flag("--udim", o.udim,
                 "The inputs are the tiles of one UDIM set, each named by its number (tex.1001.png), filtered as "
                 "one surface; an input with <UDIM> in its name (tex.<UDIM>.png) names every such file and implies "
                 "it. Outputs: -o DIR/ (NAME.1001.tx ...) or -o with <UDIM> (out/tex.<UDIM>.exr)");
    mip::cli::add_table_options(app, o.job, mip::texture_option_table());
    mkmip::add_maketx_spellings(app, o.job);
    app.add_option("--depfile", o.depfile,
                   "Write a make-syntax dependency file: the output and the files it depends on");
    app.add_flag("--json", o.json, "Describe every file as one JSON document on stdout");
    app.add_flag("-v,--verbose", o.verbose, "Say what was written or found up to date");
    app.add_flag("-q,--quiet", o.quiet, "No progress line and no messages but errors");
}

bool is_set(const Options& o)
{
    return o.udim || std::any_of(o.inputs.begin(), o.inputs.end(), [](const std::string& i) { return mip::names_udim_set(i); });
}

// With several inputs, or -o DIR/ or an existing directory, the outputs are
// DIR/NAME.tx (a set's too, unless -o has <UDIM>).
bool is_batch(const Options& o)
{
    std::error_code ec;
    if (is_set(o) && mip::names_udim_set(o.output))
        return false;
    return o.inputs.size() > 1 || is_set(o) || (!o.output.empty() && o.output.back() == '/') ||
           std::filesystem::is_directory(o.output, ec);
}

// One job per input (a batch: DIR/NAME.tx, mip/jobs/batch.h). A batch's
// directory need not exist yet: run() makes it once every job is valid.
std::vector<mip::MakeTextureOptions> plan_jobs(const Options& o)
{
    if (is_set(o))
        return mip::udim_set_jobs(o.inputs, o.output, o.format, o.job, o.relative_to);
    if (is_batch(o))
        return mip::batch_jobs(o.inputs, o.output, o.format, o.job, o.relative_to);
    if (!o.format.empty() || !o.relative_to.empty())
        throw mip::UsageError(std::string(o.format.empty() ? "--relative-to" : "--format") +
                              " names batch outputs; a single output's path is given by -o");
    mip::MakeTextureOptions job = o.job;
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
    const mip::BatchResult batch = is_set(o) ? mip::make_udim_set(jobs, o.job.threads) : jobs.size() == 1 ? [&] {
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
    }() : mip::make_textures(jobs, o.job.threads);
    progress.clear();

    int failed = 0;
    mip::Json files = mip::Json::array();
    std::vector<std::pair<std::string, std::vector<std::string>>> rules;
    for (size_t i = 0; i < jobs.size(); ++i) {
        if (!batch.errors[i].empty()) {
            ++failed;
            // A set that failed as a whole says so once.
            if (i == 0 || batch.errors[i] != batch.errors[i - 1])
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
