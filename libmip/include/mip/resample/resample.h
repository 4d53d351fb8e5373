// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Separable resampling of float images: two passes through a scratch image, in
// the order that costs less for the sizes at hand (chosen from the sizes alone),
// each parallel over output rows with a fixed partition, so the result is
// bit-identical for any thread count. Weight
// semantics are those of axis_weights.h. Views must have pixel_stride == channels
// (rows may be strided).

#include "mip/resample/axis_weights.h"
#include "mip/core/filter.h"
#include "mip/core/image.h"
#include "mip/core/wrap.h"

#include <cstdint>
#include <functional>

namespace mip {

// How output pixels take their input: a kernel of filter_table, the nearest input
// pixel, or the mean of N x N bilinear point samples (axis_weights.h).
enum class ResampleMethod { Filter, Point, Supersample };

struct ResampleOptions {
    FilterKind filter = FilterKind::Box;
    WrapMode wrap_x = WrapMode::Clamp;
    WrapMode wrap_y = WrapMode::Clamp;
    int threads = 0;  // 0: all hardware threads
    ResampleMethod method = ResampleMethod::Filter;
    int samples = 1;  // per axis, for Supersample
};

// The plan of one axis for these options.
AxisWeights axis_plan(int64_t in_size, int64_t out_size, WrapMode wrap, const ResampleOptions& options);

// Which pass goes first when both axes change. Cheapest picks from the sizes and
// tap counts; VerticalFirst is what the pyramid uses, so that a level computed
// from a streamed source (resample_concurrent) is bit-identical to one computed
// in memory.
enum class PassOrder { Cheapest, VerticalFirst };

// dst must be wx.out_size() x wy.out_size() with src's channel count; src must be
// wx.in_size() x wy.in_size().
void resample(ConstImageView src, ImageView dst, const AxisWeights& wx, const AxisWeights& wy,
              int threads, PassOrder order = PassOrder::Cheapest);

// Fills out (src width x out.height rows) with source rows [y0, y0 + out.height).
using RowSource = std::function<void(int64_t y0, ImageView out)>;

// Told the source rows [begin, end) that no later output row reads (each
// source row exactly once, wrapped rows included), so a caller holding the
// source can release them as it goes.
using RowsDone = std::function<void(int64_t begin, int64_t end)>;

// Told of a few finished output rows [y0, y0 + rows.height) (resample_concurrent);
// their memory is reused for the next ones, so the sink may change them in place
// but must not keep them.
using RowSink = std::function<void(int64_t y0, ImageView rows)>;

// The same values again, for a source and sink that can be called from several
// threads at once: the output rows are split into parts the workers take in
// turn, each computing its rows from a few source rows it decodes itself
// (source is called for one row at a time, sink for a few consecutive rows, both
// concurrently for different rows, and the sink's rows in no particular order).
// Every value is resample(..., PassOrder::VerticalFirst)'s, bit for bit, so the
// result does not depend on the thread count or on which worker took which part.
void resample_concurrent(int64_t src_width, int64_t src_height, int channels, const RowSource& source,
                         const RowSink& sink, const AxisWeights& wx, const AxisWeights& wy, int threads);
// Work a caller can hand to a resampler's workers: does a piece of it on the
// calling thread and returns true, or returns false when there is none.
using HelpWork = std::function<bool()>;

// The same into dst, with done (RowsDone) told of the source
// rows every output row reading them has finished with: in order, each row
// once, from one worker at a time (so done need not be thread-safe). A worker
// that has got a few parts ahead of done() calls help (when given) before it
// starts another part, or waits, so the rows done() has not yet been told of
// stay a few parts' worth; a worker with no part left calls help until it
// returns false, so the caller's work is done when this returns.
void resample_concurrent(int64_t src_width, int64_t src_height, int channels, const RowSource& source,
                         ImageView dst, const AxisWeights& wx, const AxisWeights& wy, int threads,
                         const RowsDone& done = {}, const HelpWork& help = {});

// The same from rows already in memory (a view, read where they are: no
// copies), into dst.
void resample_concurrent(ConstImageView src, ImageView dst, const AxisWeights& wx, const AxisWeights& wy,
                         int threads, const RowsDone& done = {}, const HelpWork& help = {});

// Convenience: builds the plans and returns a new image.
Image resample(ConstImageView src, int64_t out_width, int64_t out_height,
               const ResampleOptions& options);

}  // namespace mip
