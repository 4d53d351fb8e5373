// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/strip/checker.h"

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

double checker_sq_integral(const CheckerTrapezoid& r, double max_depth)
{
    const double v1 = std::min(r.v1, r.v0 + max_depth);
    double sum = 0;
    for (double n = std::floor(r.v0); n < v1; n += 1) {
        const double va = std::max(r.v0, n), vb = std::min(v1, n + 1);
        if (!(vb > va))
            continue;
        const double sign = std::fmod(std::abs(n), 2.0) == 0 ? 1.0 : -1.0;
        sum += sign * (triangle_integral(r.right_a, r.right_b, va, vb) - triangle_integral(r.left_a, r.left_b, va, vb));
    }
    return sum;
}

CheckerMean checker_mean(const CheckerTrapezoid& r, double even, double odd, double max_depth)
{
    // Area: the width is linear in V, so the trapezoid rule is exact.
    const double w0 = (r.right_a + r.right_b * r.v0) - (r.left_a + r.left_b * r.v0);
    const double w1 = (r.right_a + r.right_b * r.v1) - (r.left_a + r.left_b * r.v1);
    const double area = 0.5 * (w0 + w1) * (r.v1 - r.v0);
    CheckerMean out;
    out.capped = r.v1 - r.v0 > max_depth;
    out.mean = 0.5 * (even + odd) + 0.5 * (even - odd) * checker_sq_integral(r, max_depth) / area;
    return out;
}

}  // namespace mip
