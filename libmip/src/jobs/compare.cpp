// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/jobs/compare.h"

#include "mip/core/choice.h"
#include "mip/core/error.h"
#include "mip/core/filter.h"
#include "mip/core/parallel.h"
#include "mip/core/timing.h"
#include "mip/jobs/resize.h"
#include "mip/core/wrap.h"

#include <algorithm>
#include <functional>
#include <cmath>
#include <limits>

namespace mip {

double reference_kernel(double x)
{
    if (std::abs(x) >= reference_radius)
        return 0.0;
    const double t = x / reference_radius;
    return sinc(x) * bessel_i0(reference_beta * std::sqrt(1.0 - t * t)) / bessel_i0(reference_beta);
}

namespace {

struct DoubleTaps {
    std::vector<std::vector<std::pair<int64_t, double>>> taps;  // per output, wrapped
};

DoubleTaps reference_taps(int64_t n, int64_t m, WrapMode wrap)
{
    DoubleTaps out;
    out.taps.resize(size_t(m));
    const double r = double(n) / double(m), s = std::max(1.0, r);
    for (int64_t i = 0; i < m; ++i) {
        const double c = (double(i) + 0.5) * r;
        const int64_t lo = int64_t(std::floor(c - reference_radius * s)) - 1;
        const int64_t hi = int64_t(std::ceil(c + reference_radius * s)) + 1;
        std::vector<std::pair<int64_t, double>> raw;
        double sum = 0;
        for (int64_t j = lo; j <= hi; ++j) {
            const double w = reference_kernel((double(j) + 0.5 - c) / s);
            if (w != 0.0) {
                raw.emplace_back(j, w);
                sum += w;
            }
        }
        for (auto [j, w] : raw) {
            const int64_t k = wrap_index(wrap, j, n);
            if (k >= 0)
                out.taps[size_t(i)].emplace_back(k, w / sum);
        }
    }
    return out;
}


}  // namespace

Image reference_resample(ConstImageView linear, int64_t out_width, int64_t out_height, WrapMode wrap_x,
                         WrapMode wrap_y, int threads)
{
    const int ch = linear.channels;
    const DoubleTaps tx = reference_taps(linear.width, out_width, wrap_x);
    const DoubleTaps ty = reference_taps(linear.height, out_height, wrap_y);
    std::vector<double> mid(size_t(out_width * linear.height * ch));
    parallel_for(linear.height, threads, [&](int64_t y0, int64_t y1) {
        for (int64_t y = y0; y < y1; ++y)
            for (int64_t x = 0; x < out_width; ++x)
                for (int c = 0; c < ch; ++c) {
                    double acc = 0;
                    for (auto [j, w] : tx.taps[size_t(x)])
                        acc += w * double(linear.pixel(j, y)[c]);
                    mid[size_t((y * out_width + x) * ch + c)] = acc;
                }
    });
    Image out(out_width, out_height, ch);
    parallel_for(out_height, threads, [&](int64_t y0, int64_t y1) {
        for (int64_t y = y0; y < y1; ++y)
            for (int64_t x = 0; x < out_width; ++x)
                for (int c = 0; c < ch; ++c) {
                    double acc = 0;
                    for (auto [j, w] : ty.taps[size_t(y)])
                        acc += w * mid[size_t((j * out_width + x) * ch + c)];
                    out.at(x, y, c) = float(acc);
                }
    });
    return out;
}

std::vector<CompareRow> compare_methods(ConstImageView linear, int64_t out_width, int64_t out_height,
                                        int alpha_channel, const ColorSpace& space, const ColorConfig& colors,
                                        const CompareOptions& options)
{
    const bool data = space.kind == TransferKind::Raw;
    auto encoded = [&](Image img) {
        if (!data)
            clamp_to_color_range(img.view(), alpha_channel, options.threads);
        colors.from_linear(img.view(), alpha_channel, space, options.threads);
        return img;
    };
    const Image reference = encoded(reference_resample(linear, out_width, out_height, options.wrap_x,
                                                       options.wrap_y, options.threads));

    struct Method {
        std::string name;
        ResampleOptions resample;
    };
    std::vector<Method> methods;
    ResampleOptions base;
    base.wrap_x = options.wrap_x;
    base.wrap_y = options.wrap_y;
    base.threads = options.threads;
    for (const FilterInfo& f : filter_table) {
        Method m{std::string(f.name), base};
        m.resample.filter = f.kind;
        methods.push_back(m);
    }
    Method point{"point", base};
    point.resample.method = ResampleMethod::Point;
    methods.push_back(point);
    for (int n : options.supersamples) {
        Method m{"supersample " + std::to_string(n), base};
        m.resample.method = ResampleMethod::Supersample;
        m.resample.samples = n;
        methods.push_back(m);
    }

    // Every method once untimed, then round-robin until the budget is spent:
    // the outputs are the same on every run.
    std::vector<Image> outputs;
    std::vector<std::function<void()>> jobs;
    for (size_t i = 0; i < methods.size(); ++i) {
        outputs.emplace_back(out_width, out_height, linear.channels);
        jobs.push_back([&, i] { resample_linear(linear, outputs[i].view(), alpha_channel, data, methods[i].resample); });
    }
    const std::vector<RunTimes> times = time_round_robin(jobs, options.timing);

    std::vector<CompareRow> rows;
    for (size_t i = 0; i < methods.size(); ++i) {
        const Image result = encoded(std::move(outputs[i]));
        double sum = 0;
        for (size_t k = 0; k < result.size(); ++k) {
            const double d = double(result.data()[k]) - double(reference.data()[k]);
            sum += d * d;
        }
        CompareRow row;
        row.method = methods[i].name;
        row.ms = times[i].median_ms;
        row.ms_min = times[i].min_ms;
        row.ms_max = times[i].max_ms;
        row.runs = times[i].runs;
        row.rmse = std::sqrt(sum / double(result.size()));
        row.psnr = psnr_of(row.rmse);
        rows.push_back(row);
    }
    return rows;
}

}  // namespace mip
