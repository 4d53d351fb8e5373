// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/strip/sampler.h"

#include "core/enum_table.h"
#include "mip/core/error.h"
#include "strip/sampler_kernel.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace mip {

static_assert(sample_method_table.size() == 9, "one row per SampleMethod");
static_assert(lod_formula_table.size() == 2, "one row per LodFormula");

const SampleMethodInfo& info(SampleMethod method)
{
    if (const auto* row = detail::find_row(sample_method_table, &SampleMethodInfo::method, method))
        return *row;
    MIP_UNREACHABLE("SampleMethod missing from sample_method_table");
}

std::optional<SampleMethod> parse_sample_method(std::string_view name)
{
    if (const auto* row = detail::find_by_name(sample_method_table, name))
        return row->method;
    return std::nullopt;
}

std::string sample_method_names(std::string_view separator) { return detail::join_names(sample_method_table, separator); }

std::optional<LodFormula> parse_lod_formula(std::string_view name)
{
    if (const auto* row = detail::find_by_name(lod_formula_table, name))
        return row->formula;
    return std::nullopt;
}

double level_of_detail(LodFormula formula, double dudx, double dvdx, double dudy, double dvdy)
{
    const double size = formula == LodFormula::Max
                            ? std::max({std::abs(dudx), std::abs(dvdx), std::abs(dudy), std::abs(dvdy)})
                            : std::sqrt(dudx * dudx + dvdx * dvdx + dudy * dudy + dvdy * dvdy);
    return std::log2(size);
}

MipLevels::MipLevels(std::span<const Image> levels) : m_levels(levels)
{
    MIP_ASSERT(!levels.empty() && levels[0].channels() <= sampler_max_channels);
}

void sample(const MipLevels& source, SampleMethod method, const SamplerOptions& options, const Footprint& fp,
            float* out, uint64_t* fetches)
{
    detail::sample_any(source, method, options, fp, out, fetches);
}

void sample_points(const MipLevels& source, std::span<const PixelPoint> points, const SamplerOptions& options,
                   const Footprint& fp, float* out, uint64_t* fetches)
{
    detail::sample_points_any(source, points, options, fp, out, fetches);
}

}  // namespace mip
