// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// An independent double-precision implementation of mipkit's published
// resampling semantics (README "Semantics"), written straight from the text and
// sharing no code with libmip: its own kernels, its own weight rule, its own wrap
// rule, its own sRGB curve. Slow and simple on purpose; tests compare libmip
// against it.

#include <cstdint>
#include <string>
#include <vector>

namespace ref {

struct Image {
    int64_t width = 0, height = 0;
    int channels = 0;
    std::vector<double> px;
    double& at(int64_t x, int64_t y, int c) { return px[size_t((y * width + x) * channels + c)]; }
    double at(int64_t x, int64_t y, int c) const
    {
        return px[size_t((y * width + x) * channels + c)];
    }
};

// Filter and wrap names as in the README.
double kernel(const std::string& filter, double x);
double kernel_radius(const std::string& filter);
// Weights of output i for n -> m, indices already wrapped ("black" taps dropped).
std::vector<std::pair<int64_t, double>> weights(int64_t n, int64_t m, int64_t i,
                                                const std::string& filter, const std::string& wrap);
Image resample(const Image& in, int64_t out_w, int64_t out_h, const std::string& filter,
               const std::string& wrap_s, const std::string& wrap_t);
std::vector<Image> pyramid(const Image& level0, const std::string& filter, const std::string& wrap_s,
                           const std::string& wrap_t);

// Supersampling straight from its definition: output pixel (i, k) is the mean of
// N x N samples at ((i + (a+0.5)/N) rx, (k + (b+0.5)/N) ry), each bilinear
// between texel centres j + 0.5, indices by the wrap mode (black reads zero).
Image supersample(const Image& in, int64_t out_w, int64_t out_h, int n, const std::string& wrap_s,
                  const std::string& wrap_t);
// Nearest neighbour: the input pixel containing the output centre.
Image point(const Image& in, int64_t out_w, int64_t out_h);

double srgb_decode(double v);
double srgb_encode(double v);

}  // namespace ref
