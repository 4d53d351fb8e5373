// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/core/filter.h"

#include "core/enum_table.h"
#include "mip/core/error.h"

#include <cmath>
#include <cstdio>
#include <numbers>

namespace mip {

static_assert(filter_table.size() == 9, "one row per FilterKind");

const FilterInfo& info(FilterKind kind)
{
    if (const auto* row = detail::find_row(filter_table, &FilterInfo::kind, kind))
        return *row;
    MIP_UNREACHABLE("FilterKind missing from filter_table");
}

std::string_view to_string(FilterKind kind) { return info(kind).name; }
double radius(FilterKind kind) { return info(kind).radius; }

std::optional<FilterKind> parse_filter(std::string_view name)
{
    if (const auto* row = detail::find_by_name(filter_table, name))
        return row->kind;
    return std::nullopt;
}

std::string filter_names(std::string_view separator)
{
    return detail::join_names(filter_table, separator);
}

std::string filter_list_text()
{
    std::string text;
    for (const FilterInfo& f : filter_table) {
        char radius[16];
        std::snprintf(radius, sizeof radius, "%g", f.radius);
        text += "\n  " + std::string(f.name) + " (radius " + radius + "): " + std::string(f.formula);
    }
    return text;
}

double sinc(double x)
{
    if (x == 0.0)
        return 1.0;
    const double px = std::numbers::pi * x;
    return std::sin(px) / px;
}

double bessel_i0(double x)
{
    // Power series sum_k ((x/2)^k / k!)^2; every term is positive, so it converges
    // without cancellation. For the arguments used here (|x| <= 4) 30 terms reach
    // double precision long before the loop ends.
    const double q = 0.25 * x * x;
    double term = 1.0;
    double sum = 1.0;
    for (int k = 1; k < 64; ++k) {
        term *= q / (double(k) * double(k));
        sum += term;
        if (term < sum * 1e-17)
            break;
    }
    return sum;
}

double mitchell_netravali(double x, double b, double c)
{
    x = std::abs(x);
    if (x < 1.0)
        return ((12 - 9 * b - 6 * c) * x * x * x + (-18 + 12 * b + 6 * c) * x * x + (6 - 2 * b)) /
               6.0;
    if (x < 2.0)
        return ((-b - 6 * c) * x * x * x + (6 * b + 30 * c) * x * x + (-12 * b - 48 * c) * x +
                (8 * b + 24 * c)) /
               6.0;
    return 0.0;
}

double eval(FilterKind kind, double x)
{
    const double ax = std::abs(x);
    if (ax >= radius(kind))
        return 0.0;
    switch (kind) {
    case FilterKind::Box: return 1.0;
    case FilterKind::Triangle: return 1.0 - ax;
    case FilterKind::Gaussian: return std::exp(-2.0 * x * x);
    case FilterKind::BSpline: return mitchell_netravali(x, 1.0, 0.0);
    case FilterKind::Mitchell: return mitchell_netravali(x, 1.0 / 3.0, 1.0 / 3.0);
    case FilterKind::CatmullRom: return mitchell_netravali(x, 0.0, 0.5);
    case FilterKind::Lanczos2: return sinc(x) * sinc(x / 2.0);
    case FilterKind::Lanczos3: return sinc(x) * sinc(x / 3.0);
    case FilterKind::Kaiser: {
        const double t = x / 3.0;
        return sinc(x) * bessel_i0(4.0 * std::sqrt(1.0 - t * t)) / bessel_i0(4.0);
    }
    }
    MIP_UNREACHABLE("unhandled FilterKind");
}

}  // namespace mip
