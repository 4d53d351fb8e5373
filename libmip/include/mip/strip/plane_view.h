// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// texstrip's ground plane: a camera at `height` above an infinite textured plane,
// looking along the plane and pitched down by `pitch` degrees, horizontal field
// of view `fov` over `width` square pixels and `rows` rows. Screen point (x, y)
// has x to the right and y down; pixel (px, py) covers [px, px+1) x [py, py+1).
//
// With k = tan(fov/2) / (width/2), a = (x - width/2) k, b = (rows/2 - y) k and
// D = sin(pitch) - b cos(pitch), the ray through (x, y) meets the ground where
// D > 0, at u = height a / D across and v = height (cos(pitch) + b sin(pitch)) / D
// ahead. The texture is repeated `repeat` times per unit of the plane:
// s = repeat u + 1/2 + origin_s, t = repeat (v - v_bottom) + origin_t, v_bottom
// the distance seen at the bottom edge of the band (so, at the origin 0, 0, the
// texture starts at the bottom of the view, centred). The horizon is the row where D = 0.
// Along a screen row v is constant, and along a screen column u is linear in v,
// so a pixel below the horizon sees a trapezoid of texture space with two sides
// of constant t.

#include "mip/strip/checker.h"
#include "mip/strip/sampler.h"

#include <cstdint>

namespace mip {

struct PlaneCamera {
    double height = 1.0;
    double pitch_deg = 3.0;
    double fov_deg = 60.0;
    double repeat = 1.0;
    int64_t width = 1024;
    int64_t rows = 192;
    // Added to every texture coordinate: the plane's texture moved by this
    // much (whole numbers move a periodic texture by whole periods).
    double origin_s = 0, origin_t = 0;
};

// What a pixel sees of the plane.
struct PixelRegion {
    double below = 0;       // the fraction of the pixel below the horizon
    bool bounded = false;   // wholly below: a finite trapezoid in texture space
    CheckerTrapezoid st;    // in (s, t) with U = s, V = t (when bounded)
};

class PlaneView {
public:
    // Throws mip::UsageError naming the option when the camera is not valid or
    // the horizon would fall outside the band.
    explicit PlaneView(const PlaneCamera& camera);

    const PlaneCamera& camera() const { return m_camera; }
    int64_t width() const { return m_camera.width; }
    int64_t rows() const { return m_camera.rows; }
    // Screen y of the horizon, strictly between 0 and rows.
    double horizon() const { return m_horizon; }
    // The largest |pitch| (degrees) that keeps the horizon inside the band.
    static double max_pitch_deg(const PlaneCamera& camera);

    // (s, t) under screen point (x, y); false at or above the horizon.
    bool texture_at(double x, double y, double& s, double& t) const;
    // The footprint of pixel (px, py) at its centre, derivatives exact; false
    // when the centre is at or above the horizon.
    bool footprint(int64_t px, int64_t py, Footprint& fp) const;
    PixelRegion region(int64_t px, int64_t py) const;

private:
    PlaneCamera m_camera;
    double m_k = 0, m_sin = 0, m_cos = 0, m_horizon = 0, m_t0 = 0;
};

}  // namespace mip
