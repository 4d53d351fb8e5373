// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/strip/sample_pattern.h"

#include "core/enum_table.h"
#include "mip/core/error.h"
#include "mip/core/names.h"

#include <algorithm>
#include <cmath>

namespace mip {

static_assert(sample_pattern_table.size() == 3, "one row per SamplePattern");

const SamplePatternInfo& info(SamplePattern pattern)
{
    if (const auto* row = detail::find_row(sample_pattern_table, &SamplePatternInfo::pattern, pattern))
        return *row;
    MIP_UNREACHABLE("SamplePattern missing from sample_pattern_table");
}

std::string PatternSamples::name() const { return std::string(info(pattern).name) + std::to_string(count); }

int PatternSamples::side() const { return int(std::lround(std::sqrt(double(count)))); }

std::optional<PatternSamples> parse_pattern(std::string_view name)
{
    for (const SamplePatternInfo& row : sample_pattern_table) {
        if (name.size() <= row.name.size() || !same_name(name.substr(0, row.name.size()), row.name))
            continue;
        const std::string_view digits = name.substr(row.name.size());
        if (digits.find_first_not_of("0123456789") != std::string_view::npos)
            continue;
        const std::string what = std::string(row.name) + "N takes " +
                                 (row.square ? "a square N (1, 4, 9, 16, ...)" : "an N") + " from 1 to " +
                                 std::to_string(max_pattern_samples);
        if (digits.size() > 6)
            throw UsageError("method '" + std::string(name) + "': " + what);
        const int n = std::stoi(std::string(digits));
        const int side = int(std::lround(std::sqrt(double(n))));
        if (n < 1 || n > max_pattern_samples || (row.square && side * side != n))
            throw UsageError("method '" + std::string(name) + "': " + what);
        return PatternSamples{row.pattern, n};
    }
    return std::nullopt;
}

std::string pattern_names(std::string_view separator)
{
    std::string out;
    for (const SamplePatternInfo& row : sample_pattern_table)
        out += (out.empty() ? "" : std::string(separator)) + std::string(row.name) + "N";
    return out;
}

namespace {

// SplitMix64's finaliser: a bijection of 64-bit words that mixes every bit.
uint64_t mix(uint64_t z)
{
    z += 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

// A double in [0, 1) from the top 53 bits.
double unit(uint64_t bits) { return double(bits >> 11) * 0x1.0p-53; }

}  // namespace

void pattern_points(const PatternSamples& p, uint64_t seed, int64_t px, int64_t py, std::vector<PixelPoint>& points)
{
    points.resize(size_t(p.count));
    if (p.pattern == SamplePattern::Grid) {
        const int side = p.side();
        for (int b = 0; b < side; ++b)
            for (int a = 0; a < side; ++a)
                points[size_t(b * side + a)] = {(a + 0.5) / side, (b + 0.5) / side};
        return;
    }
    // One stream per pixel and pattern: a jittered and a random band of the
    // same count draw different numbers.
    const uint64_t stream =
        mix(mix(mix(seed) ^ uint64_t(px)) ^ uint64_t(py)) ^ (uint64_t(p.pattern) << 32) ^ uint64_t(p.count);
    const auto draw = [&](int k, int which) { return unit(mix(stream + uint64_t(2 * k + which))); };
    if (p.pattern == SamplePattern::Random) {
        for (int k = 0; k < p.count; ++k)
            points[size_t(k)] = {draw(k, 0), draw(k, 1)};
        return;
    }
    const int side = p.side();
    constexpr double below_one = 1.0 - 0x1.0p-53;
    for (int b = 0; b < side; ++b)
        for (int a = 0; a < side; ++a) {
            const int k = b * side + a;
            // (side - 1 + u) / side can round up to 1: kept inside the pixel.
            points[size_t(k)] = {std::min((a + draw(k, 0)) / side, below_one),
                                 std::min((b + draw(k, 1)) / side, below_one)};
        }
}

}  // namespace mip
