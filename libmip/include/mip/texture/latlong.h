// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Lat-long environment maps, filtered on the sphere. A w x h map is read as
// OpenImageIO's TextureSystem::environment() reads a "LatLong Environment"
// whose file says nothing of its border: texel (i, j) has its centre at
// s = (i + 0.5)/w, t = (j + 0.5)/h; t = 0 is the north pole and t = 1 the
// south, so row j spans latitudes pi/2 - pi (j+1)/h .. pi/2 - pi j/h, and s
// is longitude, a full turn across the width (periodic).
//
// A coarser level's texel is the mean of what lies under it weighted by solid
// angle. Along s nothing changes: every texel of a row covers the same solid
// angle, so the level's filter runs as on a flat image with the periodic
// wrap. Along t, source row r's tap of output row i weighs
//   box:    the solid angle of the part of row r inside output row i,
//           proportional to sin(top latitude) - sin(bottom latitude) of that
//           part: an exact area mean of the level above;
//   others: the filter's weight at row r's centre times row r's solid angle,
//           normalised over the taps.
// A tap beyond a pole (row -1 - r above the north pole, 2h - 1 - r below the
// south) is row r seen across the pole: the same latitude, half a turn away
// (the row rotated by w/2 texels; for an odd w, the mean of its rotations by
// floor(w/2) and floor(w/2) + 1). The box filter's taps never reach a pole.

#include "mip/core/filter.h"
#include "mip/core/image.h"
#include "mip/resample/axis_weights.h"
#include "mip/resample/resample.h"

#include <cstdint>
#include <vector>

namespace mip {

// The solid angle of rows [a, b) (fractional rows allowed) of an n-row map,
// over one texel's width of longitude times n / pi: 2 sin(pi (a + b)/(2n))
// sin(pi (b - a)/(2n)) n / pi, which is b - a at the equator of a fine map.
double latlong_rows_solid_angle(double a, double b, int64_t n);

// The taps of output row i for n -> m rows, normalised: indices in
// [-pad, n + pad), those outside [0, n) to be read across the pole.
std::vector<KernelTap> latlong_row_taps(int64_t n, int64_t m, int64_t i, FilterKind filter);

// The vertical step of a lat-long level as the resampler runs it: the source
// with the rows across each pole added (pad_top above row 0, pad_bottom below
// the last), and the plan over that taller source.
struct LatlongRows {
    AxisWeights plan;  // in_size() == n + pad_top + pad_bottom
    int64_t pad_top = 0, pad_bottom = 0;
};
LatlongRows latlong_rows(int64_t n, int64_t m, FilterKind filter);

// The source rows across the poles: rows [0, pad_top) are the source's rows
// pad_top - 1 .. 0 and rows past its bottom its last rows, each rotated half a
// turn; the rest are the source's own. Every value read from `source`.
ResampleSource across_the_poles(const ResampleSource& source, int64_t pad_top, int64_t pad_bottom);

// A light probe as maketx --lightprobe takes it (Debevec's angular map: the
// probe's centre looks forward, its rim straight back, the distance from the
// centre proportional to the angle from forward) made into a lat-long map
// probe.width x probe.height / 2 (at least 1), with maketx's orientation:
// texel (i, j) shows direction d = (sin p sin a, cos p, -sin p cos a) with
// a = 2 pi (i + 0.5)/w and p = pi (1 - (j + 0.5)/h), read from the probe at
// u = (1 + dx r)/2, v = (1 + dy r)/2, r = acos(dz)/(pi |(dx, dy)|), bilinearly
// with texel centres at (k + 0.5)/size and clamped at the edges.
Image lightprobe_to_latlong(ConstImageView probe, int threads);

// Row `row` of `source` rotated half a turn into out (one row, source width).
void rotate_half_turn(const float* row, int64_t width, int channels, float* out);

}  // namespace mip
