// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "reference.h"

#include <cmath>
#include <stdexcept>

namespace ref {

namespace {

const double pi = 3.14159265358979323846;

double sinc(double x) { return x == 0 ? 1.0 : std::sin(pi * x) / (pi * x); }

double i0(double x)
{
    double sum = 0, term = 1;
    for (int k = 0; k < 200; ++k) {
        if (k > 0)
            term *= (x / 2) * (x / 2) / (double(k) * k);
        sum += term;
    }
    return sum;
}

double cubic(double x, double B, double C)
{
    x = std::fabs(x);
    if (x < 1)
        return ((12 - 9 * B - 6 * C) * std::pow(x, 3) + (-18 + 12 * B + 6 * C) * x * x + (6 - 2 * B)) / 6;
    if (x < 2)
        return ((-B - 6 * C) * std::pow(x, 3) + (6 * B + 30 * C) * x * x + (-12 * B - 48 * C) * x +
                (8 * B + 24 * C)) /
               6;
    return 0;
}

int64_t wrap(const std::string& mode, int64_t j, int64_t n)
{
    if (j >= 0 && j < n)
        return j;
    if (mode == "black")
        return -1;
    if (mode == "clamp")
        return j < 0 ? 0 : n - 1;
    if (mode == "periodic")
        return ((j % n) + n) % n;
    if (mode == "mirror") {
        // Apply the two reflections until inside.
        while (j < 0 || j >= n)
            j = j < 0 ? -j - 1 : 2 * n - j - 1;
        return j;
    }
    throw std::invalid_argument("wrap " + mode);
}

}  // namespace

double kernel_radius(const std::string& f)
{
    if (f == "box") return 0.5;
    if (f == "triangle") return 1;
    if (f == "lanczos3" || f == "kaiser") return 3;
    if (f == "gaussian" || f == "bspline" || f == "mitchell" || f == "catmull-rom" || f == "lanczos2")
        return 2;
    throw std::invalid_argument("filter " + f);
}

double kernel(const std::string& f, double x)
{
    if (std::fabs(x) >= kernel_radius(f))
        return 0;
    if (f == "box") return 1;
    if (f == "triangle") return 1 - std::fabs(x);
    if (f == "gaussian") return std::exp(-2 * x * x);
    if (f == "bspline") return cubic(x, 1, 0);
    if (f == "mitchell") return cubic(x, 1.0 / 3, 1.0 / 3);
    if (f == "catmull-rom") return cubic(x, 0, 0.5);
    if (f == "lanczos2") return sinc(x) * sinc(x / 2);
    if (f == "lanczos3") return sinc(x) * sinc(x / 3);
    if (f == "kaiser") return sinc(x) * i0(4 * std::sqrt(1 - (x / 3) * (x / 3))) / i0(4);
    throw std::invalid_argument("filter " + f);
}

std::vector<std::pair<int64_t, double>> weights(int64_t n, int64_t m, int64_t i,
                                                const std::string& filter, const std::string& mode)
{
    const double r = double(n) / double(m);
    const double s = r > 1 ? r : 1;
    const double c = (double(i) + 0.5) * r;
    std::vector<std::pair<int64_t, double>> raw;
    double sum = 0;
    // Scan generously: every j that could be inside the support.
    const int64_t lo = int64_t(std::floor(c - 3 * s)) - 2, hi = int64_t(std::ceil(c + 3 * s)) + 2;
    for (int64_t j = lo; j <= hi; ++j) {
        double w;
        if (filter == "box") {
            const double a = std::max(double(j), c - s / 2), b = std::min(double(j + 1), c + s / 2);
            w = b > a ? b - a : 0;
        } else {
            const double d = double(j) + 0.5 - c;
            w = std::fabs(d) < kernel_radius(filter) * s ? kernel(filter, d / s) : 0;
        }
        if (w != 0) {
            raw.emplace_back(j, w);
            sum += w;
        }
    }
    std::vector<std::pair<int64_t, double>> out;
    for (auto [j, w] : raw) {
        const int64_t k = wrap(mode, j, n);
        if (k >= 0)
            out.emplace_back(k, w / sum);
    }
    return out;
}

Image resample(const Image& in, int64_t out_w, int64_t out_h, const std::string& filter,
               const std::string& wrap_s, const std::string& wrap_t)
{
    // Axes that keep their size are left alone (the pyramid's 1-wide axes).
    Image mid{out_w, in.height, in.channels, std::vector<double>(size_t(out_w * in.height * in.channels))};
    for (int64_t x = 0; x < out_w; ++x) {
        auto w = out_w == in.width ? std::vector<std::pair<int64_t, double>>{{x, 1.0}}
                                   : weights(in.width, out_w, x, filter, wrap_s);
        for (int64_t y = 0; y < in.height; ++y)
            for (int c = 0; c < in.channels; ++c) {
                double acc = 0;
                for (auto [j, wt] : w)
                    acc += wt * in.at(j, y, c);
                mid.at(x, y, c) = acc;
            }
    }
    Image out{out_w, out_h, in.channels, std::vector<double>(size_t(out_w * out_h * in.channels))};
    for (int64_t y = 0; y < out_h; ++y) {
        auto w = out_h == in.height ? std::vector<std::pair<int64_t, double>>{{y, 1.0}}
                                    : weights(in.height, out_h, y, filter, wrap_t);
        for (int64_t x = 0; x < out_w; ++x)
            for (int c = 0; c < in.channels; ++c) {
                double acc = 0;
                for (auto [j, wt] : w)
                    acc += wt * mid.at(x, j, c);
                out.at(x, y, c) = acc;
            }
    }
    return out;
}

std::vector<Image> pyramid(const Image& level0, const std::string& filter, const std::string& wrap_s,
                           const std::string& wrap_t)
{
    std::vector<Image> levels{level0};
    while (levels.back().width > 1 || levels.back().height > 1) {
        const Image& l = levels.back();
        const int64_t w = l.width / 2 > 0 ? l.width / 2 : 1, h = l.height / 2 > 0 ? l.height / 2 : 1;
        levels.push_back(resample(l, w, h, filter, wrap_s, wrap_t));
    }
    return levels;
}

Image supersample(const Image& in, int64_t out_w, int64_t out_h, int n, const std::string& wrap_s,
                  const std::string& wrap_t)
{
    const double rx = double(in.width) / double(out_w), ry = double(in.height) / double(out_h);
    auto texel = [&](int64_t x, int64_t y, int c) {
        const int64_t wx = wrap(wrap_s, x, in.width), wy = wrap(wrap_t, y, in.height);
        return wx < 0 || wy < 0 ? 0.0 : in.at(wx, wy, c);
    };
    Image out{out_w, out_h, in.channels, std::vector<double>(size_t(out_w * out_h * in.channels))};
    for (int64_t k = 0; k < out_h; ++k)
        for (int64_t i = 0; i < out_w; ++i)
            for (int c = 0; c < in.channels; ++c) {
                double acc = 0;
                for (int b = 0; b < n; ++b)
                    for (int a = 0; a < n; ++a) {
                        const double x = (double(i) + (a + 0.5) / n) * rx - 0.5,
                                     y = (double(k) + (b + 0.5) / n) * ry - 0.5;
                        const int64_t x0 = int64_t(std::floor(x)), y0 = int64_t(std::floor(y));
                        const double fx = x - double(x0), fy = y - double(y0);
                        acc += (1 - fx) * (1 - fy) * texel(x0, y0, c) + fx * (1 - fy) * texel(x0 + 1, y0, c) +
                               (1 - fx) * fy * texel(x0, y0 + 1, c) + fx * fy * texel(x0 + 1, y0 + 1, c);
                    }
                out.at(i, k, c) = acc / (n * n);
            }
    return out;
}

Image point(const Image& in, int64_t out_w, int64_t out_h)
{
    Image out{out_w, out_h, in.channels, std::vector<double>(size_t(out_w * out_h * in.channels))};
    for (int64_t k = 0; k < out_h; ++k)
        for (int64_t i = 0; i < out_w; ++i)
            for (int c = 0; c < in.channels; ++c) {
                const auto x = int64_t(std::floor((double(i) + 0.5) * double(in.width) / double(out_w)));
                const auto y = int64_t(std::floor((double(k) + 0.5) * double(in.height) / double(out_h)));
                out.at(i, k, c) = in.at(x, y, c);
            }
    return out;
}

double srgb_decode(double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); }
double srgb_encode(double v) { return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055; }

}  // namespace ref
