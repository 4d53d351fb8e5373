// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Images inside libmip are float, channel-interleaved, row-major. Pixel (x, y)
// covers [x, x+1) x [y, y+1); its centre is (x + 0.5, y + 0.5). Row 0 is the top
// of the image as files store it.
//
// mip::Image owns its pixels; ImageView / ConstImageView are non-owning windows
// with explicit strides (in floats), which algorithms take.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace mip {

struct ConstImageView {
    const float* data = nullptr;
    int64_t width = 0;
    int64_t height = 0;
    int channels = 0;
    int64_t pixel_stride = 0;  // floats from one pixel to the next
    int64_t row_stride = 0;    // floats from one row to the next

    const float* row(int64_t y) const { return data + y * row_stride; }
    const float* pixel(int64_t x, int64_t y) const { return data + y * row_stride + x * pixel_stride; }
};

struct ImageView {
    float* data = nullptr;
    int64_t width = 0;
    int64_t height = 0;
    int channels = 0;
    int64_t pixel_stride = 0;
    int64_t row_stride = 0;

    float* row(int64_t y) const { return data + y * row_stride; }
    float* pixel(int64_t x, int64_t y) const { return data + y * row_stride + x * pixel_stride; }
    operator ConstImageView() const
    {
        return {data, width, height, channels, pixel_stride, row_stride};
    }
};

class Image {
public:
    Image() = default;
    // Zero-filled. Throws mip::Error when the size overflows or cannot be allocated.
    Image(int64_t width, int64_t height, int channels);
    // Not filled: for outputs that are written whole (resampler passes, decoded
    // levels), sparing a pass over memory that is about to be overwritten.
    static Image uninitialized(int64_t width, int64_t height, int channels);

    Image(const Image& other);
    Image& operator=(const Image& other);
    Image(Image&&) noexcept = default;
    Image& operator=(Image&&) noexcept = default;

    int64_t width() const { return m_width; }
    int64_t height() const { return m_height; }
    int channels() const { return m_channels; }
    bool empty() const { return m_size == 0; }
    size_t size() const { return m_size; }  // floats

    float* data() { return m_pixels.get(); }
    const float* data() const { return m_pixels.get(); }
    float* row(int64_t y) { return m_pixels.get() + size_t(y * m_width * m_channels); }
    const float* row(int64_t y) const { return m_pixels.get() + size_t(y * m_width * m_channels); }
    float& at(int64_t x, int64_t y, int c) { return m_pixels[index(x, y, c)]; }
    float at(int64_t x, int64_t y, int c) const { return m_pixels[index(x, y, c)]; }

    ImageView view();
    ConstImageView view() const;

private:
    size_t index(int64_t x, int64_t y, int c) const
    {
        return size_t((y * m_width + x) * m_channels + c);
    }

    struct NoFill {};
    Image(int64_t width, int64_t height, int channels, NoFill);

    int64_t m_width = 0;
    int64_t m_height = 0;
    int m_channels = 0;
    size_t m_size = 0;
    std::unique_ptr<float[]> m_pixels;
};

}  // namespace mip
