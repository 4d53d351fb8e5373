// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Reconstruction/antialiasing kernels. Every kernel K(x) is even, defined on the
// input pixel grid at scale 1, and zero for |x| >= radius. "Radius" is always the
// half-width in input pixels at scale 1 (never the full width). When resampling
// n -> m the kernel is stretched by s = max(1, n/m); see axis_weights.h.
//
// Box is special: its weights are exact pixel/box overlap areas, not point
// evaluations of K (axis_weights.h), so odd-size reductions see every texel.

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace mip {

enum class FilterKind {
    Box,
    Triangle,
    Gaussian,
    BSpline,
    Mitchell,
    CatmullRom,
    Lanczos2,
    Lanczos3,
    Kaiser,
};

struct FilterInfo {
    FilterKind kind;
    std::string_view name;
    double radius;                 // in input pixels at scale 1
    std::string_view formula;      // K(x) for |x| < radius, for --help and the man page
    bool negative_lobes;           // K takes negative values somewhere
};

inline constexpr std::array<FilterInfo, 9> filter_table{{
    {FilterKind::Box, "box", 0.5, "exact area average over the footprint", false},
    {FilterKind::Triangle, "triangle", 1.0, "1-|x|", false},
    {FilterKind::Gaussian, "gaussian", 2.0, "exp(-2x^2)", false},
    {FilterKind::BSpline, "bspline", 2.0, "Mitchell-Netravali cubic, B=1 C=0", false},
    {FilterKind::Mitchell, "mitchell", 2.0, "Mitchell-Netravali cubic, B=1/3 C=1/3", true},
    {FilterKind::CatmullRom, "catmull-rom", 2.0, "Mitchell-Netravali cubic, B=0 C=1/2", true},
    {FilterKind::Lanczos2, "lanczos2", 2.0, "sinc(x) sinc(x/2)", true},
    {FilterKind::Lanczos3, "lanczos3", 3.0, "sinc(x) sinc(x/3)", true},
    {FilterKind::Kaiser, "kaiser", 3.0, "sinc(x) I0(4 sqrt(1-(x/3)^2)) / I0(4)", true},
}};

const FilterInfo& info(FilterKind kind);
std::string_view to_string(FilterKind kind);
double radius(FilterKind kind);
std::optional<FilterKind> parse_filter(std::string_view name);
std::string filter_names(std::string_view separator = ", ");

// One line per filter, "  name (radius R): formula", for --help texts.
std::string filter_list_text();

// K(x) in double precision. For box this is 1 for |x| < 1/2, else 0.
double eval(FilterKind kind, double x);

// Helpers with their textbook definitions, exposed for tests.
double sinc(double x);             // sin(pi x)/(pi x), 1 at 0
double bessel_i0(double x);        // modified Bessel function of the first kind, order 0
double mitchell_netravali(double x, double b, double c);

}  // namespace mip
