// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/texture/normal_map.h"

#include "mip/core/error.h"
#include "mip/core/parallel.h"

#include <cmath>

namespace mip {

namespace {

template <class F>
void for_each_texel(ImageView image, int threads, F f)
{
    parallel_for(image.height, threads, [&](int64_t y0, int64_t y1) {
        for (int64_t y = y0; y < y1; ++y) {
            float* p = image.row(y);
            for (int64_t x = 0; x < image.width; ++x, p += image.pixel_stride)
                f(p);
        }
    });
}

}  // namespace

void decode_normals(ImageView image, bool integer_source, int threads)
{
    if (image.channels < 3)
        throw Error("a normal map needs three channels, this image has " + std::to_string(image.channels));
    if (!integer_source)
        return;
    for_each_texel(image, threads, [](float* p) {
        for (int c = 0; c < 3; ++c)
            p[c] = 2.0f * p[c] - 1.0f;
    });
}

void renormalize(ImageView image, int threads)
{
    for_each_texel(image, threads, [](float* p) {
        const double len = std::sqrt(double(p[0]) * p[0] + double(p[1]) * p[1] + double(p[2]) * p[2]);
        if (len > 1e-12 && std::isfinite(len)) {
            for (int c = 0; c < 3; ++c)
                p[c] = float(p[c] / len);
        } else {
            p[0] = 0.0f;
            p[1] = 0.0f;
            p[2] = 1.0f;
        }
    });
}

void encode_normals(ImageView image, bool integer_target, int threads)
{
    if (!integer_target)
        return;
    for_each_texel(image, threads, [](float* p) {
        for (int c = 0; c < 3; ++c)
            p[c] = 0.5f * (p[c] + 1.0f);
    });
}

}  // namespace mip
