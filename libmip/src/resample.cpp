// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/resample.h"

#include "mip/error.h"
#include "mip/parallel.h"

#include <algorithm>
#include <cstring>

namespace mip {

namespace {

// Horizontal pass over rows [y0, y1) for a channel count known at compile time
// (C > 0) or at run time (C == 0).
template <int C>
void horizontal_rows(ConstImageView src, ImageView dst, const AxisWeights& wx, int64_t y0,
                     int64_t y1)
{
    const int channels = C > 0 ? C : src.channels;
    const int32_t* index = wx.indices();
    const float* weight = wx.weights();
    for (int64_t y = y0; y < y1; ++y) {
        const float* in = src.row(y);
        float* out = dst.row(y);
        for (int64_t x = 0; x < dst.width; ++x, out += channels) {
            const int64_t b = wx.begin(x), e = wx.end(x);
            float acc[C > 0 ? C : 1];
            if constexpr (C > 0) {
                for (int c = 0; c < C; ++c)
                    acc[c] = 0.0f;
                for (int64_t k = b; k < e; ++k) {
                    const float* p = in + int64_t(index[k]) * C;
                    const float w = weight[k];
                    for (int c = 0; c < C; ++c)
                        acc[c] += w * p[c];
                }
                for (int c = 0; c < C; ++c)
                    out[c] = acc[c];
            } else {
                for (int c = 0; c < channels; ++c) {
                    float sum = 0.0f;
                    for (int64_t k = b; k < e; ++k)
                        sum += weight[k] * in[int64_t(index[k]) * channels + c];
                    out[c] = sum;
                }
                (void)acc;
            }
        }
    }
}

using HorizontalFn = void (*)(ConstImageView, ImageView, const AxisWeights&, int64_t, int64_t);

// Chosen once per call, never per pixel.
HorizontalFn pick_horizontal(int channels)
{
    switch (channels) {
    case 1: return horizontal_rows<1>;
    case 2: return horizontal_rows<2>;
    case 3: return horizontal_rows<3>;
    case 4: return horizontal_rows<4>;
    default: return horizontal_rows<0>;
    }
}

// Vertical pass over output rows [y0, y1): each output row is a weighted sum of
// whole input rows, a loop the compiler vectorises.
// Output row `row` (of dst) from plan row y: the weighted sum of the input rows
// row_of(index) gives. Both the in-memory pass and the streamed one use this,
// so their arithmetic is the same by construction.
template <class RowOf>
void vertical_row(RowOf row_of, float* out, int64_t n, const AxisWeights& wy, int64_t y)
{
    const int32_t* index = wy.indices();
    const float* weight = wy.weights();
    const int64_t b = wy.begin(y), e = wy.end(y);
    if (b == e) {
        std::fill(out, out + n, 0.0f);
        return;
    }
    // In chunks that stay in L1 across the taps; each value still sums its taps
    // in order, so the result does not depend on the chunking.
    constexpr int64_t chunk = 2048;
    for (int64_t i0 = 0; i0 < n; i0 += chunk) {
        const int64_t i1 = std::min(n, i0 + chunk);
        {
            const float* in = row_of(index[b]);
            const float w = weight[b];
            for (int64_t i = i0; i < i1; ++i)
                out[i] = w * in[i];
        }
        for (int64_t k = b + 1; k < e; ++k) {
            const float* in = row_of(index[k]);
            const float w = weight[k];
            for (int64_t i = i0; i < i1; ++i)
                out[i] += w * in[i];
        }
    }
}

void vertical_rows(ConstImageView src, ImageView dst, const AxisWeights& wy, int64_t y0, int64_t y1)
{
    for (int64_t y = y0; y < y1; ++y)
        vertical_row([&](int32_t j) { return src.row(j); }, dst.row(y), dst.width * dst.channels, wy, y);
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
        Image scratch = Image::uninitialized(src.width, dst.height, src.channels);
        const ImageView tmp = scratch.view();
        parallel_for(tmp.height, threads, [&](int64_t y0, int64_t y1) { vertical_rows(src, tmp, wy, y0, y1); });
        parallel_for(dst.height, threads, [&](int64_t y0, int64_t y1) { horizontal(tmp, dst, wx, y0, y1); });
    }
}

void resample_rows(int64_t src_width, int64_t src_height, int channels, const RowSource& source, ImageView dst,
                   const AxisWeights& wx, const AxisWeights& wy, int threads, const RowsDone& done)
{
    MIP_ASSERT(src_width == wx.in_size() && src_height == wy.in_size());
    MIP_ASSERT(dst.width == wx.out_size() && dst.height == wy.out_size() && dst.channels == channels);
    // Output rows in bands; each band fetches the input rows its taps need (as
    // runs of consecutive rows), then runs the same passes as resample().
    const int64_t band = std::max<int64_t>(1, std::min<int64_t>(dst.height, (int64_t(8) << 20) /
                                                                            std::max<int64_t>(1, src_width * channels * 4 * 2)));
    const HorizontalFn horizontal = pick_horizontal(channels);
    // The input rows each band of output rows needs, sorted and distinct.
    const auto rows_needed = [&](int64_t y0, int64_t y1) {
        std::vector<int32_t> needed;
        for (int64_t y = y0; y < y1; ++y)
            for (int64_t k = wy.begin(y); k < wy.end(y); ++k)
                needed.push_back(wy.indices()[k]);
        std::sort(needed.begin(), needed.end());
        needed.erase(std::unique(needed.begin(), needed.end()), needed.end());
        return needed;
    };
    // One buffer for the input rows and one for the vertical pass, sized for the
    // largest band and reused: fresh allocations per band cost page faults.
    size_t most = 1;
    for (int64_t y0 = 0; y0 < dst.height; y0 += band)
        most = std::max(most, rows_needed(y0, std::min(dst.height, y0 + band)).size());
    Image rows_buffer = Image::uninitialized(src_width, int64_t(most), channels);
    // The last output row that reads each source row (-1: none does).
    std::vector<int64_t> last_use;
    if (done) {
        last_use.assign(size_t(src_height), -1);
        for (int64_t y = 0; y < dst.height; ++y)
            for (int64_t k = wy.begin(y); k < wy.end(y); ++k)
                last_use[size_t(wy.indices()[k])] = y;
    }
    // Calls done() on the runs of source rows whose last use is in [y0, y1).
    const auto release = [&](int64_t y0, int64_t y1) {
        int64_t run = -1;
        for (int64_t r = 0; r <= src_height; ++r) {
            const bool now = r < src_height && (last_use[size_t(r)] < 0 ? y0 == 0 : last_use[size_t(r)] >= y0 &&
                                                                                      last_use[size_t(r)] < y1);
            if (now && run < 0)
                run = r;
            if (!now && run >= 0) {
                done(run, r);
                run = -1;
            }
        }
    };
    Image tmp_buffer = Image::uninitialized(src_width, std::min(band, dst.height), channels);
    for (int64_t y0 = 0; y0 < dst.height; y0 += band) {
        const int64_t y1 = std::min(dst.height, y0 + band);
        const std::vector<int32_t> needed = rows_needed(y0, y1);
        const Image& rows = rows_buffer;
        for (size_t i = 0; i < needed.size();) {
            size_t j = i + 1;
            while (j < needed.size() && needed[j] == needed[j - 1] + 1)
                ++j;
            ImageView run = rows_buffer.view();
            run.data = rows_buffer.row(int64_t(i));
            run.height = int64_t(j - i);
            source(needed[i], run);
            i = j;
        }
        auto compact = [&](int32_t index) {
            return int64_t(std::lower_bound(needed.begin(), needed.end(), index) - needed.begin());
        };
        ImageView out = dst;
        out.data = dst.row(y0);
        out.height = y1 - y0;
        if (wy.is_identity()) {
            // Rows map to themselves: horizontal pass only (or a copy).
            ConstImageView in = rows.view();
            in.height = out.height;
            if (wx.is_identity()) {
                for (int64_t y = 0; y < out.height; ++y)
                    std::memcpy(out.row(y), in.row(y), size_t(src_width * channels) * sizeof(float));
            } else {
                parallel_for(out.height, threads, [&](int64_t a, int64_t b) { horizontal(in, out, wx, a, b); });
            }
            if (done)
                release(y0, y1);
            continue;
        }
        // Vertical pass from the compact rows, output row by output row.
        ImageView tmp = tmp_buffer.view();
        tmp.height = out.height;
        if (wx.is_identity())
            tmp = out;
        parallel_for(out.height, threads, [&](int64_t a, int64_t b) {
            for (int64_t r = a; r < b; ++r)
                vertical_row([&](int32_t j) { return static_cast<const float*>(rows.row(compact(j))); }, tmp.row(r),
                             src_width * channels, wy, y0 + r);
        });
        if (!wx.is_identity())
            parallel_for(out.height, threads, [&](int64_t a, int64_t b) { horizontal(tmp, out, wx, a, b); });
        if (done)
            release(y0, y1);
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
