// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/jobs/batch.h"

#include "core/temp_file.h"
#include "mip/core/error.h"
#include "mip/core/pixel_type.h"

#include <cmath>
#include <filesystem>
#include <set>
#include <sys/resource.h>
#include <system_error>
#include <utility>

namespace mip {

namespace {

// Where input's output goes inside the batch directory: its stem, or with
// relative_to its path below that directory, without the extension.
std::filesystem::path output_stem(const std::string& input, const std::string& relative_to)
{
    namespace fs = std::filesystem;
    if (relative_to.empty())
        return fs::path(input).stem();
    std::error_code ec;
    const fs::path from = fs::absolute(relative_to, ec).lexically_normal();
    const fs::path rel = fs::absolute(input, ec).lexically_normal().lexically_relative(from);
    if (rel.empty() || *rel.begin() == ".." || *rel.begin() == "." || rel.is_absolute())
        throw UsageError(input + ": not under --relative-to " + relative_to);
    return rel.parent_path() / rel.stem();
}

}  // namespace

std::vector<MakeTextureOptions> batch_jobs(const std::vector<std::string>& inputs, const std::string& dir,
                                           const std::string& format, const MakeTextureOptions& base,
                                           const std::string& relative_to, OptionSpelling spelling)
{
    namespace fs = std::filesystem;
    if (!format.empty() && format != "tx" && format != "exr" && format != "dds" && format != "ktx2")
        throw UsageError("unknown batch format '" + format + "' (one of: tx, exr, dds, ktx2)");
    if (dir.empty())
        throw UsageError("no output directory");
    std::error_code ec;
    if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
        throw UsageError(dir + ": not a directory (several inputs need -o DIR/)");
    std::vector<MakeTextureOptions> jobs;
    std::set<std::string> outputs;
    for (const std::string& input : inputs) {
        MakeTextureOptions job = base;
        job.input = input;
        fs::path out = fs::path(dir) / output_stem(input, relative_to);
        out += "." + (format.empty() ? std::string("tx") : format);
        job.output = out.string();
        if (!outputs.insert(job.output).second)
            throw UsageError(job.output + ": two inputs would write the same output");
        validate(job, spelling);
        jobs.push_back(std::move(job));
    }
    return jobs;
}

void make_output_directory(const std::string& dir)
{
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec)
        throw Error(dir + ": cannot create the directory: " + ec.message());
}

Json describe(const MakeTextureResult& r)
{
    Json j = Json::object();
    j["input"] = r.input;
    j["output"] = r.output;
    Json levels = Json::array();
    for (auto [w, h] : r.level_sizes)
        levels.push_back(Json::array({w, h}));
    j["levels"] = std::move(levels);
    j["channels"] = r.channels;
    j["data_type"] = std::string(to_string(r.data_type));
    j["colorspace"] = r.colorspace;
    j["filter"] = r.filter;
    j["hash"] = r.hash;
    j["options"] = r.options;
    j["skipped"] = r.skipped;
    Json seconds = Json::object();
    seconds["read"] = r.seconds_read;
    seconds["filter"] = r.seconds_filter;
    seconds["write"] = r.seconds_write;
    j["seconds"] = std::move(seconds);
    j["clamped"] = r.clamped;
    j["nonfinite"] = r.nonfinite;
    j["replaced"] = r.replaced;
    if (!r.block_format.empty()) {
        j["block_format"] = r.block_format;
        Json blocks = Json::array();
        for (const BlockLevelStats& s : r.block_levels) {
            Json l = Json::object();
            l["size"] = Json::array({s.width, s.height});
            l["rmse_linear"] = s.rmse_linear;
            l["psnr"] = std::isfinite(s.psnr) ? Json(s.psnr) : Json(nullptr);
            l["encode_seconds"] = s.encode_seconds;
            l["effort"] = s.effort;
            if (s.coverage_measured)
                l["coverage"] = Json::object({{"before", s.coverage_before}, {"after", s.coverage_after}});
            blocks.push_back(std::move(l));
        }
        j["block_levels"] = std::move(blocks);
    }
    Json detected = Json::array();
    for (const std::string& d : r.detected)
        detected.push_back(d);
    j["detected"] = std::move(detected);
    j["peak_memory_bytes"] = peak_memory_bytes();
    return j;
}

Json describe_failure(const MakeTextureOptions& job, const std::string& error)
{
    Json j = Json::object();
    j["input"] = job.input;
    j["output"] = job.output;
    j["error"] = error;
    return j;
}

uint64_t peak_memory_bytes()
{
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return uint64_t(usage.ru_maxrss) * 1024;  // Linux reports KiB
}

void remove_abandoned_temporaries(const std::string& output)
{
    namespace fs = std::filesystem;
    const fs::path out(output);
    const fs::path dir = out.parent_path().empty() ? fs::path(".") : out.parent_path();
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        if (detail::is_sibling_temp_of(it->path().filename().string(), output))
            detail::remove_quietly(it->path().string());
    }
}

}  // namespace mip
