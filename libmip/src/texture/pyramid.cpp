// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/texture/pyramid.h"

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

Image detail::next_level(const ResampleSource& level, const PyramidOptions& options, const RowsDone& done,
                         const HelpWork& help)
{
    const AxisWeights wx = axis_plan(level.width, options.filter, options.wrap_s);
    const AxisWeights wy = axis_plan(level.height, options.filter, options.wrap_t);
    Image out = Image::uninitialized(wx.out_size(), wy.out_size(), level.channels);
    detail::resample(level, out.view(), wx, wy, {options.threads, done, help});
    return out;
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
