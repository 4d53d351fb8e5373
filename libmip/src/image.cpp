// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/image.h"

#include "mip/buffer.h"
#include "mip/error.h"

#include <algorithm>
#include <limits>
#include <new>

#include <sys/mman.h>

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
        detail::advise_huge_pages(m_pixels.get(), m_size * sizeof(float));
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

namespace detail {

void advise_huge_pages(void* p, size_t bytes) noexcept
{
    constexpr size_t large = size_t(8) << 20, page = 4096;
    if (bytes < large)
        return;
    const uintptr_t first = (reinterpret_cast<uintptr_t>(p) + page - 1) & ~uintptr_t(page - 1);
    const uintptr_t last = (reinterpret_cast<uintptr_t>(p) + bytes) & ~uintptr_t(page - 1);
    if (last > first)
        madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);  // advice only: errors ignored
}

}  // namespace detail

}  // namespace mip
