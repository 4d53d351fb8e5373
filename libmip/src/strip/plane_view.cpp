// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/strip/plane_view.h"

#include "mip/core/error.h"

#include <cmath>
#include <numbers>
#include <string>

namespace mip {

namespace {

double radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

std::string text(double v)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

}  // namespace

double PlaneView::max_pitch_deg(const PlaneCamera& c)
{
    const double k = std::tan(radians(c.fov_deg) / 2) / (double(c.width) / 2);
    return std::atan(double(c.rows) / 2 * k) * 180.0 / std::numbers::pi;
}

PlaneView::PlaneView(const PlaneCamera& c) : m_camera(c)
{
    if (!(c.height > 0) || !std::isfinite(c.height))
        throw UsageError("--camera-height " + text(c.height) + ": must be a positive number");
    if (!(c.fov_deg > 0 && c.fov_deg < 170))
        throw UsageError("--fov " + text(c.fov_deg) + ": must be between 0 and 170 degrees");
    if (!(c.repeat > 0) || !std::isfinite(c.repeat))
        throw UsageError("--repeat " + text(c.repeat) + ": must be a positive number");
    if (c.width < 1 || c.rows < 1)
        throw UsageError("--size: the band needs at least one pixel");
    if (!std::isfinite(c.origin_s) || !std::isfinite(c.origin_t))
        throw UsageError("--origin: must be finite numbers");
    const double limit = max_pitch_deg(c);
    if (!(std::abs(c.pitch_deg) < limit))
        throw UsageError("--pitch " + text(c.pitch_deg) + ": puts the horizon outside the band (with --fov " +
                         text(c.fov_deg) + " and this --size, |pitch| must be below " + text(limit) + " degrees)");
    m_k = std::tan(radians(c.fov_deg) / 2) / (double(c.width) / 2);
    m_sin = std::sin(radians(c.pitch_deg));
    m_cos = std::cos(radians(c.pitch_deg));
    m_horizon = double(c.rows) / 2 - (m_sin / m_cos) / m_k;
    // t = 0 at the bottom edge of the band: the texture starts where the view does.
    double s;
    texture_at(0.0, double(c.rows), s, m_t0);
    m_t0 -= c.origin_t;
}

bool PlaneView::texture_at(double x, double y, double& s, double& t) const
{
    const double a = (x - double(m_camera.width) / 2) * m_k;
    const double b = (double(m_camera.rows) / 2 - y) * m_k;
    const double D = m_sin - b * m_cos;
    if (!(D > 0))
        return false;
    const double h = m_camera.height, r = m_camera.repeat;
    s = r * h * a / D + 0.5 + m_camera.origin_s;
    t = r * h * (m_cos + b * m_sin) / D - m_t0 + m_camera.origin_t;
    return true;
}

bool PlaneView::footprint(int64_t px, int64_t py, Footprint& fp) const
{
    const double x = double(px) + 0.5, y = double(py) + 0.5;
    if (!texture_at(x, y, fp.s, fp.t))
        return false;
    const double a = (x - double(m_camera.width) / 2) * m_k;
    const double b = (double(m_camera.rows) / 2 - y) * m_k;
    const double D = m_sin - b * m_cos;
    const double rh = m_camera.repeat * m_camera.height;
    // da/dx = k, db/dy = -k, dD/dy = k cos(pitch).
    fp.dsdx = rh * m_k / D;
    fp.dtdx = 0;
    fp.dsdy = -rh * a * m_k * m_cos / (D * D);
    fp.dtdy = -rh * m_k / (D * D);
    return true;
}

PixelRegion PlaneView::region(int64_t px, int64_t py) const
{
    PixelRegion out;
    const double y0 = double(py), y1 = double(py + 1);
    if (y1 <= m_horizon)
        return out;
    if (y0 <= m_horizon) {
        out.below = y1 - m_horizon;
        return out;
    }
    out.below = 1;
    out.bounded = true;
    double s, t_near, t_far;
    texture_at(double(px), y1, s, t_near);
    texture_at(double(px), y0, s, t_far);
    // On a column, u = a cos(pitch) (v + height tan(pitch)), so with
    // t = repeat v - t0 + origin_t:
    // s = a cos(pitch) (t + t0 - origin_t) + repeat height a sin(pitch) + 1/2 + origin_s.
    const double rh = m_camera.repeat * m_camera.height;
    const double a0 = (double(px) - double(m_camera.width) / 2) * m_k;
    const double a1 = a0 + m_k;
    out.st.v0 = t_near;
    out.st.v1 = t_far;
    out.st.left_b = a0 * m_cos;
    const double shift = m_t0 - m_camera.origin_t;
    out.st.left_a = rh * a0 * m_sin + 0.5 + m_camera.origin_s + a0 * m_cos * shift;
    out.st.right_b = a1 * m_cos;
    out.st.right_a = rh * a1 * m_sin + 0.5 + m_camera.origin_s + a1 * m_cos * shift;
    return out;
}

}  // namespace mip
