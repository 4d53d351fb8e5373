// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// The sampling methods over any texel source with levels(), channels(),
// level_width/height(level) and texel(level, x, y, c) (MipLevels, TileCache):
// one template, instantiated in sampler.cpp for levels in memory and in
// sampler_tiles.cpp for a file's tiles (which needs OpenImageIO).

#include "mip/core/error.h"
#include "mip/strip/sampler.h"

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

namespace mip::detail {

constexpr int max_channels = sampler_max_channels;

template <class Source>
struct Sampler {
    const Source& src;
    const SamplerOptions& opt;
    int channels;
    uint64_t fetches = 0;

    // The accumulated value out, non-finite as 0, and the texels counted.
    void finish(const double* acc, float* out, uint64_t* counted) const
    {
        for (int c = 0; c < src.channels(); ++c)
            out[c] = c < max_channels && std::isfinite(acc[c]) ? float(acc[c]) : 0.0f;
        if (counted)
            *counted += fetches;
    }

    // Clamps a level of detail into the pyramid; non-finite and huge go to the top.
    double clamp_lod(double lod) const
    {
        const double top = double(src.levels() - 1);
        if (std::isnan(lod))
            return top;
        return std::clamp(lod, 0.0, top);
    }

    // Adds weight * texel (l, x, y) into acc, indices wrapped.
    void add_texel(int l, int64_t x, int64_t y, double weight, double* acc)
    {
        const int64_t wx = wrap_index(opt.wrap_s, x, src.width(l));
        const int64_t wy = wrap_index(opt.wrap_t, y, src.height(l));
        ++fetches;
        if (wx < 0 || wy < 0)
            return;  // black border
        const float* p = src.texel(l, wx, wy);
        for (int c = 0; c < channels; ++c)
            acc[c] += weight * double(p[c]);
    }

    // A coordinate in double, before anything else touches it: non-finite
    // reads 0; periodic and mirror axes drop whole periods (exactly: v -
    // floor(v) is exact), so a footprint moved by whole periods samples alike
    // wherever it is; on the others, far-off values stop at +-1e6 (outside
    // either way), keeping the integer conversions below in range.
    static double reduce(double v, WrapMode wrap)
    {
        if (!std::isfinite(v))
            return 0.0;
        if (wrap == WrapMode::Periodic)
            return v - std::floor(v);
        if (wrap == WrapMode::Mirror)
            return v - 2.0 * std::floor(v / 2.0);
        return std::clamp(v, -1e6, 1e6);
    }
    double reduce_s(double s) const { return reduce(s, opt.wrap_s); }
    double reduce_t(double t) const { return reduce(t, opt.wrap_t); }
    // A derivative: non-finite reads 0 (callers test for those first).
    static double finite(double v) { return std::isfinite(v) ? v : 0.0; }

    void nearest(int l, double s, double t, double* acc)
    {
        const double x = std::floor(reduce_s(s) * double(src.width(l)));
        const double y = std::floor(reduce_t(t) * double(src.height(l)));
        add_texel(l, int64_t(x), int64_t(y), 1.0, acc);
    }

    void bilinear(int l, double s, double t, double weight, double* acc)
    {
        const double x = reduce_s(s) * double(src.width(l)) - 0.5;
        const double y = reduce_t(t) * double(src.height(l)) - 0.5;
        const double x0 = std::floor(x), y0 = std::floor(y);
        const double fx = x - x0, fy = y - y0;
        const auto ix = int64_t(x0), iy = int64_t(y0);
        add_texel(l, ix, iy, weight * (1 - fx) * (1 - fy), acc);
        add_texel(l, ix + 1, iy, weight * fx * (1 - fy), acc);
        add_texel(l, ix, iy + 1, weight * (1 - fx) * fy, acc);
        add_texel(l, ix + 1, iy + 1, weight * fx * fy, acc);
    }

    void trilinear(double lod, double s, double t, double weight, double* acc)
    {
        lod = clamp_lod(lod);
        const int l0 = int(std::floor(lod));
        const double f = lod - l0;
        if (f == 0.0 || l0 + 1 >= src.levels()) {
            bilinear(l0, s, t, weight, acc);
            return;
        }
        bilinear(l0, s, t, weight * (1 - f), acc);
        bilinear(l0 + 1, s, t, weight * f, acc);
    }

    // Derivatives in level-0 texels.
    void texel_derivatives(const Footprint& fp, double& dudx, double& dvdx, double& dudy, double& dvdy) const
    {
        const double w = double(src.width(0)), h = double(src.height(0));
        dudx = fp.dsdx * w;
        dvdx = fp.dtdx * h;
        dudy = fp.dsdy * w;
        dvdy = fp.dtdy * h;
    }

