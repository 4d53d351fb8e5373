// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// The arithmetic of a separable resample's two passes, apart from the
// scheduling that runs them (resample.cpp): the same kernels whichever pass
// goes first and wherever the rows come from.

#include "mip/core/image.h"
#include "mip/resample/axis_weights.h"
#include "resample/row_kernels.h"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace mip::detail {

// Horizontal pass over rows [y0, y1) of src into dst.
using HorizontalFn = void (*)(ConstImageView, ImageView, const AxisWeights&, int64_t, int64_t);
// Chosen once per call, never per pixel.
HorizontalFn pick_horizontal(int channels);

// Vertical pass over output rows [y0, y1): each output row is a weighted sum of
// whole input rows (detail::weighted_rows). Output row y (plan row
// plan_y0 + (y - y0)) goes to out_row(y); input row j is row_of(j). Both the
// Column chunks outside, rows inside: the input rows a block of output rows
// shares are read from L2 by each of them rather than from memory. Each value
// still sums its taps in order, so the result depends on neither the chunking
// nor the rows in the block.
template <class RowOf, class OutRow>
void vertical_block(RowOf row_of, OutRow out_row, int64_t n, const AxisWeights& wy, int64_t plan_y0, int64_t y0,
                    int64_t y1, int64_t chunk = 1024)
{
    const int32_t* index = wy.indices();
    const float* weight = wy.weights();
    // Each output row's tap rows, offset to the chunk.
    constexpr int64_t on_stack = 32;
    const float* few[on_stack];
    std::vector<const float*> many;
    for (int64_t i0 = 0; i0 < n; i0 += chunk) {
        const int64_t i1 = std::min(n, i0 + chunk);
        for (int64_t y = y0; y < y1; ++y) {
            float* out = out_row(y);
            const int64_t b = wy.begin(plan_y0 + (y - y0)), e = wy.end(plan_y0 + (y - y0));
            if (b == e) {
                std::fill(out + i0, out + i1, 0.0f);
                continue;
            }
            if (e - b > on_stack && int64_t(many.size()) < e - b)
                many.resize(size_t(e - b));
            const float** rows = e - b > on_stack ? many.data() : few;
            for (int64_t k = b; k < e; ++k)
                rows[k - b] = row_of(index[k]) + i0;
            detail::weighted_rows(out + i0, rows, weight + b, e - b, i1 - i0);
        }
    }
}

}  // namespace mip::detail
