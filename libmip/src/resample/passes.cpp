// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "resample/passes.h"

namespace mip::detail {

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

// Three or four channels through detail::horizontal_row3/4 (row_kernels.h):
// bit-identical to horizontal_rows<C>.
template <int C>
void horizontal_rows_v4(ConstImageView src, ImageView dst, const AxisWeights& wx, int64_t y0, int64_t y1)
{
    static_assert(C == 3 || C == 4);
    for (int64_t y = y0; y < y1; ++y)
        (C == 3 ? detail::horizontal_row3 : detail::horizontal_row4)(
            src.row(y), src.width, dst.row(y), dst.width, wx.offsets(), wx.indices(), wx.weights(), wx.run_starts());
}

}  // namespace

HorizontalFn pick_horizontal(int channels)
{
    switch (channels) {
    case 1: return horizontal_rows<1>;
    case 2: return horizontal_rows<2>;
    case 3: return horizontal_rows_v4<3>;
    case 4: return horizontal_rows_v4<4>;
    default: return horizontal_rows<0>;
    }
}


}  // namespace mip::detail