    void aniso(const Footprint& fp, int max_probes, double* acc)
    {
        double dudx, dvdx, dudy, dvdy;
        texel_derivatives(fp, dudx, dvdx, dudy, dvdy);
        const double px = std::hypot(dudx, dvdx), py = std::hypot(dudy, dvdy);
        const double pmax = std::max(px, py), pmin = std::min(px, py);
        if (!std::isfinite(pmax) || !(pmax > 0)) {
            trilinear(std::isfinite(pmax) ? 0.0 : INFINITY, fp.s, fp.t, 1.0, acc);
            return;
        }
        // The GPU scheme (EXT_texture_filter_anisotropic): N probes, N the
        // anisotropy clamped to the maximum, the level from the major axis / N.
        const double ratio = pmin > 0 ? pmax / pmin : double(max_probes);
        const int n = std::clamp(int(std::ceil(ratio - 1e-9)), 1, max_probes);
        const double lod = std::log2(pmax / n);
        // Probes evenly spaced along the major axis, in (s, t).
        const double ms = px >= py ? fp.dsdx : fp.dsdy;
        const double mt = px >= py ? fp.dtdx : fp.dtdy;
        for (int i = 0; i < n; ++i) {
            const double offset = (i + 0.5) / n - 0.5;
            trilinear(lod, fp.s + offset * ms, fp.t + offset * mt, 1.0 / n, acc);
        }
    }

    void ewa(const Footprint& fp, double* acc)
    {
        double dudx, dvdx, dudy, dvdy;
        texel_derivatives(fp, dudx, dvdx, dudy, dvdy);
        // Major and minor axes in level-0 texels; clamp the eccentricity by
        // widening the minor axis.
        double a0u = dudx, a0v = dvdx, a1u = dudy, a1v = dvdy;
        double l0 = std::hypot(a0u, a0v), l1 = std::hypot(a1u, a1v);
        if (!std::isfinite(l0) || !std::isfinite(l1)) {
            trilinear(INFINITY, fp.s, fp.t, 1.0, acc);
            return;
        }
        if (l0 < l1) {
            std::swap(a0u, a1u);
            std::swap(a0v, a1v);
            std::swap(l0, l1);
        }
        if (l0 == 0.0) {
            bilinear(0, fp.s, fp.t, 1.0, acc);
            return;
        }
        if (l1 * ewa_max_eccentricity < l0) {
            const double scale = l0 / (l1 * ewa_max_eccentricity + 1e-300);
            if (l1 > 0) {
                a1u *= scale;
                a1v *= scale;
            } else {  // degenerate: a minor axis perpendicular to the major one
                a1u = -a0v / ewa_max_eccentricity;
                a1v = a0u / ewa_max_eccentricity;
            }
            l1 = l0 / ewa_max_eccentricity;
        }
        // The level where the minor axis spans about one texel, blended with the next.
        const double lod = clamp_lod(std::log2(std::max(l1, 1e-300)));
        const int lv = int(std::floor(lod));
        const double f = lod - lv;
        // lod is clamped to the last level, so f > 0 means level lv + 1 exists.
        double fine[max_channels] = {}, coarse[max_channels] = {};
        ewa_level(lv, fp, a0u, a0v, a1u, a1v, fine);
        if (f > 0)
            ewa_level(lv + 1, fp, a0u, a0v, a1u, a1v, coarse);
        for (int c = 0; c < channels; ++c)
            acc[c] += (1 - f) * fine[c] + f * coarse[c];
    }

