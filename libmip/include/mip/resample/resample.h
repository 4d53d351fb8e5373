// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Separable resampling of float images: one entry point, from an image or rows
// read on demand, into an image or rows handed on, parallel over output rows
// so the result is bit-identical for any thread count. Weight semantics are
// those of axis_weights.h.

#include "mip/resample/axis_weights.h"
#include "mip/core/filter.h"
#include "mip/core/image.h"
#include "mip/core/wrap.h"

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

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

// The method as the resample tool and the Python package name it: "point" or
// a filter's name (resample_method_names()), and a supersampling count (N x
// N samples; 0: none, the name decides). False, options unchanged, for an
// unknown name.
bool set_resample_method(ResampleOptions& options, std::string_view name, int supersample);
// The filters' names and "point".
std::string resample_method_names();

// The plan of one axis for these options.
AxisWeights axis_plan(int64_t in_size, int64_t out_size, WrapMode wrap, const ResampleOptions& options);

// Fills out (source width x out.height rows) with source rows [y0, y0 + out.height).
using RowSource = std::function<void(int64_t y0, ImageView out)>;

// Told of a few finished output rows [y0, y0 + rows.height); their memory is
// reused for the next ones, so the sink may change them in place but must not
// keep them.
using RowSink = std::function<void(int64_t y0, ImageView rows)>;

// Where a resample's input rows come from: an image in memory, read where it
// is (pixel_stride == channels; rows may be strided), or a RowSource called
// for one row at a time, from several workers at once for different rows.
struct ResampleSource {
    ResampleSource(ConstImageView image) : width(image.width), height(image.height), channels(image.channels), view(image)
    {
    }
    ResampleSource(ImageView image) : ResampleSource(ConstImageView(image)) {}
    ResampleSource(int64_t w, int64_t h, int c, RowSource source) : width(w), height(h), channels(c), rows(std::move(source))
    {
    }
    int64_t width = 0, height = 0;
    int channels = 0;
    ConstImageView view{};  // data null: rows
    RowSource rows;
};

// Where its output rows go: into an image in memory (pixel_stride ==
// channels), or a few at a time to a RowSink, called from several workers at
// once and for the rows in no particular order.
struct ResampleSink {
    ResampleSink(ImageView image) : view(image) {}
    ResampleSink(RowSink sink) : rows(std::move(sink)) {}
    ImageView view{};  // data null: rows
    RowSink rows;
};

// The one resampler: source (wx.in_size() x wy.in_size()) through the plans
// into sink (wx.out_size() x wy.out_size()), with the source's channel count.
// The output rows are split into parts the workers take in turn, each
// computing a few rows at a time from the source rows they read (through a
// small cache of its own when the source is a RowSource): the vertical pass
// first, then the horizontal one. Every output value is the same whatever the
// source, the sink, the thread count or which worker took which part.
// threads 0: all hardware threads.
void resample(const ResampleSource& source, const ResampleSink& sink, const AxisWeights& wx,
              const AxisWeights& wy, int threads = 0);

// Convenience: builds the plans and returns a new image.
Image resample(ConstImageView src, int64_t out_width, int64_t out_height,
               const ResampleOptions& options);

}  // namespace mip
