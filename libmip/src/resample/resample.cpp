// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/resample/resample.h"

#include "mip/core/error.h"
#include "mip/core/parallel.h"
#include "resample/passes.h"

#include <algorithm>
#include <cstring>

namespace mip {

using namespace detail;

namespace {

void vertical_rows(ConstImageView src, ImageView dst, const AxisWeights& wy, int64_t y0, int64_t y1)
{
    vertical_block([&](int32_t j) { return src.row(j); }, [&](int64_t y) { return dst.row(y); },
                   dst.width * dst.channels, wy, y0, y0, y1);
}

}  // namespace

void resample(ConstImageView src, ImageView dst, const AxisWeights& wx, const AxisWeights& wy,
              int threads, PassOrder order)
{
    MIP_ASSERT(src.channels == dst.channels && src.channels > 0);
    MIP_ASSERT(src.pixel_stride == src.channels && dst.pixel_stride == dst.channels);
    MIP_ASSERT(src.width == wx.in_size() && src.height == wy.in_size());
    MIP_ASSERT(dst.width == wx.out_size() && dst.height == wy.out_size());

    if (wx.is_identity() && wy.is_identity()) {
        for (int64_t y = 0; y < src.height; ++y)
            std::memcpy(dst.row(y), src.row(y), size_t(src.width * src.channels) * sizeof(float));
        return;
    }
    if (wy.is_identity()) {
        parallel_for(dst.height, threads, [&](int64_t y0, int64_t y1) {
            pick_horizontal(src.channels)(src, dst, wx, y0, y1);
        });
        return;
    }
    if (wx.is_identity()) {
        parallel_for(dst.height, threads,
                     [&](int64_t y0, int64_t y1) { vertical_rows(src, dst, wy, y0, y1); });
        return;
    }
    // Both axes change. The vertical pass sums whole rows (contiguous, vectorised)
    // and costs about a quarter of the horizontal pass per tap, so the order that
    // puts the larger amount of work in the vertical pass wins. The choice
    // depends on the sizes and plans only, never on the thread count.
    const double taps_x = double(wx.end(wx.out_size() - 1)) / double(wx.out_size());
    const double taps_y = double(wy.end(wy.out_size() - 1)) / double(wy.out_size());
    const double vertical_cost = 0.25;
    const double h_first = double(src.height) * double(dst.width) * taps_x +
                           vertical_cost * double(dst.height) * double(dst.width) * taps_y;
    const double v_first = vertical_cost * double(dst.height) * double(src.width) * taps_y +
                           double(dst.height) * double(dst.width) * taps_x;
    const HorizontalFn horizontal = pick_horizontal(src.channels);
    if (order == PassOrder::Cheapest && h_first <= v_first) {
        Image scratch = Image::uninitialized(dst.width, src.height, src.channels);
        const ImageView tmp = scratch.view();
        parallel_for(tmp.height, threads, [&](int64_t y0, int64_t y1) { horizontal(src, tmp, wx, y0, y1); });
        parallel_for(dst.height, threads, [&](int64_t y0, int64_t y1) { vertical_rows(tmp, dst, wy, y0, y1); });
    } else {
        // A few output rows at a time through both passes, the vertical rows in
        // a small buffer of each thread's: no src.width x dst.height scratch to
        // fault in, and the source rows neighbouring outputs share stay in L2.
        constexpr int64_t block = 4;
        parallel_for(dst.height, threads, [&](int64_t y0, int64_t y1) {
            Image rows = Image::uninitialized(src.width, std::min(block, y1 - y0), src.channels);
            for (int64_t b0 = y0; b0 < y1; b0 += block) {
                const int64_t b1 = std::min(y1, b0 + block);
                ImageView tmp = rows.view();
                tmp.height = b1 - b0;
                vertical_block([&](int32_t j) { return src.row(j); }, [&](int64_t y) { return tmp.row(y - b0); },
                               src.width * src.channels, wy, b0, b0, b1);
                ImageView out = dst;
                out.data = dst.row(b0);
                out.height = b1 - b0;
                horizontal(tmp, out, wx, 0, b1 - b0);
            }
        });
    }
}

AxisWeights axis_plan(int64_t in_size, int64_t out_size, WrapMode wrap, const ResampleOptions& options)
{
    switch (options.method) {
    case ResampleMethod::Filter: return AxisWeights(in_size, out_size, options.filter, wrap);
    case ResampleMethod::Point:
        return AxisWeights(in_size, out_size, wrap,
                           [&](int64_t i) { return point_taps(in_size, out_size, i); });
    case ResampleMethod::Supersample:
        if (options.samples < 1)
            throw UsageError("supersampling needs at least one sample per axis");
        return AxisWeights(in_size, out_size, wrap, [&](int64_t i) {
            return supersample_taps(in_size, out_size, i, options.samples);
        });
    }
    MIP_UNREACHABLE("unhandled ResampleMethod");
}

Image resample(ConstImageView src, int64_t out_width, int64_t out_height,
               const ResampleOptions& options)
{
    const AxisWeights wx = axis_plan(src.width, out_width, options.wrap_x, options);
    const AxisWeights wy = axis_plan(src.height, out_height, options.wrap_y, options);
    Image out = Image::uninitialized(out_width, out_height, src.channels);
    resample(src, out.view(), wx, wy, options.threads);
    return out;
}

}  // namespace mip
