// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/core/image.h"

#include "mip/core/error.h"

#include <algorithm>
#include <limits>
#include <new>

namespace mip {

Image::Image(int64_t width, int64_t height, int channels) : Image(width, height, channels, NoFill{})
{
    std::fill_n(m_pixels.get(), m_size, 0.0f);
}

Image Image::uninitialized(int64_t width, int64_t height, int channels)
{
    return Image(width, height, channels, NoFill{});
}

Image::Image(const Image& other) : Image()
{
    *this = other;
}

Image& Image::operator=(const Image& other)
{
    if (this == &other)
        return *this;
    if (other.empty()) {
        *this = Image();
        return *this;
    }
    Image copy(other.m_width, other.m_height, other.m_channels, NoFill{});
    std::copy_n(other.m_pixels.get(), other.m_size, copy.m_pixels.get());
    *this = std::move(copy);
    return *this;
}

Image::Image(int64_t width, int64_t height, int channels, NoFill)
    : m_width(width), m_height(height), m_channels(channels)
{
    if (width <= 0 || height <= 0 || channels <= 0)
        throw Error("image size " + std::to_string(width) + "x" + std::to_string(height) + "x" +
                    std::to_string(channels) + " is empty");
    const int64_t limit = std::numeric_limits<int64_t>::max() / int64_t(sizeof(float));
    if (width > limit / height || width * height > limit / channels)
        throw Error("image size " + std::to_string(width) + "x" + std::to_string(height) +
                    " overflows");
    try {
        m_size = size_t(width * height * channels);
        m_pixels.reset(new float[m_size]);
    } catch (const std::bad_alloc&) {
        throw Error("out of memory for a " + std::to_string(width) + "x" + std::to_string(height) +
                    "x" + std::to_string(channels) + " float image");
    }
}

ImageView Image::view()
{
    return {m_pixels.get(), m_width, m_height, m_channels, m_channels, m_width * m_channels};
}

ConstImageView Image::view() const
{
    return {m_pixels.get(), m_width, m_height, m_channels, m_channels, m_width * m_channels};
}


}  // namespace mip
