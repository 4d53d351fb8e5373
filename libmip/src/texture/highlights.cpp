// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/texture/highlights.h"

#include "mip/core/parallel.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace mip {

namespace {

constexpr double knee = 0.18, a = -0.54576885700225830078, b = 0.18351669609546661377, c = 284.3577880859375;

}  // namespace

double range_compress(double x)
{
    const double m = std::abs(x);
    return m <= knee ? x : std::copysign(a + b * std::log(c * m + 1.0), x);
}

double range_expand(double y)
{
    const double m = std::abs(y);
    return m <= knee ? y : std::copysign((std::exp((m - a) / b) - 1.0) / c, y);
}

ResampleSource range_compressed(const ResampleSource& source, int alpha_channel)
{
    const RowSource rows = [source, alpha_channel](int64_t y0, ImageView out) {
        if (source.rows) {
            source.rows(y0, out);
        } else {
            for (int64_t y = 0; y < out.height; ++y)
                for (int64_t x = 0; x < out.width; ++x)
                    std::memcpy(out.pixel(x, y), source.view.pixel(x, y0 + y), size_t(out.channels) * sizeof(float));
        }
        for (int64_t y = 0; y < out.height; ++y)
            for (int64_t x = 0; x < out.width; ++x) {
                float* p = out.pixel(x, y);
                for (int k = 0; k < out.channels; ++k)
                    if (k != alpha_channel)
                        p[k] = float(range_compress(p[k]));
            }
    };
    return ResampleSource(source.width, source.height, source.channels, rows);
}

void range_expand_and_clamp(ImageView level, int alpha_channel, int threads)
{
    parallel_for(level.height, threads, [&](int64_t y0, int64_t y1) {
        for (int64_t y = y0; y < y1; ++y)
            for (int64_t x = 0; x < level.width; ++x) {
                float* p = level.pixel(x, y);
                for (int k = 0; k < level.channels; ++k)
                    p[k] = k == alpha_channel ? std::clamp(p[k], 0.0f, 1.0f)
                                              : std::max(0.0f, float(range_expand(p[k])));
            }
    });
}

}  // namespace mip
