// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/strip/convergence.h"

#include "mip/strip/sample_pattern.h"
#include "mip/strip/strip.h"

#include <algorithm>
#include <cmath>

namespace mip {

std::optional<double> log_log_slope(std::span<const double> x, std::span<const double> y)
{
    std::vector<double> lx, ly;
    for (size_t i = 0; i < std::min(x.size(), y.size()); ++i)
        if (x[i] > 0 && y[i] > 0 && std::isfinite(x[i]) && std::isfinite(y[i])) {
            lx.push_back(std::log(x[i]));
            ly.push_back(std::log(y[i]));
        }
    if (lx.size() < 2)
        return std::nullopt;
    const double n = double(lx.size());
    double mx = 0, my = 0;
    for (size_t i = 0; i < lx.size(); ++i) {
        mx += lx[i] / n;
        my += ly[i] / n;
    }
    double sxx = 0, sxy = 0;
    for (size_t i = 0; i < lx.size(); ++i) {
        sxx += (lx[i] - mx) * (lx[i] - mx);
        sxy += (lx[i] - mx) * (ly[i] - my);
    }
    if (!(sxx > 0))
        return std::nullopt;
    return sxy / sxx;
}

std::vector<ConvergenceSeries> convergence_series(const std::vector<StripBand>& bands)
{
    std::vector<ConvergenceSeries> out;
    for (const SamplePatternInfo& row : sample_pattern_table) {
        ConvergenceSeries series;
        series.pattern = std::string(row.name);
        for (const StripBand& b : bands) {
            const std::optional<PatternSamples> p = parse_pattern(b.name);
            if (p && p->pattern == row.pattern)
                series.points.push_back({p->count, b.rmse, b.ms, b.name});
        }
        std::stable_sort(series.points.begin(), series.points.end(),
                         [](const ConvergencePoint& a, const ConvergencePoint& b) { return a.samples < b.samples; });
        series.points.erase(std::unique(series.points.begin(), series.points.end(),
                                        [](const ConvergencePoint& a, const ConvergencePoint& b) {
                                            return a.samples == b.samples;
                                        }),
                            series.points.end());
        if (series.points.size() < 2)
            continue;
        std::vector<double> n, e, t;
        for (const ConvergencePoint& p : series.points) {
            n.push_back(double(p.samples));
            e.push_back(p.rmse);
            t.push_back(p.ms);
        }
        series.slope = log_log_slope(n, e);
        series.time_slope = log_log_slope(t, e);
        out.push_back(std::move(series));
    }
    return out;
}

}  // namespace mip
