// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/image.h"

#include "mip/error.h"

#include <algorithm>
#include <cstdlib>
#include <sys/mman.h>
#include <limits>
#include <new>

namespace mip {

namespace {

// Large images get 2 MiB-aligned memory marked for transparent huge pages: a
// fresh level or scratch image is first touched by the resampler's threads,
// and with 4 KiB pages those page faults (serialised in the kernel) cost about
// as much as the filtering of a box level.
constexpr size_t huge_page = size_t(2) << 20;

float* allocate_floats(size_t count)
{
    const size_t bytes = count * sizeof(float);
    if (bytes < 2 * huge_page) {
        void* p = std::malloc(bytes ? bytes : 1);
        if (!p)
            throw std::bad_alloc();
        return static_cast<float*>(p);
    }
    const size_t rounded = (bytes + huge_page - 1) / huge_page * huge_page;
    void* p = std::aligned_alloc(huge_page, rounded);
    if (!p)
        throw std::bad_alloc();
    madvise(p, rounded, MADV_HUGEPAGE);  // advice only: ignored where unsupported
    return static_cast<float*>(p);
}

}  // namespace

void Image::Free::operator()(float* p) const { std::free(p); }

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
        m_pixels.reset(allocate_floats(m_size));
    } catch (const std::bad_alloc&) {
        throw Error("out of memory for a " + std::to_string(width) + "x" + std::to_string(height) +
                    "x" + std::to_string(channels) + " float image");
    } catch (const std::length_error&) {
        throw Error("image size " + std::to_string(width) + "x" + std::to_string(height) +
                    " overflows");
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
