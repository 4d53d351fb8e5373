// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// Alpha and the colour range: premultiplying and its inverse, and the clamp
// of colour below a floor and alpha outside its range (counted), with the
// range a half or float level 0 widens.

#include "color/srgb_tables.h"
#include "mip/core/error.h"
#include "mip/core/parallel.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace mip {

using namespace detail;

namespace {

// f(pixel, colour channels, alpha) over every pixel, rows split over threads.
template <class F>
void for_each_alpha_pixel(ImageView image, int alpha_channel, int threads, F f)
{
    if (alpha_channel < 0 || alpha_channel >= image.channels)
        return;
    const std::vector<int> cc = color_channels(image.channels, alpha_channel);
    parallel_for(image.height, threads, [&](int64_t y0, int64_t y1) {
        for (int64_t y = y0; y < y1; ++y) {
            float* p = image.row(y);
            for (int64_t x = 0; x < image.width; ++x, p += image.pixel_stride)
                f(p, cc, p[alpha_channel]);
        }
    });
}

}  // namespace

void premultiply(ImageView image, int alpha_channel, int threads)
{
    for_each_alpha_pixel(image, alpha_channel, threads, [](float* p, const std::vector<int>& cc, float a) {
        for (int c : cc)
            p[c] *= a;
    });
}

void unpremultiply(ImageView image, int alpha_channel, int threads)
{
    for_each_alpha_pixel(image, alpha_channel, threads, [](float* p, const std::vector<int>& cc, float a) {
        for (int c : cc)
            p[c] = a > 0.0f ? p[c] / a : 0.0f;
    });
}

namespace {

// The colour range: colour >= r.color_floor, alpha in [r.alpha_low,
// r.alpha_high]. Counts the values of one pixel outside it and, with Fix,
// moves them inside.
template <bool Fix>
uint64_t range_pixel(float* p, const std::vector<int>& cc, int alpha_channel, int channels, const ColorRange& r)
{
    uint64_t n = 0;
    for (int c : cc)
        if (p[c] < r.color_floor) {
            if constexpr (Fix)
                p[c] = r.color_floor;
            ++n;
        }
    if (alpha_channel >= 0 && alpha_channel < channels) {
        float& a = p[alpha_channel];
        if (a < r.alpha_low || a > r.alpha_high) {
            if constexpr (Fix)
                a = std::clamp(a, r.alpha_low, r.alpha_high);
            ++n;
        }
    }
    return n;
}

template <bool Fix>
uint64_t range_pass(ImageView image, int alpha_channel, int threads, const ColorRange& range)
{
    const std::vector<int> cc = color_channels(image.channels, alpha_channel);
    // Every value a colour value, packed: one flat loop per row.
    const bool all_colour = int(cc.size()) == image.channels && image.pixel_stride == image.channels;
    // One count per row, summed in row order: the same total for any thread count.
    std::vector<uint64_t> counts(size_t(image.height), 0);
    parallel_for(image.height, threads, [&](int64_t y0, int64_t y1) {
        for (int64_t y = y0; y < y1; ++y) {
            float* p = image.row(y);
            uint64_t n = 0;
            if (all_colour)
                n = clamp_below_row(p, image.width * image.channels, range.color_floor, Fix);
            else
                for (int64_t x = 0; x < image.width; ++x, p += image.pixel_stride)
                    n += range_pixel<Fix>(p, cc, alpha_channel, image.channels, range);
            counts[size_t(y)] = n;
        }
    });
    uint64_t total = 0;
    for (uint64_t n : counts)
        total += n;
    return total;
}

}  // namespace

uint64_t clamp_to_color_range(ImageView image, int alpha_channel, int threads, const ColorRange& range)
{
    MIP_ASSERT(range.color_floor <= 0.0f && range.alpha_low <= 0.0f && range.alpha_high >= 1.0f);
    return range_pass<true>(image, alpha_channel, threads, range);
}

uint64_t count_outside_color_range(ConstImageView image, int alpha_channel, int threads)
{
    // Nothing is written when Fix is false.
    const ImageView view{const_cast<float*>(image.data), image.width, image.height, image.channels,
                         image.pixel_stride, image.row_stride};
    return range_pass<false>(view, alpha_channel, threads, ColorRange{});
}

ColorRange ColorRange::widened_to(ConstImageView image, int alpha_channel, int threads) const
{
    const std::vector<int> cc = color_channels(image.channels, alpha_channel);
    const bool alpha = alpha_channel >= 0 && alpha_channel < image.channels;
    // One range per row, taken together in row order (min and max are exact in
    // any order; NaN widens nothing).
    std::vector<ColorRange> rows(size_t(image.height), *this);
    parallel_for(image.height, threads, [&](int64_t y0, int64_t y1) {
        for (int64_t y = y0; y < y1; ++y) {
            ColorRange& r = rows[size_t(y)];
            const float* p = image.row(y);
            for (int64_t x = 0; x < image.width; ++x, p += image.pixel_stride) {
                for (int c : cc)
                    r.color_floor = p[c] < r.color_floor ? p[c] : r.color_floor;
                if (alpha) {
                    const float a = p[alpha_channel];
                    r.alpha_low = a < r.alpha_low ? a : r.alpha_low;
                    r.alpha_high = a > r.alpha_high ? a : r.alpha_high;
                }
            }
        }
    });
    ColorRange out = *this;
    for (const ColorRange& r : rows) {
        out.color_floor = std::min(out.color_floor, r.color_floor);
        out.alpha_low = std::min(out.alpha_low, r.alpha_low);
        out.alpha_high = std::max(out.alpha_high, r.alpha_high);
    }
    return out;
}

}  // namespace mip
