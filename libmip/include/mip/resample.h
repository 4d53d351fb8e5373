// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Separable resampling of float images: a horizontal pass into a scratch image of
// out_width x in_height, then a vertical pass, each parallel over output rows with
// a fixed partition, so the result is bit-identical for any thread count. Weight
// semantics are those of axis_weights.h. Views must have pixel_stride == channels
// (rows may be strided).

#include "mip/axis_weights.h"
#include "mip/filter.h"
#include "mip/image.h"
#include "mip/wrap.h"

#include <cstdint>

namespace mip {

struct ResampleOptions {
    FilterKind filter = FilterKind::Box;
    WrapMode wrap_x = WrapMode::Clamp;
    WrapMode wrap_y = WrapMode::Clamp;
    int threads = 0;  // 0: all hardware threads
};

// dst must be wx.out_size() x wy.out_size() with src's channel count; src must be
// wx.in_size() x wy.in_size().
void resample(ConstImageView src, ImageView dst, const AxisWeights& wx, const AxisWeights& wy,
              int threads);

// Convenience: builds the plans and returns a new image.
Image resample(ConstImageView src, int64_t out_width, int64_t out_height,
               const ResampleOptions& options);

}  // namespace mip
