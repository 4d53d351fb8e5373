// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// The one texture job once level 0 is prepared (level0_plan.h): one pass over
// level 0 writes its tiles as level 1 is filtered from it, then the smaller
// levels are built from level 1 and written, and the file is finished.

#include "jobs/level0_pass.h"
#include "jobs/level0_plan.h"
#include "jobs/level0_source.h"
#include "mip/core/error.h"

#include <optional>

namespace mip::detail {

void check_nonfinite(Job& job, const NonFiniteScan& scan)
{
    job.result.nonfinite = scan.count;
    if (scan.count && job.options.nan == NanPolicy::Error)
        throw nonfinite_error(job.options.input, scan);
}

void write_levels(TextureFile& texture, std::vector<Image> levels, MakeTextureResult& result)
{
    const Clock::time_point start = Clock::now();
    for (Image& level : levels) {
        texture.write_level(level.view());
        result.level_sizes.emplace_back(level.width(), level.height());
        level = Image();
    }
    result.seconds_write += seconds_since(start);
}

MakeTextureResult write_texture_job(Job& job, Level0Plan& plan)
{
    const MakeTextureOptions& options = job.options;
    MakeTextureResult& result = job.result;
    result.seconds_read = seconds_since(job.start);
    report(options, 0.25, "read");
    TextureFile texture(options.output, job.colors, plan.write, plan.channels, plan.mean, plan.mipmapped);
    const Clock::time_point start = Clock::now();
    Image level1;
    {
        Level0Source source = plan.linear.empty() ? Level0Source(job.file, *plan.decoder, options.tile_height)
                                                  : Level0Source(plan.linear.view(), options.tile_height);
        const bool late = plan.mean.empty();
        const bool same_codes = plan.same_codes && texture.colorspace().name == plan.write.colorspace.name;
        Level0Pass pass(source, texture, same_codes, late,
                        [&](double f) { report(options, 0.25 + 0.6 * f, "filter"); }, plan.before_write);
        level1 = pass.run(plan.filter_level1 ? std::optional(pyramid_options(options, plan.write.alpha_channel)) : std::nullopt,
                          options.threads);
        if (late) {
            source.content(options.threads);
            job.set_key();
            texture.set_level0_metadata(pass.mean(),
                                        job.write_options(job.file.alpha_channel, job.file.channel_names).metadata);
        }
        texture.end_level();
        result.level_sizes.emplace_back(source.width(), source.height());
    }
    // Level 0 is written and filtered: released before the smaller levels.
    plan.decoder.reset();
    job.file = LoadedImage();
    plan.linear = Image();
    std::vector<Image> levels = std::move(plan.levels);
    if (!level1.empty())
        levels = build_pyramid(std::move(level1), plan.pyramid);
    if (plan.after_build)
        for (Image& level : levels)
            plan.after_build(level.view());
    result.seconds_filter = seconds_since(start);
    write_levels(texture, std::move(levels), result);
    const TextureWriteStats written = texture.finish();
    result.clamped = written.clamped;
    if (written.block_format)
        result.block_format = std::string(to_string(*written.block_format));
    result.block_levels = written.block_levels;
    result.channels = plan.channels;
    result.premultiplied = plan.premultiplied;
    report(options, 1.0, "write");
    return std::move(result);
}

}  // namespace mip::detail
