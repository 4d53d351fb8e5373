// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// What texstrip's scenes share: rendering a band row by row, timing the bands
// round-robin, measuring them against the reference, and the bands of a
// texture file, each read through its own cold tile cache.

#include "mip/strip/sampler.h"
#include "mip/strip/strip.h"
#include "mip/strip/tile_cache.h"

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace mip::detail {

// A warning for the reader of the table: to o.on_warning now, and into
// result.warnings.
void warn(const StripOptions& o, StripResult& result, std::string text);

// Renders one band row by row: row(py, out_row) returns the row's cost. Rows run
// in passes of strip_pass_rows; between passes `between` runs on one thread.
StripBand render_band(std::string name, int64_t width, int64_t rows, int threads,
                      const std::function<uint64_t(int64_t, float*)>& row, const std::function<void()>& between);

// Each maker renders its band; all of them are timed round-robin
// (mip/core/timing.h), and each band keeps its last rendering, which every run
// gives alike, with the median, fastest and slowest time of its runs.
std::vector<StripBand> timed_bands(const std::vector<std::function<StripBand()>>& makers, const TimingOptions& timing);

// Which third each pixel is measured in (0, 1, 2: StripResult::part_names), or
// -1 for one that is not measured; width x rows, row by row.
using PixelParts = std::vector<signed char>;
// Errors of every band against the reference over the measured pixels.
void measure_bands(StripResult& result, const PixelParts& parts);

void set_rgb(float* out, const float* v, int channels);
void set_sky(float* out);

std::vector<SampleMethod> plane_methods(const std::vector<std::string>& names);
// The procedural checkerboard's levels (checkerboard_size, box-filtered).
std::vector<Image> checkerboard_pyramid();

// Row py of `view` (anything with width() and footprint(px, py, fp)): shade(fp,
// out_pixel) for each pixel with a footprint, the sky for the others.
template <class View, class Shade>
void shade_row(const View& view, int64_t py, float* out, Shade&& shade)
{
    for (int64_t px = 0; px < view.width(); ++px, out += 3) {
        Footprint fp;
        if (view.footprint(px, py, fp))
            shade(fp, out);
        else
            set_sky(out);
    }
}

// A row of `view`'s pixels, each sampled at its footprint.
template <class View, class Source>
uint64_t footprint_row(const View& view, const Source& source, const SamplerOptions& sampler, SampleMethod method,
                       int64_t py, float* out)
{
    uint64_t fetches = 0;
    shade_row(view, py, out, [&](const Footprint& fp, float* pixel) {
        float v[16];
        sample(source, method, sampler, fp, v, &fetches);
        set_rgb(pixel, v, source.channels());
    });
    return fetches;
}

// A row through a file's tile cache, with the sampler options its wraps give.
using CachedRow = std::function<uint64_t(const TileCache&, const SamplerOptions&, int64_t, float*)>;
struct CachedBand {
    std::string name;
    CachedRow row;
};

// The methods' bands and the reference's over o.texture, each band through its
// own cold cache every run (so its time includes its reads, and its tiles are
// its own); fills result.bands, reference_band, texture, tiles and level_tiles.
void texture_bands(const StripOptions& o, const ColorConfig& colors, int64_t width, int64_t rows,
                   const std::vector<CachedBand>& methods, const CachedBand& reference, StripResult& result);

}  // namespace mip::detail
