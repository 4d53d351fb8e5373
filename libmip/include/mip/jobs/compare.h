// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// The speed/accuracy trade of every resampling method on one image: each method's
// time and its error against a high-accuracy reference.
//
// The reference is a Kaiser-windowed sinc of radius 8 with beta 8,
//   K(x) = sinc(x) I0(8 sqrt(1 - (x/8)^2)) / I0(8),  |x| < 8,
// stretched by s = max(1, n/m) like every kernel, with weights and sums in double.
// Errors are measured on the encoded output values (0..1 scale, premultiplied,
// after clamping to the colour range): RMSE over every value, and
// PSNR = 20 log10(1 / RMSE) (infinite when the RMSE is 0).

#include "mip/color/color.h"
#include "mip/core/image.h"
#include "mip/core/timing.h"
#include "mip/resample/resample.h"

#include <string>
#include <vector>

namespace mip {

inline constexpr double reference_radius = 8.0;
inline constexpr double reference_beta = 8.0;

double reference_kernel(double x);

// The reference resampling, in double, of linear premultiplied pixels.
Image reference_resample(ConstImageView linear, int64_t out_width, int64_t out_height, WrapMode wrap_x,
                         WrapMode wrap_y, int threads);

struct CompareRow {
    std::string method;  // a filter name, "point", or "supersample N"
    double ms = 0;       // median wall time of the resampling step (plans included)
    double ms_min = 0;
    double ms_max = 0;
    int runs = 0;        // timed runs (mip/core/timing.h)
    double rmse = 0;
    double psnr = 0;     // +inf when rmse == 0
};

struct CompareOptions {
    WrapMode wrap_x = WrapMode::Clamp;
    WrapMode wrap_y = WrapMode::Clamp;
    int threads = 0;
    TimingOptions timing;  // round-robin over the methods, after one untimed run each
    std::vector<int> supersamples{1, 2, 4, 8};
};

// Every filter of filter_table, point sampling and supersampling at each N.
std::vector<CompareRow> compare_methods(ConstImageView linear, int64_t out_width, int64_t out_height,
                                        int alpha_channel, const ColorSpace& space, const ColorConfig& colors,
                                        const CompareOptions& options);

}  // namespace mip
