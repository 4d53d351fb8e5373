// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// A UDIM set: every tile opened as a job, prepared whole, its levels filtered
// with the set (build_udim_pyramids), then written by the one texture job.

#include "mip/jobs/udim_set.h"

#include "core/temp_file.h"
#include "jobs/job.h"
#include "jobs/level0_plan.h"
#include "mip/core/error.h"
#include "mip/io/memory_cap.h"
#include "mip/jobs/batch.h"
#include "mip/jobs/texture_options.h"
#include "mip/texture/udim.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace mip {

namespace {

using namespace detail;

// The tiles whose texels reach tile i's levels: their numbers in the options
// (",udim=1002+1011"), their contents in the key, their inputs among the
// dependencies.
void key_with_set(std::vector<Job>& jobs, const std::vector<int>& udims, size_t i, const UdimReach& reach)
{
    Job& job = jobs[i];
    std::string tiles, contents;
    for (size_t j = 0; j < jobs.size(); ++j) {
        const int du = std::abs(*udim_column(udims[j]) - *udim_column(udims[i]));
        const int dv = std::abs(*udim_row(udims[j]) - *udim_row(udims[i]));
        if (j == i || du > reach.columns || dv > reach.rows)
            continue;
        tiles += (tiles.empty() ? ",udim=" : "+") + std::to_string(udims[j]);
        contents += std::to_string(udims[j]) + ":" + jobs[j].file.content.hex() + " ";
        job.result.dependencies.push_back(jobs[j].options.input);
    }
    job.set_tiles = tiles;
    job.set_contents = contents;
    job.set_key();
}

void check_same_shape(const std::vector<Job>& jobs)
{
    const LoadedImage& a = jobs.front().file;
    for (const Job& job : jobs) {
        const LoadedImage& b = job.file;
        if (b.width != a.width || b.height != a.height || b.channels != a.channels || b.alpha_channel != a.alpha_channel)
            throw Error(job.options.input + ": the tiles of a UDIM set must have one size and channel layout: " +
                        std::to_string(b.width) + "x" + std::to_string(b.height) + "x" + std::to_string(b.channels) +
                        ", where " + jobs.front().options.input + " is " + std::to_string(a.width) + "x" +
                        std::to_string(a.height) + "x" + std::to_string(a.channels));
    }
    // The set at float, and a third more for its levels.
    const double bytes = double(a.width) * double(a.height) * a.channels * 4.0 * double(jobs.size()) * 4.0 / 3.0;
    const int64_t cap = memory_cap(jobs.front().options.max_memory);
    if (cap > 0 && bytes > double(cap))
        throw Error(jobs.front().options.input + ": the UDIM set's " + std::to_string(jobs.size()) +
                    " tiles and their levels take " + byte_size_text(int64_t(std::min(bytes, 9.0e18))) +
                    " at float, more than the memory cap of " + byte_size_text(cap) +
                    " (raise it with --max-memory or " + memory_cap_variable + ")");
}

// Every tile read and keyed, and which are up to date.
std::vector<Job> open_set(const std::vector<MakeTextureOptions>& options, const std::vector<int>& udims,
                          std::vector<bool>& current)
{
    std::vector<Job> jobs;
    jobs.reserve(options.size());
    for (const MakeTextureOptions& o : options) {
        prepare_output_directory(o.output);
        jobs.push_back(open_job(o, {}));
        Job& job = jobs.back();
        if (job.file.arrival || job.file.lazy) {
            finish_loading(job.file, o.threads);
            job.file.content = content_digest(job.file, o.threads);
        }
    }
    check_same_shape(jobs);
    const UdimReach reach = udim_reach(jobs.front().file.width, jobs.front().file.height,
                                       pyramid_options(options.front(), jobs.front().file.alpha_channel));
    current.clear();
    for (size_t i = 0; i < jobs.size(); ++i) {
        key_with_set(jobs, udims, i, reach);
        current.push_back(up_to_date(options[i], jobs[i]));
    }
    return jobs;
}

std::string option_flag_name(std::string_view python, OptionSpelling spelling)
{
    return option_name(*find_texture_option(python), spelling);
}

}  // namespace

bool names_udim_set(std::string_view path) { return path.find(udim_token) != std::string_view::npos; }

std::string with_udim(std::string_view path, int udim)
{
    std::string out(path);
    for (size_t at; (at = out.find(udim_token)) != std::string::npos;)
        out.replace(at, udim_token.size(), std::to_string(udim));
    return out;
}

