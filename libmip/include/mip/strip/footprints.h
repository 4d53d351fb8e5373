// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// A scene given as footprints: per screen pixel, where it looks in a texture.
//
// The file is an OpenEXR image, one pixel per screen pixel, with six channels
// named s, t, dsdx, dtdx, dsdy, dtdy (any order; other channels are ignored):
// the texture coordinates at the pixel's centre (s, t in [0, 1) over the
// texture, t down, as mip/strip/sampler.h has them) and their derivatives per
// screen pixel, the derivative outputs renderers write. A pixel whose s is NaN
// is background: it is drawn as sky and not measured.
//
// The footprint's reference value is the texture's mean over its parallelogram
// (s, t) + a (dsdx, dtdx) + b (dsdy, dtdy), a and b in [-1/2, 1/2]: a grid of
// bilinear level-0 lookups with footprint_reference_density samples per texel
// of the parallelogram's sides (at least 2 per side), cut to at most
// `max_samples` per pixel (both sides scaled alike) when it would take more,
// which is counted. Non-finite derivatives (an infinite footprint) give the
// top level, the texture's mean.

#include "mip/core/image.h"
#include "mip/strip/plane_view.h"
#include "mip/strip/sampler.h"

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace mip {

inline constexpr std::array<std::string_view, 6> footprint_channel_names{"s", "t", "dsdx", "dtdx", "dsdy", "dtdy"};
inline constexpr double footprint_reference_density = 2.0;  // samples per texel along each side

class FootprintMap {
public:
    FootprintMap() = default;
    // width x rows pixels, all background.
    FootprintMap(int64_t width, int64_t rows);
    // The plane's footprints, as PlaneView::footprint gives them.
    static FootprintMap of_plane(const PlaneView& view);

    int64_t width() const { return m_values.width(); }
    int64_t rows() const { return m_values.height(); }
    // False for background.
    bool footprint(int64_t px, int64_t py, Footprint& fp) const;
    void set(int64_t px, int64_t py, const Footprint& fp);
    // The values as stored: six float channels in footprint_channel_names order.
    const Image& values() const { return m_values; }

private:
    Image m_values;
};

// Throws mip::Error("PATH: ...") for a file that is not an image or lacks a
// channel, or whose size at float is over max_bytes (0: no cap).
FootprintMap read_footprints(const std::string& path, int64_t max_bytes = 0);
// OpenEXR, float, zip.
void write_footprints(const std::string& path, const FootprintMap& map);

// The grid footprint_reference uses: samples along each side, and whether
// max_samples cut it.
struct FootprintGrid {
    int along_x = 1, along_y = 1;
    bool capped = false;
};
FootprintGrid footprint_grid(const Footprint& fp, int64_t width0, int64_t height0, int max_samples);

}  // namespace mip
