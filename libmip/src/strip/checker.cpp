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

// w (T(w) - 1/2) - R(w): an antiderivative of w sq(w) less w/2 terms that
// cancel (w T(w) - S(w), S = w/2 + R).
double w_sq_antiderivative(double w) { return w * (checker_triangle(w) - 0.5) - detail::checker_r(w); }

// sq(V) T(a + b V) over [v0, v1], in runs between the V where a + b V is a
// whole number: on each run T(a + b V) is linear, and the integral of sq(V)
// times a linear function is T and w_sq_antiderivative at the run's ends,
// taken about an even whole number near the run (so the products stay small).
// Runs past max_runs (counting those rounding leaves empty) are dropped (taken
// at the mean) and capped is set.
double run_integral(double a, double b, double v0, double v1, double max_runs, bool& capped)
{
    // The whole numbers a + b V crosses, k, in the direction of travel; each
    // run ends at the next one's V (never before the run's start, whatever the
    // rounding), so the runs are as many as the crossings.
    const double x_end = a + b * v1;
    const double step = b > 0 ? 1.0 : -1.0;
    double k = b > 0 ? std::floor(a + b * v0) + 1 : std::ceil(a + b * v0) - 1;
    double sum = 0, v = v0, runs = 0;
    while (v < v1) {
        if (runs++ >= max_runs) {
            capped = true;
            break;
        }
        double next = v1;
        if (b != 0 && (b > 0 ? k < x_end : k > x_end))
            next = std::clamp((k - a) / b, v, v1);
        k += step;
        if (!(next > v))
            continue;
        // T(a + b V) = T at v + rising (V - v) on the run; T rises where
        // x mod 2 is below 1.
        const double mid = a + b * (0.5 * (v + next));
        const double rising = (mid - 2.0 * std::floor(mid / 2.0)) < 1.0 ? b : -b;
        const double t0 = checker_triangle(a + b * v);
        const double origin = 2.0 * std::floor(v / 2.0);
        const double w0 = v - origin, w1 = next - origin;
        // The integral of sq(w) (t0 + rising (w - w0)) over [w0, w1].
        sum += (t0 - rising * w0) * (checker_triangle(w1) - checker_triangle(w0)) +
               rising * (w_sq_antiderivative(w1) - w_sq_antiderivative(w0));
        v = next;
    }
    return sum;
}

// sq(V) T(a + b V) integrated over [v0, v1]: by runs (about 1 + |b| (v1 - v0)
// of them), or, when the series is cheaper, the whole cells of V between the
// ends by detail::alternating_cells and the cut cells at the ends by runs.
double side_integral(double a, double b, double v0, double v1, double tolerance, double max_depth, bool& capped)
{
    const double first = std::ceil(v0), last = std::floor(v1);
    const double n = last - first;
    const double runs = 1 + std::abs(b) * (v1 - v0);
    double whole;
    if (n > 0 && b != 0 && detail::alternating_cells_terms(b, n, tolerance) * 4 < runs &&
        detail::alternating_cells(a, b, first, n, tolerance, checker_max_terms, whole))
        return whole + run_integral(a, b, v0, first, max_depth, capped) +
               run_integral(a, b, last, v1, max_depth, capped);
    return run_integral(a, b, v0, v1, max_depth, capped);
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
