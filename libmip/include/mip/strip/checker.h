// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// The exact box-filtered value of a checkerboard over a trapezoid: texstrip's
// reference for the ground plane.
//
// The checkerboard has unit checks in (U, V); the check containing (U, V) is
// `even` when floor(U) + floor(V) is even, `odd` otherwise. Write it as
//   c(U, V) = (even + odd)/2 + (even - odd)/2 * sq(U) sq(V),
// sq(x) = +1 where floor(x) is even and -1 where it is odd. The integral of
// sq(U) from U0 to U1 is T(U1) - T(U0), T the triangle wave of period 2 (the
// integral of sq from 0), so over a trapezoid whose sides are lines
// U = a + b V, the double integral becomes a single integral over V of
// sq(V) (T(U_right(V)) - T(U_left(V))). Between the V where a + b V is a whole
// number T(a + b V) is linear, and sq(V) times a linear function has a closed
// antiderivative, so each side goes in runs between those V: about
// 1 + |b| (v1 - v0) of them. When that is more than it takes, the whole unit
// cells of V between the ends go instead by a Fourier series of the side's sum
// over them (src/strip/checker_cells.h) cut where a proven bound puts the mean
// within checker_tolerance of the exact one; its length depends on the side's
// slope and the trapezoid's width, not on how many cells it spans. So the
// mean is exact up to rounding, or within checker_tolerance, in bounded time.

#include <cstdint>

namespace mip {

// { (U, V) : v0 <= V <= v1, left_a + left_b V <= U <= right_a + right_b V }.
struct CheckerTrapezoid {
    double v0 = 0, v1 = 0;
    double left_a = 0, left_b = 0;
    double right_a = 0, right_b = 0;
};

struct CheckerMean {
    double mean = 0;
    // A side needed more than max_depth runs, and the series more than
    // checker_max_terms terms: the part beyond was taken at the
    // checkerboard's mean, (even + odd) / 2.
    bool capped = false;
};

// The bound on |mean - exact mean| where the series is used.
inline constexpr double checker_tolerance = 1e-9;
inline constexpr int checker_max_terms = 1 << 16;

// The integral of sq(U) sq(V) over the trapezoid (as above); sets *capped
// when max_depth cut it.
double checker_sq_integral(const CheckerTrapezoid& region, double max_depth = 1 << 22, bool* capped = nullptr);

// The mean of the checkerboard over the trapezoid, which must have positive area.
CheckerMean checker_mean(const CheckerTrapezoid& region, double even, double odd, double max_depth = 1 << 22);

// The mean of the checkerboard over the parallelogram (cu, cv) + a e1 + b e2,
// a and b in [-1/2, 1/2]: cut by the lines of constant V through its corners
// into trapezoids. A parallelogram of no area gives the check at its centre.
struct CheckerParallelogram {
    double cu = 0, cv = 0;
    double e1u = 0, e1v = 0;
    double e2u = 0, e2v = 0;
};
CheckerMean checker_parallelogram_mean(const CheckerParallelogram& region, double even, double odd, double max_depth = 1 << 22);

// The triangle wave T(x) = integral of sq from 0 to x: 0 at even integers, 1 at odd.
double checker_triangle(double x);

}  // namespace mip
