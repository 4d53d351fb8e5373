// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/texture/detect.h"

#include "mip/core/error.h"

#include <algorithm>

namespace mip {

bool is_constant(ConstImageView image, std::vector<float>* value)
{
    const float* first = image.pixel(0, 0);
    for (int64_t y = 0; y < image.height; ++y) {
        const float* p = image.row(y);
        for (int64_t x = 0; x < image.width; ++x, p += image.pixel_stride)
            if (!std::equal(p, p + image.channels, first))
                return false;
    }
    if (value)
        value->assign(first, first + image.channels);
    return true;
}

bool is_opaque(ConstImageView image, int alpha_channel)
{
    if (alpha_channel < 0 || alpha_channel >= image.channels)
        return false;
    for (int64_t y = 0; y < image.height; ++y) {
        const float* p = image.row(y);
        for (int64_t x = 0; x < image.width; ++x, p += image.pixel_stride)
            if (p[alpha_channel] != 1.0f)
                return false;
    }
    return true;
}

bool is_monochrome(ConstImageView image, int alpha_channel)
{
    if (image.channels < 3 || (alpha_channel >= 0 && alpha_channel < 3))
        return false;
    for (int64_t y = 0; y < image.height; ++y) {
        const float* p = image.row(y);
        for (int64_t x = 0; x < image.width; ++x, p += image.pixel_stride)
            if (p[0] != p[1] || p[0] != p[2])
                return false;
    }
    return true;
}

Image keep_channels(ConstImageView image, const std::vector<int>& channels)
{
    MIP_ASSERT(!channels.empty());
    Image out(image.width, image.height, int(channels.size()));
    for (int64_t y = 0; y < image.height; ++y)
        for (int64_t x = 0; x < image.width; ++x) {
            const float* p = image.pixel(x, y);
            for (size_t k = 0; k < channels.size(); ++k)
                out.at(x, y, int(k)) = p[channels[k]];
        }
    return out;
}

}  // namespace mip