std::vector<std::string> expand_udim_pattern(const std::string& pattern)
{
    namespace fs = std::filesystem;
    const size_t slash = pattern.find_last_of('/');
    const std::string dir = slash == std::string::npos ? "." : pattern.substr(0, slash + 1);
    const std::string name = slash == std::string::npos ? pattern : pattern.substr(slash + 1);
    const size_t at = name.find(udim_token);
    if (at == std::string::npos || names_udim_set(std::string_view(name).substr(at + udim_token.size())))
        throw UsageError(pattern + ": <UDIM> must stand once in the file's name");
    const std::string prefix = name.substr(0, at), suffix = name.substr(at + udim_token.size());
    std::vector<std::pair<int, std::string>> found;
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string file = it->path().filename().string();
        if (file.size() != prefix.size() + 4 + suffix.size() || file.compare(0, prefix.size(), prefix) != 0 ||
            file.compare(prefix.size() + 4, suffix.size(), suffix) != 0)
            continue;
        const std::string digits = file.substr(prefix.size(), 4);
        if (!std::all_of(digits.begin(), digits.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
            continue;
        const int udim = std::stoi(digits);
        if (udim_column(udim))
            found.emplace_back(udim, with_udim(pattern, udim));
    }
    if (ec)
        throw Error(pattern + ": cannot read the directory " + dir + ": " + ec.message());
    if (found.empty())
        throw Error(pattern + ": no file matches (the tiles' names have 1001..9999 in place of <UDIM>)");
    std::sort(found.begin(), found.end());
    std::vector<std::string> paths;
    for (auto& [udim, path] : found)
        paths.push_back(std::move(path));
    return paths;
}

std::vector<MakeTextureOptions> udim_set_jobs(const std::vector<std::string>& given, const std::string& output,
                                              const std::string& format, const MakeTextureOptions& base,
                                              const std::string& relative_to, OptionSpelling spelling)
{
    std::vector<std::string> inputs;
    for (const std::string& input : given) {
        if (!names_udim_set(input)) {
            inputs.push_back(input);
            continue;
        }
        for (std::string& tile : expand_udim_pattern(input))
            inputs.push_back(std::move(tile));
    }
    std::vector<MakeTextureOptions> jobs;
    if (names_udim_set(output)) {
        for (const std::string& input : inputs) {
            MakeTextureOptions job = base;
            job.input = input;
            const std::optional<int> udim = udim_in_name(input);
            job.output = udim ? with_udim(output, *udim) : output;
            jobs.push_back(std::move(job));
        }
    } else {
        jobs = batch_jobs(inputs, output, format, base, relative_to, spelling);
    }
    validate_udim_set(jobs, spelling);
    return jobs;
}

void validate_udim_set(const std::vector<MakeTextureOptions>& tiles, OptionSpelling spelling)
{
    if (tiles.empty())
        throw UsageError("a UDIM set needs at least one tile");
    std::vector<int> seen;
    for (const MakeTextureOptions& tile : tiles) {
        validate(tile, spelling);
        const std::optional<int> udim = udim_in_name(tile.input);
        if (!udim)
            throw UsageError(tile.input + ": no UDIM number (1001..9999 between dots, dashes or underscores) in its name");
        if (std::find(seen.begin(), seen.end(), *udim) != seen.end())
            throw UsageError(tile.input + ": UDIM " + std::to_string(*udim) + " is already in the set");
        seen.push_back(*udim);
    }
    const MakeTextureOptions& o = tiles.front();
    for (const auto& [given, python] : std::initializer_list<std::pair<bool, std::string_view>>{
             {o.envlatl, "envlatl"},
             {o.lightprobe, "lightprobe"},
             {o.bump_slopes, "bumpslopes"},
             {o.constant_detect, "constant_detect"},
             {o.opaque_detect, "opaque_detect"},
             {o.monochrome_detect, "monochrome_detect"},
             {!o.mipimages.empty(), "mipimages"}})
        if (given)
            throw UsageError("a UDIM set is filtered as one surface, its tiles alike: not with " +
                             option_flag_name(python, spelling));
}

BatchResult make_udim_set(const std::vector<MakeTextureOptions>& given, int threads)
{
    validate_udim_set(given);
    const size_t n = given.size();
    BatchResult out;
    out.results.resize(n);
    out.errors.resize(n);
    std::vector<MakeTextureOptions> options;
    std::vector<int> udims;
    for (const MakeTextureOptions& g : given) {
        options.push_back(resolved(g));
        options.back().threads = threads;
        udims.push_back(*udim_in_name(g.input));
    }
    std::vector<Job> jobs;
    std::vector<Level0Plan> plans;
    std::vector<std::vector<Image>> levels;
    std::vector<bool> current;
    try {
        jobs = open_set(options, udims, current);
        if (std::all_of(current.begin(), current.end(), [](bool c) { return c; })) {
            for (size_t i = 0; i < n; ++i)
                out.results[i] = skip_up_to_date(jobs[i]);
            return out;
        }
        std::vector<UdimTile> tiles;
        for (size_t i = 0; i < n; ++i)
            plans.push_back(prepare_whole(jobs[i]));
        for (size_t i = 0; i < n; ++i)
            tiles.push_back({udims[i], plans[i].linear.view()});
        if (plans.front().mipmapped)
            levels = build_udim_pyramids(tiles, plans.front().pyramid);
    } catch (const UsageError&) {
        throw;
    } catch (const std::exception& e) {
        std::fill(out.errors.begin(), out.errors.end(), std::string(e.what()));
        return out;
    }
    for (size_t i = 0; i < n; ++i) {
        if (current[i]) {
            out.results[i] = skip_up_to_date(jobs[i]);
            continue;
        }
        if (!levels.empty())
            plans[i].levels = std::move(levels[i]);
        plans[i].filter_level1 = false;
        try {
            out.results[i] = write_texture_job(jobs[i], plans[i]);
        } catch (const UsageError&) {
            throw;
        } catch (const std::exception& e) {
            out.errors[i] = e.what();
        }
    }
    return out;
}

}  // namespace mip
