// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/texture/sharpen.h"

#include "mip/core/parallel.h"

#include <cmath>

namespace mip {

void sharpen_level(ImageView level, double amount, WrapMode wrap_s, WrapMode wrap_t, int alpha_channel, int threads)
{
    const double side = std::exp(-8.0 / 9.0), total = 1.0 + 2.0 * side;
    const double taps[3] = {side / total, 1.0 / total, side / total};
    const Image source = [&] {
        Image copy = Image::uninitialized(level.width, level.height, level.channels);
        for (int64_t y = 0; y < level.height; ++y)
            for (int64_t x = 0; x < level.width; ++x)
                for (int c = 0; c < level.channels; ++c)
                    copy.at(x, y, c) = level.pixel(x, y)[c];
        return copy;
    }();
    parallel_for(level.height, threads, [&](int64_t y0, int64_t y1) {
        for (int64_t y = y0; y < y1; ++y) {
            // The 3x3 neighbourhood's wrapped rows, then columns, once per
            // texel (-1: outside a black edge); the sums in the same order.
            int64_t sy[3];
            for (int j = -1; j <= 1; ++j)
                sy[j + 1] = wrap_index(wrap_t, y + j, level.height);
            for (int64_t x = 0; x < level.width; ++x) {
                int64_t sx[3];
                for (int i = -1; i <= 1; ++i)
                    sx[i + 1] = wrap_index(wrap_s, x + i, level.width);
                for (int c = 0; c < level.channels; ++c) {
                    if (c == alpha_channel)
                        continue;
                    double blurred = 0;
                    for (int j = 0; j < 3; ++j)
                        for (int i = 0; i < 3; ++i)
                            if (sx[i] >= 0 && sy[j] >= 0)
                                blurred += taps[j] * taps[i] * source.at(sx[i], sy[j], c);
                    const double v = source.at(x, y, c);
                    level.pixel(x, y)[c] = float(v + amount * (v - blurred));
                }
            }
        }
    });
}

}  // namespace mip
