// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "strip/checker_cells.h"

#include <cmath>
#include <numbers>

namespace mip::detail {

namespace {

// x mod 2 in [0, 2), exact.
double mod2(double x) { return x - 2.0 * std::floor(x / 2.0); }

// An unevaluated sum hi + lo.
struct Pair {
    double hi, lo;
};

// x * y exactly, as hi + lo.
Pair times(double x, double y)
{
    const double p = x * y;
    return {p, std::fma(x, y, -p)};
}

// x + y exactly, as hi + lo.
Pair plus(double x, double y)
{
    const double s = x + y;
    const double v = s - x;
    return {s, (x - (s - v)) + (y - v)};
}

// (hi + lo) mod 2, to within an ulp of the result.
double mod2(Pair p) { return mod2(mod2(p.hi) + p.lo); }

// n * (hi + lo) mod 2, n a whole number.
double times_mod2(double n, Pair p)
{
    const Pair q = times(n, p.hi);
    return mod2(mod2(q.hi) + (q.lo + n * p.lo));
}

double sin_pi(double x) { return std::sin(std::numbers::pi * x); }

}  // namespace

double checker_r(double x)
{
    const double r = mod2(x);
    if (r < 1)
        return 0.5 * (r * r - r);
    const double y = r - 1;
    return -0.5 * (y * y - y);
}

double alternating_cells_terms(double b, double N, double tolerance)
{
    // 2 |G error| / |b| <= 2 N / (|b| pi^3 (K-1)^2) <= tolerance.
    const double k = 1 + std::ceil(std::sqrt(2 * N / (std::abs(b) * std::pow(std::numbers::pi, 3) * tolerance)));
    return std::isfinite(k) ? k : INFINITY;
}

bool alternating_cells(double a, double b, double n0, double N, double tolerance, int max_terms, double& out)
{
    if (b == 0)
        return false;
    const double terms = alternating_cells_terms(b, N, tolerance);
    if (!(terms <= double(max_terms)))
        return false;
    // x_0 = a + b n0, as a pair reduced mod 2.
    const Pair bn0 = times(b, n0);
    const Pair x0s = plus(a, bn0.hi);
    const Pair x0{mod2(x0s.hi), x0s.lo + bn0.lo};
    // x_N = x_0 + b N.
    const Pair bN = times(b, N);
    const Pair xNs = plus(x0.hi, bN.hi);
    const double x_end = mod2(Pair{xNs.hi, xNs.lo + bN.lo + x0.lo});
    const double x_start = mod2(x0);
    double G = 0;
    const int K = int(terms);
    for (int m = 1; m <= K; m += 2) {
        // phi = (m b + 1) / 2 as a pair (any representative mod 1 will do).
        const Pair mb = times(double(m), b);
        const Pair s = plus(0.5 * mb.hi, 0.5);
        const Pair phi{s.hi - std::floor(s.hi), s.lo + 0.5 * mb.lo};
        const double Y = times_mod2(double(m), x0);
        const double X = times_mod2(N, phi);  // N phi mod 2
        const double phi_d = phi.hi + phi.lo;
        const double den = sin_pi(phi_d);
        double sum;
        if (std::abs(den) < 1e-300)
            sum = N * sin_pi(Y);  // every term in phase
        else
            sum = sin_pi(mod2(Y + X - phi_d)) * sin_pi(X) / den;
        G += sum / (double(m) * m * m);
    }
    G *= -4.0 / std::pow(std::numbers::pi, 3);
    const double sign0 = std::fmod(std::abs(n0), 2.0) == 0 ? 1.0 : -1.0;
    const bool odd = std::fmod(N, 2.0) != 0;
    out = sign0 * ((odd ? 0.5 : 0.0) + (checker_r(x_start) - (odd ? -1.0 : 1.0) * checker_r(x_end) - 2 * G) / b);
    return true;
}

}  // namespace mip::detail