    // EWA at one level: Gaussian weights exp(-alpha r^2) - exp(-alpha) over the
    // ellipse r^2 < 1 spanned by the axes (given in level-0 texels).
    void ewa_level(int l, const Footprint& fp, double a0u, double a0v, double a1u, double a1v, double* acc)
    {
        const double sx = double(src.width(l)) / double(src.width(0));
        const double sy = double(src.height(l)) / double(src.height(0));
        a0u *= sx;
        a1u *= sx;
        a0v *= sy;
        a1v *= sy;
        // Where the level of detail was clamped (the footprint is larger than the
        // coarsest level can show), shrink the ellipse to a minor axis of one
        // texel there: the coarsest level already averages what it would cover.
        const double minor = std::min(std::hypot(a0u, a0v), std::hypot(a1u, a1v));
        if (minor > 1.0) {
            a0u /= minor;
            a0v /= minor;
            a1u /= minor;
            a1v /= minor;
        }
        const double cs = reduce_s(fp.s) * double(src.width(l)) - 0.5, ct = reduce_t(fp.t) * double(src.height(l)) - 0.5;
        // Implicit ellipse A u^2 + B u v + C v^2 = F (Heckbert), normalised to F = 1.
        double A = a0v * a0v + a1v * a1v + 1;
        double B = -2 * (a0u * a0v + a1u * a1v);
        double C = a0u * a0u + a1u * a1u + 1;
        const double F = A * C - B * B / 4;
        A /= F;
        B /= F;
        C /= F;
        const double det = -B * B + 4 * A * C;
        const double iu = 2 * std::sqrt(det * C) / det, iv = 2 * std::sqrt(A * det) / det;
        const int64_t u0 = int64_t(std::ceil(cs - iu)), u1 = int64_t(std::floor(cs + iu));
        const int64_t v0 = int64_t(std::ceil(ct - iv)), v1 = int64_t(std::floor(ct + iv));
        constexpr double alpha = 2.0;  // Gaussian falloff, pbrt's value
        const double edge = std::exp(-alpha);
        double sum[max_channels] = {};
        double total = 0;
        for (int64_t v = v0; v <= v1; ++v) {
            const double dv = double(v) - ct;
            for (int64_t u = u0; u <= u1; ++u) {
                const double du = double(u) - cs;
                const double r2 = A * du * du + B * du * dv + C * dv * dv;
                if (r2 < 1) {
                    const double w = std::exp(-alpha * r2) - edge;
                    add_texel(l, u, v, w, sum);
                    total += w;
                }
            }
        }
        if (total > 0)
            for (int c = 0; c < channels; ++c)
                acc[c] += sum[c] / total;
        else
            bilinear(l, fp.s, fp.t, 1.0, acc);
    }

    void supersample(const Footprint& fp, std::span<const PixelPoint> points, double* acc)
    {
        const double w = 1.0 / double(points.size());
        const double dsdx = finite(fp.dsdx), dtdx = finite(fp.dtdx), dsdy = finite(fp.dsdy), dtdy = finite(fp.dtdy);
        for (const PixelPoint& p : points) {
            const double ox = p.x - 0.5, oy = p.y - 0.5;
            bilinear(0, fp.s + ox * dsdx + oy * dsdy, fp.t + ox * dtdx + oy * dtdy, w, acc);
        }
    }
};

template <class Source>
void sample_any(const Source& source, SampleMethod method, const SamplerOptions& options, const Footprint& given,
                float* out, uint64_t* fetches)
{
    Sampler<Source> s{source, options, std::min(source.channels(), max_channels)};
    // The centre reduced first: every probe is placed from the reduced one.
    Footprint fp = given;
    fp.s = s.reduce_s(fp.s);
    fp.t = s.reduce_t(fp.t);
    double acc[max_channels] = {};
    switch (method) {
    case SampleMethod::Point: s.nearest(0, fp.s, fp.t, acc); break;
    case SampleMethod::Bilinear: s.bilinear(0, fp.s, fp.t, 1.0, acc); break;
    case SampleMethod::NearestMip: {
        double dudx, dvdx, dudy, dvdy;
        s.texel_derivatives(fp, dudx, dvdx, dudy, dvdy);
        const double lod = s.clamp_lod(level_of_detail(options.lod, dudx, dvdx, dudy, dvdy));
        s.nearest(int(std::lround(lod)), fp.s, fp.t, acc);
        break;
    }
    case SampleMethod::Trilinear: {
        double dudx, dvdx, dudy, dvdy;
        s.texel_derivatives(fp, dudx, dvdx, dudy, dvdy);
        s.trilinear(level_of_detail(options.lod, dudx, dvdx, dudy, dvdy), fp.s, fp.t, 1.0, acc);
        break;
    }
    case SampleMethod::Aniso2:
    case SampleMethod::Aniso4:
    case SampleMethod::Aniso8:
    case SampleMethod::Aniso16: s.aniso(fp, info(method).anisotropy, acc); break;
    case SampleMethod::Ewa: s.ewa(fp, acc); break;
    }
    s.finish(acc, out, fetches);
}

template <class Source>
void sample_points_any(const Source& source, std::span<const PixelPoint> points, const SamplerOptions& options,
                       const Footprint& given, float* out, uint64_t* fetches)
{
    Sampler<Source> s{source, options, std::min(source.channels(), max_channels)};
    Footprint fp = given;
    fp.s = s.reduce_s(fp.s);
    fp.t = s.reduce_t(fp.t);
    double acc[max_channels] = {};
    s.supersample(fp, points, acc);
    s.finish(acc, out, fetches);
}

}  // namespace mip::detail
