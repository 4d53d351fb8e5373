// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/strip/line_coverage.h"

#include "mip/core/error.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace mip {

LineRect line_rect(const LineSegment& l)
{
    const double dx = l.x1 - l.x0, dy = l.y1 - l.y0;
    const double len = std::hypot(dx, dy);
    MIP_ASSERT(len > 0 && l.width > 0);
    const double nx = -dy / len * l.width / 2, ny = dx / len * l.width / 2;
    return {{l.x0 + nx, l.x1 + nx, l.x1 - nx, l.x0 - nx}, {l.y0 + ny, l.y1 + ny, l.y1 - ny, l.y0 - ny}};
}

namespace {

struct Point {
    double x, y;
};

// Keeps the part of `in` where side(p) >= 0; side is affine, so the crossing is
// found by interpolating it.
template <class Side>
int clip(const Point* in, int n, Point* out, Side side)
{
    int m = 0;
    for (int i = 0; i < n; ++i) {
        const Point& a = in[i];
        const Point& b = in[(i + 1) % n];
        const double sa = side(a), sb = side(b);
        if (sa >= 0)
            out[m++] = a;
        if ((sa >= 0) != (sb >= 0)) {
            const double f = sa / (sa - sb);
            out[m++] = {a.x + f * (b.x - a.x), a.y + f * (b.y - a.y)};
        }
    }
    return m;
}

}  // namespace

double rect_coverage(const LineRect& r, int64_t px, int64_t py)
{
    // A convex 4-gon clipped by 4 half-planes has at most 8 vertices.
    Point a[12], b[12];
    for (int i = 0; i < 4; ++i)
        a[i] = {r.x[i], r.y[i]};
    const double x0 = double(px), x1 = double(px + 1), y0 = double(py), y1 = double(py + 1);
    int n = clip(a, 4, b, [&](Point p) { return p.x - x0; });
    n = clip(b, n, a, [&](Point p) { return x1 - p.x; });
    n = clip(a, n, b, [&](Point p) { return p.y - y0; });
    n = clip(b, n, a, [&](Point p) { return y1 - p.y; });
    double twice = 0;
    for (int i = 0; i < n; ++i) {
        const Point& p = a[i];
        const Point& q = a[(i + 1) % n];
        twice += (p.x - x0) * (q.y - y0) - (q.x - x0) * (p.y - y0);
    }
    return std::clamp(std::abs(twice) / 2, 0.0, 1.0);
}

bool rect_contains(const LineRect& r, double x, double y)
{
    // Inside a convex polygon: on the same side of every edge.
    int positive = 0, negative = 0;
    for (int i = 0; i < 4; ++i) {
        const int j = (i + 1) % 4;
        const double cross = (r.x[j] - r.x[i]) * (y - r.y[i]) - (r.y[j] - r.y[i]) * (x - r.x[i]);
        positive += cross > 0;
        negative += cross < 0;
    }
    return positive == 0 || negative == 0;
}

PixelBox rect_bounds(const LineRect& r, double margin)
{
    const auto [xmin, xmax] = std::minmax({r.x[0], r.x[1], r.x[2], r.x[3]});
    const auto [ymin, ymax] = std::minmax({r.y[0], r.y[1], r.y[2], r.y[3]});
    return {int64_t(std::floor(xmin - margin)), int64_t(std::floor(ymin - margin)),
            int64_t(std::floor(xmax + margin)) + 1, int64_t(std::floor(ymax + margin)) + 1};
}

namespace {

// Area of the disc of radius R on the far side of a chord at signed distance d
// from the centre.
double cap_area(double d, double R)
{
    if (d >= R)
        return 0;
    if (d <= -R)
        return std::numbers::pi * R * R;
    return R * R * std::acos(d / R) - d * std::sqrt(R * R - d * d);
}

}  // namespace

double disc_strip_coverage(double distance, double width)
{
    const double R = 1 / std::sqrt(std::numbers::pi);
    const double d = std::abs(distance);
    return std::clamp(cap_area(d - width / 2, R) - cap_area(d + width / 2, R), 0.0, 1.0);
}

GuptaSproullTable::GuptaSproullTable(double width)
    : m_reach(width / 2 + 1 / std::sqrt(std::numbers::pi))
{
    const int n = int(std::ceil(m_reach * gupta_sproull_steps)) + 1;
    for (int i = 0; i < n; ++i)
        m_table.push_back(disc_strip_coverage(double(i) / gupta_sproull_steps, width));
}

double GuptaSproullTable::lookup(double distance) const
{
    const double d = std::abs(distance);
    if (!(d < m_reach))
        return 0;
    const auto i = size_t(std::lround(d * gupta_sproull_steps));
    return i < m_table.size() ? m_table[i] : 0;
}

std::vector<LineSegment> lines_scene(int64_t width, int64_t height)
{
    // Angles chosen to avoid symmetry with the pixel grid, from horizontal to
    // vertical; centres off the pixel grid by a fraction.
    constexpr double angles[8] = {0.0, 4.0, 11.0, 26.0, 45.0, 63.0, 81.0, 90.0};
    const double cw = double(width) / 8, ch = double(height) / 3;
    const double length = 0.8 * std::min(cw, ch) - 2 * lines_scene_widths[2];
    // Cells of at least 10 x 10 pixels hold a line of 4 pixels and its margins.
    if (length < 4)
        throw UsageError("--size " + std::to_string(width) + "x" + std::to_string(height) +
                         ": too small for the lines scene (at least 80x30)");
    std::vector<LineSegment> lines;
    for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 8; ++col) {
            const double cx = (col + 0.5) * cw + 0.31, cy = (row + 0.5) * ch + 0.17;
            const double a = angles[col] * std::numbers::pi / 180;
            const double hx = std::cos(a) * length / 2, hy = -std::sin(a) * length / 2;
            lines.push_back({cx - hx, cy - hy, cx + hx, cy + hy, lines_scene_widths[row]});
        }
    return lines;
}

}  // namespace mip
