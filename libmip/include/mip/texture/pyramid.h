// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// MIP pyramids. Level k+1 has size max(1, floor(w/2)) x max(1, floor(h/2)) of
// level k, down to 1x1, and is resampled from level k's float values (never from
// quantised stored values) with the filter and the wrap mode of each axis. An axis
// that has reached 1 is not resampled again. Inputs are linear light, with colour
// already premultiplied by alpha where there is alpha.

#include "mip/core/filter.h"
#include "mip/core/image.h"
#include "mip/resample/resample.h"
#include "mip/core/wrap.h"

#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

namespace mip {

struct PyramidOptions {
    FilterKind filter = FilterKind::Box;
    WrapMode wrap_s = WrapMode::Clamp;  // horizontal
    WrapMode wrap_t = WrapMode::Clamp;  // vertical
    int threads = 0;
    int max_levels = 0;  // 0: down to 1x1
    // A lat-long environment map, filtered on the sphere (latlong.h): wrap_s
    // must be periodic; wrap_t is not used (rows beyond a pole are read across
    // it).
    bool latlong = false;
    // Filters with negative lobes filter colour compressed to a log scale and
    // expand it after (highlights.h); alpha_channel (-1: none) is left alone.
    bool highlight_compensation = false;
    int alpha_channel = -1;
    // Called on every level (level 0 first) once it is complete and before the
    // next is computed from it, e.g. to renormalise normal vectors.
    std::function<void(ImageView level, int index)> after_level;
};

// The size of a level's axis from the one above: half, rounded down, never
// below 1 (OpenEXR's ROUND_DOWN; maketx's and every level mipkit writes).
constexpr int64_t next_level_size(int64_t n) { return n / 2 > 0 ? n / 2 : 1; }

// Sizes of every level of a w x h pyramid, level 0 first.
std::vector<std::pair<int64_t, int64_t>> level_sizes(int64_t width, int64_t height);

// Level 0 is the input itself (moved in); levels 1.. follow.
std::vector<Image> build_pyramid(Image level0, const PyramidOptions& options);

// One step: the next level of `level`, an image in memory or rows read a few
// at a time (resample.h: ResampleSource). The same values whichever the
// source is.
Image next_level(const ResampleSource& level, const PyramidOptions& options);

}  // namespace mip
