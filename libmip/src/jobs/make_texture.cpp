// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/jobs/make_texture.h"

#include "core/temp_file.h"
#include "jobs/job.h"
#include "jobs/level0_plan.h"
#include "mip/core/error.h"
#include "mip/core/parallel.h"
#include "mip/core/text_file.h"
#include "mip/io/image_io.h"
#include "mip/io/memory_cap.h"
#include "mip/jobs/texture_options.h"

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <string_view>
#include <fcntl.h>
#include <sys/stat.h>

namespace mip {

namespace detail {

// Detection, normal maps, alpha coverage and --nan fill need the whole image
// as float: such a job holds it in memory (prepare_whole).
bool needs_whole_image(const MakeTextureOptions& o)
{
    return o.normal_map || o.bump_slopes || o.lightprobe || o.resize || o.nchannels || !o.chnames.empty() || o.shadow ||
           !o.mipimages.empty() || o.constant_detect || o.opaque_detect || o.monochrome_detect || o.alpha_coverage ||
           o.nan == NanPolicy::Fill;
}

}  // namespace detail

namespace {

using namespace detail;

}  // namespace

namespace detail {

// Whether the job streams level 0 from its stored values: large inputs.
bool streams(const Job& job)
{
    const LoadedImage& f = job.file;
    const double float_bytes = double(f.width) * double(f.height) * f.channels * sizeof(float);
    return !needs_whole_image(job.options) && job.tuning.stream_above_bytes >= 0 &&
           float_bytes > double(job.tuning.stream_above_bytes);
}

PixelType output_type(const MakeTextureOptions& options, FileFormat format, int channels, int alpha,
                      PixelType stored)
{
    return options.data_type.value_or(
        options.bump_slopes || options.shadow ? PixelType::Float
        : info(format).blocks
            ? block_value_type(options.block_format.value_or(
                  default_block_format(channels, alpha, options.normal_map, stored)))
            : storable_type(format, stored));
}

// Reads the input keeping its stored values (a quarter to a half of float's
// memory) and decides the colour space, the type and the key. A PNG a pass
// may start on is decoded on its own thread, and a strip TIFF read as the
// pass asks for its rows; their hash comes at the end.
Job open_job(const MakeTextureOptions& options, const JobTuning& tuning)
{
    Job job{options, tuning, ColorConfig::load(options.colorconfig), Clock::now(), *format_for_path(options.output),
            {}, {}, PixelType::UInt8, false, {}, {}, {}, {}};
    MakeTextureResult& result = job.result;
    result.input = options.input;
    result.output = options.output;
    result.filter = std::string(to_string(options.filter));
    if (!options.colorspace.empty())
        job.colors.resolve(options.colorspace);  // a usage error before any reading
    LoadOptions read;
    read.threads = options.threads;
    read.max_bytes = memory_cap(options.max_memory);
    read.background = !needs_whole_image(options) && !options.update && options.mipmap &&
                      info(job.format).late_metadata && tuning.stream_above_bytes >= 0;
    read.lazy = read.background;
    job.file = load_stored(options.input, read, false);
    if (options.normal_map && job.file.channels < 3)
        throw Error(options.input + ": a normal map needs three channels (x, y, z), this image has " +
                    std::to_string(job.file.channels));
    const bool data = options.normal_map || options.bump_slopes || options.shadow;  // vectors, slopes, depth
    job.space = data ? job.colors.resolve("raw") : choose_colorspace(job.file, job.colors, options.colorspace);
    job.type = output_type(options, job.format, job.file.channels, job.file.alpha_channel, job.file.stored_type);
    job.premultiplied = job.file.alpha_channel >= 0 && job.space.kind != TransferKind::Raw;
    result.colorspace = options.normal_map ? "normal" : job.space.name;
    result.data_type = job.type;
    result.dependencies.push_back(options.input);
    if (job.space.kind == TransferKind::OCIO && !job.colors.source().empty())
        result.dependencies.push_back(job.colors.source());
    // The caller's levels: their contents in the key, the files among the dependencies.
    for (size_t i = 0; i < options.mipimages.size(); ++i) {
        LoadOptions level = read;
        level.background = level.lazy = false;
        job.mipimages.push_back(load_stored(options.mipimages[i], level, true));
        job.set_contents += std::to_string(i + 1) + ":" + job.mipimages.back().content.hex() + " ";
        result.dependencies.push_back(options.mipimages[i]);
    }
    if (!options.mipimages.empty())
        job.set_tiles = ",mipimages=" + std::to_string(options.mipimages.size());
    if ((job.file.arrival || job.file.lazy) && !(streams(job) && learns_on_the_way(job)))
        finish_loading(job.file, options.threads);
    if (!job.file.arrival && !job.file.lazy) {
        job.file.content = content_digest(job.file, options.threads);
        job.set_key();
    }
    return job;
}

// An up-to-date output older than its newest input takes that input's time.
void bring_mtime_level(const std::string& output, const std::vector<std::string>& inputs)
{
    struct stat out{};
    if (stat(output.c_str(), &out) != 0)
        return;
    timespec newest = out.st_mtim;
    for (const std::string& input : inputs) {
        struct stat in{};
        if (stat(input.c_str(), &in) == 0 && (in.st_mtim.tv_sec > newest.tv_sec ||
                                             (in.st_mtim.tv_sec == newest.tv_sec && in.st_mtim.tv_nsec > newest.tv_nsec)))
            newest = in.st_mtim;
    }
    if (newest.tv_sec == out.st_mtim.tv_sec && newest.tv_nsec == out.st_mtim.tv_nsec)
        return;
    const timespec times[2] = {{0, UTIME_OMIT}, newest};
    if (utimensat(AT_FDCWD, output.c_str(), times, 0) != 0)
        throw Error(output + ": cannot set the modification time: " +
                    reason_text(std::error_code(errno, std::generic_category())));
}

bool up_to_date(const MakeTextureOptions& options, const Job& job)
{
    std::error_code ec;
    return options.update && std::filesystem::is_regular_file(options.output, ec) &&
           read_recorded(options.output, "mipkit:hash") == job.result.hash;
}

MakeTextureResult skip_up_to_date(Job& job)
{
    if (!job.options.keep_mtime)
        bring_mtime_level(job.options.output, job.result.dependencies);
    job.result.skipped = true;
    job.result.seconds_read = seconds_since(job.start);
    return job.result;
}

}  // namespace detail

std::string output_compression(const MakeTextureOptions& options)
{
    if (!options.compression.empty())
        return options.compression;
    const std::optional<FileFormat> format = format_for_path(options.output);
    if (!format)
        return "zip";
    const std::string_view list = info(*format).compressions;
    return std::string(list.substr(0, list.find(' ')));
}

namespace {

// The options of block-compressed outputs (DDS, KTX2), and what those cannot take.
void check_block_options(const MakeTextureOptions& options, FileFormat format, OptionSpelling spelling)
{
    const auto name = [&](std::string_view python) { return option_name(*find_texture_option(python), spelling); };
    if (options.block_quality && options.target_psnr)
        throw UsageError(name("target_psnr") + " chooses the quality: not with " + name("block_quality"));
    if (!info(format).blocks && (options.block_format || options.block_quality || options.target_psnr))
        throw UsageError(name(options.block_format    ? "block_format"
                              : options.block_quality ? "block_quality"
                                                      : "target_psnr") +
                         " is for block-compressed outputs (.dds, .ktx2), not " + options.output);
    if (options.block_format && info(format).blocks) {
        if (format == FileFormat::Dds && is_astc(*options.block_format))
            throw UsageError(options.output + ": DDS has no standard ASTC format (write .ktx2)");
        if (std::string problem = block_tile_problem(*options.block_format, options.tile_width, options.tile_height);
            !problem.empty())
            throw UsageError(options.output + ": " + problem);
    }
    if (format == FileFormat::Dds && options.update)
        throw UsageError(name("update") + ": " + options.output +
                         ": DDS has no place to record the hash that --update compares (.ktx2 has)");
    if (info(format).blocks && (options.bump_slopes || options.shadow))
        throw UsageError(name(options.shadow ? "shadow" : "bumpslopes") + " stores float values: not in " +
                         std::string(info(format).name) + " blocks");
}

}  // namespace

void validate(const MakeTextureOptions& options, OptionSpelling spelling)
{
    const auto name = [&](std::string_view python) { return option_name(*find_texture_option(python), spelling); };
    if (options.input.empty())
        throw UsageError("no input file");
    if (options.output.empty())
        throw UsageError(std::string("no output file (") + (spelling == OptionSpelling::Cli ? "-o" : "output") + ")");
    check_options(options, texture_option_table(), spelling);
    const FileFormat format =
        check_output(options.output, output_compression(options), options.tile_width, options.tile_height);
    if (options.data_type && info(format).blocks) {
        const PixelType wanted = *options.data_type;
        if (options.block_format ? wanted != block_value_type(*options.block_format)
                                 : wanted != PixelType::UInt8 && wanted != PixelType::Half)
            throw UsageError(options.output + ": " +
                             (options.block_format ? std::string(to_string(*options.block_format)) + " blocks"
                                                   : std::string(info(format).name) + "'s blocks") +
                             " cannot hold " + std::string(to_string(wanted)) +
                             " values (uint8; half for bc6h)");
    } else if (options.data_type && storable_type(format, *options.data_type) != *options.data_type)
        throw UsageError(options.output + ": " + std::string(info(format).name) + " cannot store " +
                         std::string(to_string(*options.data_type)) + " (use half or float)");
    check_block_options(options, format, spelling);
    for (const auto& [attribute, value] : options.attributes)
        if (std::string problem = attribute_problem(format, attribute); !problem.empty())
            throw UsageError(options.output + ": " + problem);
    if (options.normal_map && !options.colorspace.empty() && options.colorspace != "raw")
        throw UsageError(name("normal_map") + " stores vectors, not colour: no " + name("colorspace") + " but raw");
    if (options.bump_slopes) {
        const auto conflict = [&](bool given, std::string_view other) {
            if (given)
                throw UsageError(name("bumpslopes") + " makes six channels of its own: not with " + name(other));
        };
        conflict(options.normal_map, "normal_map");
        conflict(options.alpha_coverage.has_value(), "alpha_coverage");
        conflict(!options.colorspace.empty() && options.colorspace != "raw", "colorspace");
        conflict(options.data_type && info(*options.data_type).is_integer, "data_type");
    }
    if (!options.mipimages.empty()) {
        const auto conflict = [&](bool given, std::string_view other) {
            if (given)
                throw UsageError(name("mipimages") + " gives the levels as they are: not with " + name(other));
        };
        conflict(!options.mipmap, "mipmap");
        conflict(options.bump_slopes, "bumpslopes");
        conflict(options.lightprobe, "lightprobe");
        conflict(options.shadow, "shadow");
        conflict(options.nchannels != 0, "nchannels");
        conflict(options.constant_detect, "constant_detect");
        conflict(options.opaque_detect, "opaque_detect");
        conflict(options.monochrome_detect, "monochrome_detect");
    }
    if (options.shadow) {
        const auto conflict = [&](bool given, std::string_view other) {
            if (given)
                throw UsageError(name("shadow") + " stores one channel of depth: not with " + name(other));
        };
        conflict(options.normal_map, "normal_map");
        conflict(options.bump_slopes, "bumpslopes");
        conflict(options.envlatl || options.lightprobe, options.envlatl ? "envlatl" : "lightprobe");
        conflict(options.alpha_coverage.has_value(), "alpha_coverage");
        conflict(!options.colorspace.empty() && options.colorspace != "raw", "colorspace");
    }
    if (options.envlatl || options.lightprobe) {
        const std::string kind = name(options.lightprobe ? "lightprobe" : "envlatl");
        if (options.normal_map || options.bump_slopes)
            throw UsageError(kind + " makes an environment of colour: not with " +
                             name(options.normal_map ? "normal_map" : "bumpslopes"));
        const bool s_ok = options.wrap_s == WrapMode::Clamp || options.wrap_s == WrapMode::Periodic;
        if (!s_ok || options.wrap_t != WrapMode::Clamp)
            throw UsageError(kind + " wraps periodic,clamp (longitude goes round, latitude ends at the poles): " +
                             (s_ok ? "t cannot wrap " + std::string(to_string(options.wrap_t))
                                   : "s cannot wrap " + std::string(to_string(options.wrap_s))));
    }
}

// What the options make of the job: an environment's wraps and kind.
MakeTextureOptions detail::resolved(const MakeTextureOptions& options)
{
    MakeTextureOptions o = options;
    if (o.lightprobe)
        o.envlatl = true;
    if (o.envlatl)
        o.wrap_s = WrapMode::Periodic, o.wrap_t = WrapMode::Clamp;
    if (o.shadow)
        o.mipmap = false;
    return o;
}

MakeTextureResult detail::make_texture(const MakeTextureOptions& given, const JobTuning& tuning)
{
    validate(given);
    const MakeTextureOptions options = resolved(given);
    report(options, 0.0, "read");  // a caller that cancels by throwing can do so before any work
    prepare_output_directory(options.output);
    Job job = open_job(options, tuning);
    if (up_to_date(options, job))
        return skip_up_to_date(job);
    Level0Plan plan = streams(job) ? prepare_stored(job) : prepare_whole(job);
    return write_texture_job(job, plan);
}

MakeTextureResult make_texture(const MakeTextureOptions& options) { return detail::make_texture(options, {}); }

BatchResult make_textures(const std::vector<MakeTextureOptions>& jobs, int threads)
{
    BatchResult batch;
    batch.results.resize(jobs.size());
    batch.errors.resize(jobs.size());
    const int total = resolve_threads(threads);
    const int workers = int(std::min<size_t>(size_t(total), std::max<size_t>(jobs.size(), 1)));
    const int per_job = std::max(1, total / std::max(workers, 1));
    std::atomic<size_t> next{0};
    // Each worker takes the next job until none is left.
    parallel_for(workers, workers, [&](int64_t, int64_t) {
        for (size_t i; (i = next.fetch_add(1)) < jobs.size();) {
            MakeTextureOptions job = jobs[i];
            job.threads = per_job;
            try {
                batch.results[i] = make_texture(job);
            } catch (const std::exception& e) {
                batch.errors[i] = e.what();
                if (batch.errors[i].empty())
                    batch.errors[i] = "failed";
            }
        }
    });
    return batch;
}

void write_depfile(const std::string& path,
                   const std::vector<std::pair<std::string, std::vector<std::string>>>& rules)
{
    auto escape = [](const std::string& s) {
        std::string out;
        for (char c : s) {
            if (c == ' ' || c == '#' || c == '\\')
                out += '\\';
            else if (c == '$')
                out += '$';
            out += c;
        }
        return out;
    };
    std::string text;
    for (const auto& [target, dependencies] : rules) {
        text += escape(target) + ":";
        for (const std::string& d : dependencies)
            text += " " + escape(d);
        text += "\n";
    }
    write_text_file(path, text, "dependency file");
}

}  // namespace mip
