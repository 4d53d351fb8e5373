// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// The cheapest method that is good enough: of methods measured for time and
// error, the one with the lowest median time whose error meets a target,
// ties broken by the machine-independent cost (texels fetched or samples per
// pixel), then by order. Errors are RMSE on a 0..1 scale; a PSNR target of D
// dB is the RMSE target 10^(-D/20) (PSNR = -20 log10(RMSE), peak 1).

#include <optional>
#include <string>
#include <vector>

namespace mip {

// PSNR against a peak of 1: -20 log10(rmse), +inf for an rmse of 0.
double psnr_of(double rmse);

struct ErrorTarget {
    std::optional<double> rmse;  // at most
    std::optional<double> psnr;  // at least, dB
    bool active() const { return rmse || psnr; }
    bool met_by(double error) const;
    // "rmse <= 0.01", "psnr >= 40 dB", or both joined by "and".
    std::string text() const;
};

struct Candidate {
    double ms = 0;     // median time
    double rmse = 0;
    double cost = 0;   // per pixel, for ties
};

// The index of the cheapest candidate that meets the target; empty when none does.
std::optional<size_t> cheapest_meeting(const std::vector<Candidate>& candidates, const ErrorTarget& target);

}  // namespace mip
