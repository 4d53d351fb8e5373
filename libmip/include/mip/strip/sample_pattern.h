// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Where in a pixel a supersampling method takes its N samples: the patterns a
// ray tracer picks between.
//
//  - ssN, a regular grid: the centres of the cells of a sqrt(N) x sqrt(N) grid
//    over the pixel (N a square);
//  - jitterN, stratified: one uniformly random point in each of those cells
//    (N a square);
//  - randomN: N independent uniformly random points (any N).
//
// Points are in the pixel's unit square [0, 1)^2, row by row of cells (y
// outer). Random numbers come from a counter-based hash of (seed, pixel,
// sample), so a pixel's points are the same whatever the thread count or the
// order pixels are drawn in, and the same seed repeats a run exactly.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mip {

enum class SamplePattern { Grid, Jitter, Random };

struct SamplePatternInfo {
    SamplePattern pattern;
    std::string_view name;  // the method's prefix: ssN, jitterN, randomN
    bool square;            // N must be a square
    std::string_view description;
};

inline constexpr std::array<SamplePatternInfo, 3> sample_pattern_table{{
    {SamplePattern::Grid, "ss", true, "a regular sqrt(N) x sqrt(N) grid of cell centres"},
    {SamplePattern::Jitter, "jitter", true, "one uniform random point in each cell of the sqrt(N) x sqrt(N) grid"},
    {SamplePattern::Random, "random", false, "N independent uniform random points"},
}};

const SamplePatternInfo& info(SamplePattern pattern);

inline constexpr int max_pattern_samples = 65536;
inline constexpr uint64_t default_pattern_seed = 1;
// The counts texstrip --convergence renders for each pattern.
inline constexpr std::array<int, 6> convergence_counts{1, 4, 9, 16, 64, 256};

struct PatternSamples {
    SamplePattern pattern = SamplePattern::Grid;
    int count = 1;
    std::string name() const;  // "ss9", "jitter9", "random5"
    int side() const;          // sqrt(count) for the square patterns
};

// "ss9", "jitter16", "random5" (case-insensitive). Empty for a name of no
// pattern; throws mip::UsageError for a pattern's name with a bad count (ss5,
// jitter0, random99999999), saying what it takes.
std::optional<PatternSamples> parse_pattern(std::string_view name);
// "ssN, jitterN, randomN".
std::string pattern_names(std::string_view separator = ", ");

struct PixelPoint {
    double x, y;
};

// The pattern's points for pixel (px, py), into `points` (resized to count).
void pattern_points(const PatternSamples& pattern, uint64_t seed, int64_t px, int64_t py,
                    std::vector<PixelPoint>& points);

}  // namespace mip
