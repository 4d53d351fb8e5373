// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Coverage of pixels by thin lines: texstrip's antialiased-lines scene.
//
// A line is the rectangle of `width` around the segment (x0, y0)-(x1, y1), in
// screen pixels (pixel (px, py) is the unit square [px, px+1) x [py, py+1)). The
// ideal value of a pixel is box-filtered coverage, the area of its square inside
// the rectangle: rect_coverage computes it exactly by clipping the rectangle to
// the square (Sutherland-Hodgman) and taking the polygon's area.
//
// Gupta-Sproull (1981) instead looks coverage up by distance alone: the area of
// a disc of unit area (radius 1/sqrt(pi)) around the pixel centre inside the
// infinite strip of the line's width, tabulated once per width at
// gupta_sproull_steps entries per pixel of distance and read at the nearest
// entry. It ignores where the segment ends (pixels are drawn while their
// centre projects onto the segment) and that the pixel is a square.

#include <cstdint>
#include <vector>

namespace mip {

struct LineSegment {
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    double width = 1;
};

// The rectangle's corners, counter-clockwise in (x right, y down) terms.
struct LineRect {
    double x[4], y[4];
};
LineRect line_rect(const LineSegment& line);

// Exact area of pixel (px, py) inside the rectangle, in [0, 1].
double rect_coverage(const LineRect& rect, int64_t px, int64_t py);
// Whether screen point (x, y) is inside the rectangle (edges included).
bool rect_contains(const LineRect& rect, double x, double y);
// Pixels the rectangle can touch: [x0, x1) x [y0, y1), widened by `margin`.
struct PixelBox {
    int64_t x0, y0, x1, y1;
};
PixelBox rect_bounds(const LineRect& rect, double margin);

// Area of the unit-area disc centred `distance` from the centre line of a strip
// of `width`: exact.
double disc_strip_coverage(double distance, double width);

inline constexpr int gupta_sproull_steps = 16;

class GuptaSproullTable {
public:
    explicit GuptaSproullTable(double width);
    // Coverage of a pixel whose centre is `distance` from the centre line.
    double lookup(double distance) const;
    // Beyond this distance coverage is zero.
    double reach() const { return m_reach; }

private:
    std::vector<double> m_table;
    double m_reach;
};

// The scene: lines at eight angles in three rows of widths 0.5, 1 and 2 pixels
// (top to bottom), one per cell of a band of width x height pixels, no two
// within a pixel of each other. Throws mip::UsageError when the band is too
// small to hold them.
std::vector<LineSegment> lines_scene(int64_t width, int64_t height);
inline constexpr double lines_scene_widths[3] = {0.5, 1.0, 2.0};

}  // namespace mip
