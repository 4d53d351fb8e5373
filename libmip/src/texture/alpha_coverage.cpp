// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/texture/alpha_coverage.h"

#include "mip/core/error.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

namespace mip {

double alpha_coverage(ConstImageView image, int alpha_channel, float threshold)
{
    MIP_ASSERT(alpha_channel >= 0 && alpha_channel < image.channels);
    uint64_t n = 0;
    for (int64_t y = 0; y < image.height; ++y) {
        const float* p = image.row(y);
        for (int64_t x = 0; x < image.width; ++x, p += image.pixel_stride)
            n += p[alpha_channel] >= threshold;
    }
    return double(n) / (double(image.width) * double(image.height));
}

double preserve_alpha_coverage(ImageView image, int alpha_channel, float threshold, double target)
{
    MIP_ASSERT(alpha_channel >= 0 && alpha_channel < image.channels);
    const int64_t texels = image.width * image.height;
    const int64_t wanted = std::llround(target * double(texels));
    if (wanted <= 0 || threshold <= 0.0f)
        return 1.0;
    std::vector<float> alphas;
    alphas.reserve(size_t(texels));
    for (int64_t y = 0; y < image.height; ++y) {
        const float* p = image.row(y);
        for (int64_t x = 0; x < image.width; ++x, p += image.pixel_stride)
            alphas.push_back(p[alpha_channel]);
    }
    // The wanted-th largest alpha must reach the threshold after scaling.
    std::nth_element(alphas.begin(), alphas.begin() + (wanted - 1), alphas.end(), std::greater<float>());
    const float pivot = alphas[size_t(wanted - 1)];
    if (!(pivot > 0.0f))
        return 1.0;
    const double scale = double(threshold) / double(pivot);
    for (int64_t y = 0; y < image.height; ++y) {
        float* p = image.row(y);
        for (int64_t x = 0; x < image.width; ++x, p += image.pixel_stride) {
            const float a = p[alpha_channel];
            // Rounding up so the pivot itself lands on the threshold, not just under.
            float scaled = std::min(1.0f, float(double(a) * scale));
            if (a == pivot)
                scaled = std::max(scaled, std::min(1.0f, threshold));
            const float ratio = a > 0.0f ? scaled / a : 0.0f;
            for (int c = 0; c < std::min(image.channels, 3); ++c)
                if (c != alpha_channel)
                    p[c] *= ratio;
            p[alpha_channel] = scaled;
        }
    }
    return scale;
}

}  // namespace mip
