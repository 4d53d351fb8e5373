// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// The checkerboard integral's long sums in bounded time.
//
// Over N whole unit cells of V from n0, a side U = a + b V of a trapezoid
// contributes
//   C = sum_{j<N} (-1)^(n0+j) * integral_{n0+j}^{n0+j+1} T(a + b V) dV,
// T the triangle wave (mip/strip/checker.h). With S the antiderivative of T,
// S(x) = x/2 + R(x), R(x) = (-1)^floor(x) q(frac x), q(y) = (y^2 - y)/2 (R has
// period 2 and R(x+1) = -R(x)), and x_j = a + b (n0 + j), summation by parts
// gives, for b != 0,
//   C = (-1)^n0 [ (N odd)/2 + (R(x_0) - (-1)^N R(x_N) - 2 G) / b ],
//   G = sum_{j<N} (-1)^j R(x_j).
// R's Fourier series is -(4/pi^3) sum_{m odd > 0} sin(pi m x) / m^3, and each
// m's sum over j is geometric:
//   sum_j (-1)^j sin(pi m x_j) = sin(pi (Y + (N-1) phi)) sin(pi N phi) / sin(pi phi),
// with phi = (m b + 1)/2 and Y = m x_0. The phases are reduced mod 2 in
// double-double arithmetic (exact products), so they hold for N up to 2^53.
// Cutting the series after m = K leaves |G error| <= N / (pi^3 (K-1)^2): K is
// chosen for an error in C of at most `tolerance`. The cost is K terms
// whatever N is.

namespace mip::detail {

// C by the series; false (out untouched) when it would need more than
// max_terms terms, or b == 0 (then C = T(a + b n0) times the signs' sum).
bool alternating_cells(double a, double b, double n0, double N, double tolerance, int max_terms, double& out);

// The terms alternating_cells would take for that tolerance (infinite when none suffice).
double alternating_cells_terms(double b, double N, double tolerance);

// R(x) above, exactly.
double checker_r(double x);

}  // namespace mip::detail
