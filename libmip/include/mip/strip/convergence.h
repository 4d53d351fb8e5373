// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// How a supersampling pattern's error falls as its samples grow: the points
// (N, rmse, median time) of every band of one pattern, and the slopes of
// log rmse against log N and against log time, fitted by least squares.
// Textbook values (edges aligned with the pixel grid): a regular grid and
// random samples fall as N^-1/2, jittered samples as N^-3/4.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace mip {

struct ConvergencePoint {
    int samples = 0;
    double rmse = 0;
    double ms = 0;
    std::string method;  // the band's name
};

struct ConvergenceSeries {
    std::string pattern;  // "ss", "jitter", "random"
    std::vector<ConvergencePoint> points;  // by samples, increasing
    // Empty when fewer than two points have a positive, finite error (and, for
    // time, a positive time).
    std::optional<double> slope;       // d log rmse / d log N
    std::optional<double> time_slope;  // d log rmse / d log ms
};

// Least-squares slope of log y against log x over the pairs with both
// positive and finite; empty for fewer than two such pairs or one x.
std::optional<double> log_log_slope(std::span<const double> x, std::span<const double> y);

struct StripBand;
// The series of the bands whose names are patterns (ssN, jitterN, randomN),
// in sample_pattern_table order, each with two counts or more.
std::vector<ConvergenceSeries> convergence_series(const std::vector<StripBand>& bands);

}  // namespace mip
