// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/texture/pyramid.h"

#include "mip/texture/highlights.h"
#include "mip/texture/latlong.h"

#include "mip/resample/axis_weights.h"
#include "mip/core/error.h"
#include "mip/resample/resample.h"
#include "resample/resample_run.h"
#include "texture/pyramid_step.h"

#include <algorithm>

namespace mip {

namespace {

AxisWeights axis_plan(int64_t n, FilterKind filter, WrapMode wrap)
{
    const int64_t m = next_level_size(n);
    return m == n ? AxisWeights::identity(n) : AxisWeights(n, m, filter, wrap);
}

// A lat-long level's rows, with those across the poles added. done hears of
// the source's own rows in order: a row read again across a pole only once
// both readings are finished (the bottom rows' second readings finish last
// row first, so they are told of together at the end).
Image next_latlong_level(const ResampleSource& level, const AxisWeights& wx, const PyramidOptions& options,
                         const detail::RowsDone& done, const detail::HelpWork& help)
{
    MIP_ASSERT(options.wrap_s == WrapMode::Periodic);
    const int64_t n = level.height;
    const LatlongRows rows = latlong_rows(n, next_level_size(n), options.filter);
    detail::RowsDone told;
    if (done)
        told = [&, reported = int64_t(0)](int64_t, int64_t end) mutable {
            const int64_t whole = n + rows.pad_top + rows.pad_bottom;
            const int64_t real = end == whole ? n : std::clamp(end - rows.pad_top, int64_t(0), n - rows.pad_bottom);
            if (real > reported)
                done(reported, real);
            reported = std::max(reported, real);
        };
    return detail::filter_level(across_the_poles(level, rows.pad_top, rows.pad_bottom), wx, rows.plan, options,
                                told, help);
}

}  // namespace

std::vector<std::pair<int64_t, int64_t>> level_sizes(int64_t width, int64_t height)
{
    MIP_ASSERT(width > 0 && height > 0);
    std::vector<std::pair<int64_t, int64_t>> sizes{{width, height}};
    while (width > 1 || height > 1) {
        width = next_level_size(width);
        height = next_level_size(height);
        sizes.emplace_back(width, height);
    }
    return sizes;
}

Image detail::filter_level(const ResampleSource& source, const AxisWeights& wx, const AxisWeights& wy,
                           const PyramidOptions& options, const RowsDone& done, const HelpWork& help)
{
    Image out = Image::uninitialized(wx.out_size(), wy.out_size(), source.channels);
    if (options.highlight_compensation && info(options.filter).negative_lobes) {
        detail::resample(range_compressed(source, options.alpha_channel), out.view(), wx, wy,
                         {options.threads, done, help});
        range_expand_and_clamp(out.view(), options.alpha_channel, options.threads);
    } else {
        detail::resample(source, out.view(), wx, wy, {options.threads, done, help});
    }
    return out;
}

Image detail::next_level(const ResampleSource& level, const PyramidOptions& options, const RowsDone& done,
                         const HelpWork& help)
{
    const AxisWeights wx = axis_plan(level.width, options.filter, options.wrap_s);
    if (options.latlong && next_level_size(level.height) != level.height)
        return next_latlong_level(level, wx, options, done, help);
    const AxisWeights wy = axis_plan(level.height, options.filter, options.wrap_t);
    return filter_level(level, wx, wy, options, done, help);
}

Image next_level(const ResampleSource& level, const PyramidOptions& options)
{
    return detail::next_level(level, options, {}, {});
}

std::vector<Image> build_pyramid(Image level0, const PyramidOptions& options)
{
    const size_t count = level_sizes(level0.width(), level0.height()).size();
    const size_t wanted = options.max_levels > 0 ? std::min(count, size_t(options.max_levels)) : count;
    std::vector<Image> levels;
    levels.reserve(wanted);
    levels.push_back(std::move(level0));
    if (options.after_level)
        options.after_level(levels.back().view(), 0);
    while (levels.size() < wanted) {
        levels.push_back(next_level(levels.back().view(), options));
        if (options.after_level)
            options.after_level(levels.back().view(), int(levels.size()) - 1);
    }
    return levels;
}

}  // namespace mip
