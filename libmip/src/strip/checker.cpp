// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/strip/checker.h"

#include "strip/checker_cells.h"

#include <algorithm>
#include <cmath>

namespace mip {

double checker_triangle(double x)
{
    const double r = x - 2.0 * std::floor(x / 2.0);  // [0, 2)
    return r <= 1.0 ? r : 2.0 - r;
}

namespace {

// The integral of T(a + b V) over [va, vb], split where a + b V is an integer.
double triangle_integral(double a, double b, double va, double vb)
{
    const double xa = a + b * va, xb = a + b * vb;
    double sum = 0, v = va, x = xa;
    if (b != 0 && std::floor(xa) != std::floor(xb)) {
        // Integers strictly between xa and xb, in the direction of travel.
        const double step = b > 0 ? 1.0 : -1.0;
        double k = b > 0 ? std::floor(xa) + 1 : std::ceil(xa) - 1;
        for (; b > 0 ? k < xb : k > xb; k += step) {
            const double vk = (k - a) / b;
            sum += 0.5 * (checker_triangle(x) + checker_triangle(k)) * (vk - v);
            v = vk;
            x = k;
        }
    }
    return sum + 0.5 * (checker_triangle(x) + checker_triangle(xb)) * (vb - v);
}

}  // namespace

namespace {

double cell_sign(double n) { return std::fmod(std::abs(n), 2.0) == 0 ? 1.0 : -1.0; }

// sq(V) T(a + b V) integrated over [v0, v1]: the cut cells at the ends
// directly, the whole cells between by detail::alternating_cells when that
// takes fewer steps than cell by cell (about N (1 + |b|)), else cell by cell up
// to max_depth of them (the rest dropped: taken at the mean).
double side_integral(double a, double b, double v0, double v1, double tolerance, double max_depth, bool& capped)
{
    const double first = std::ceil(v0), last = std::floor(v1);
    if (last < first)
        return cell_sign(std::floor(v0)) * triangle_integral(a, b, v0, v1);
    double sum = 0;
    if (first > v0)
        sum += cell_sign(std::floor(v0)) * triangle_integral(a, b, v0, first);
    if (v1 > last)
        sum += cell_sign(last) * triangle_integral(a, b, last, v1);
    const double n = last - first;
    if (!(n > 0))
        return sum;
    if (b == 0)  // T(a) in every cell, their signs alternating
        return sum + (std::fmod(n, 2.0) != 0 ? cell_sign(first) * checker_triangle(a) : 0.0);
    double whole;
    const double terms = detail::alternating_cells_terms(b, n, tolerance);
    if (terms * 4 < n * (1 + std::abs(b)) &&
        detail::alternating_cells(a, b, first, n, tolerance, checker_max_terms, whole))
        return sum + whole;
    const double cells = std::min(n, std::floor(max_depth));
    capped = capped || n > cells;
    for (double j = 0; j < cells; ++j)
        sum += cell_sign(first + j) * triangle_integral(a, b, first + j, first + j + 1);
    return sum;
}

double trapezoid_area(const CheckerTrapezoid& r)
{
    // The width is linear in V, so the trapezoid rule is exact.
    const double w0 = (r.right_a + r.right_b * r.v0) - (r.left_a + r.left_b * r.v0);
    const double w1 = (r.right_a + r.right_b * r.v1) - (r.left_a + r.left_b * r.v1);
    return 0.5 * (w0 + w1) * (r.v1 - r.v0);
}

}  // namespace

double checker_sq_integral(const CheckerTrapezoid& r, double max_depth, bool* capped)
{
    // Each side within checker_tolerance x area: the mean within checker_tolerance.
    const double tolerance = checker_tolerance * std::abs(trapezoid_area(r));
    bool cut = false;
    const double sum = side_integral(r.right_a, r.right_b, r.v0, r.v1, tolerance, max_depth, cut) -
                       side_integral(r.left_a, r.left_b, r.v0, r.v1, tolerance, max_depth, cut);
    if (capped)
        *capped = *capped || cut;
    return sum;
}

CheckerMean checker_mean(const CheckerTrapezoid& r, double even, double odd, double max_depth)
{
    CheckerMean out;
    const double sum = checker_sq_integral(r, max_depth, &out.capped);
    out.mean = 0.5 * (even + odd) + 0.5 * (even - odd) * sum / trapezoid_area(r);
    return out;
}

CheckerMean checker_parallelogram_mean(const CheckerParallelogram& p, double even, double odd, double max_depth)
{
    const double area = std::abs(p.e1u * p.e2v - p.e1v * p.e2u);
    CheckerMean out;
    if (!(area > 0) || !std::isfinite(area)) {
        const bool is_even = std::fmod(std::abs(std::floor(p.cu) + std::floor(p.cv)), 2.0) == 0;
        out.mean = is_even ? even : odd;
        return out;
    }
    // Corners in order around the parallelogram.
    const double cu[4] = {p.cu - 0.5 * p.e1u - 0.5 * p.e2u, p.cu + 0.5 * p.e1u - 0.5 * p.e2u,
                          p.cu + 0.5 * p.e1u + 0.5 * p.e2u, p.cu - 0.5 * p.e1u + 0.5 * p.e2u};
    const double cv[4] = {p.cv - 0.5 * p.e1v - 0.5 * p.e2v, p.cv + 0.5 * p.e1v - 0.5 * p.e2v,
                          p.cv + 0.5 * p.e1v + 0.5 * p.e2v, p.cv - 0.5 * p.e1v + 0.5 * p.e2v};
    double levels[4] = {cv[0], cv[1], cv[2], cv[3]};
    std::sort(levels, levels + 4);
    double sum = 0;
    for (int k = 0; k < 3; ++k) {
        const double va = levels[k], vb = levels[k + 1];
        if (!(vb > va))
            continue;
        // The two edges crossing the slab, as lines U = a + b V, left one first.
        const double mid = 0.5 * (va + vb);
        double line_a[2], line_b[2], at_mid[2];
        int found = 0;
        for (int e = 0; e < 4 && found < 2; ++e) {
            const int f = (e + 1) % 4;
            const double lo = std::min(cv[e], cv[f]), hi = std::max(cv[e], cv[f]);
            if (!(lo <= mid && mid <= hi) || hi == lo)
                continue;
            line_b[found] = (cu[f] - cu[e]) / (cv[f] - cv[e]);
            line_a[found] = cu[e] - line_b[found] * cv[e];
            at_mid[found] = line_a[found] + line_b[found] * mid;
            ++found;
        }
        if (found < 2)
            continue;
        const int left = at_mid[0] <= at_mid[1] ? 0 : 1;
        const CheckerTrapezoid slab{va, vb, line_a[left], line_b[left], line_a[1 - left], line_b[1 - left]};
        sum += checker_sq_integral(slab, max_depth, &out.capped);
    }
    out.mean = 0.5 * (even + odd) + 0.5 * (even - odd) * sum / area;
    return out;
}

}  // namespace mip
