// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// What texstrip's scenes share: rendering a band row by row, timing the bands
// round-robin, measuring them against the reference, and the bands of a
// texture file, each read through its own cold tile cache.

#include "mip/strip/oiio_lookup.h"
#include "mip/strip/sample_pattern.h"
#include "mip/strip/sampler.h"
#include "mip/strip/strip.h"
#include "mip/strip/tile_cache.h"

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <variant>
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

// One band's method on the plane or a footprints file: a lookup of the
// sampler (mip/strip/sampler.h), a supersampling pattern
// (mip/strip/sample_pattern.h), or OpenImageIO's TextureSystem
// (mip/strip/oiio_lookup.h).
struct PlaneMethod {
    std::string name;
    std::variant<SampleMethod, PatternSamples, OiioLookup> kind;
    const PatternSamples* pattern() const { return std::get_if<PatternSamples>(&kind); }
    const OiioLookup* oiio() const { return std::get_if<OiioLookup>(&kind); }
};
// Throws mip::UsageError for a name of no method.
std::vector<PlaneMethod> plane_methods(const std::vector<std::string>& names);
// Throws mip::UsageError for an OpenImageIO method without a texture file.
void check_oiio_methods(const std::vector<PlaneMethod>& methods, const StripOptions& o);

// A row of `view`'s pixels, each the mean of bilinear level-0 lookups at the
// pattern's points mapped through its footprint's parallelogram.
template <class View, class Source>
uint64_t pattern_footprint_row(const View& view, const Source& source, const SamplerOptions& sampler,
                               const PatternSamples& pattern, uint64_t seed, int64_t py, float* out)
{
    uint64_t fetches = 0;
    std::vector<PixelPoint> points;
    shade_row(view, py, out, [&](const Footprint& fp, float* pixel) {
        pattern_points(pattern, seed, (pixel - out) / 3, py, points);
        float v[sampler_max_channels];
        sample_points(source, points, sampler, fp, v, &fetches);
        set_rgb(pixel, v, source.channels());
    });
    return fetches;
}

// What the bands of OpenImageIO's methods need to know of the file, read
// once from its headers: how its stored values decode to linear light.
struct StoredValues {
    const ColorConfig* colors = nullptr;
    ColorSpace space;
    int alpha_channel = -1;
};

// A row of `view`'s pixels, each one TextureSystem::texture() call at its
// footprint, decoded to linear after the lookup. Costs nothing countable: 0.
template <class View>
uint64_t oiio_row(const View& view, const OiioTextures& ts, const OiioLookup& how, const SamplerOptions& sampler,
                  const StoredValues& stored, int64_t py, float* out)
{
    const int ch = ts.channels();
    std::vector<float> raw(size_t(view.width() * ch), 0.0f);
    std::vector<char> plane(size_t(view.width()), 0);
    for (int64_t px = 0; px < view.width(); ++px) {
        Footprint fp;
        if (view.footprint(px, py, fp)) {
            ts.lookup(how, sampler.wrap_s, sampler.wrap_t, fp, &raw[size_t(px * ch)]);
            plane[size_t(px)] = 1;
        }
    }
    stored.colors->to_linear(ImageView{raw.data(), view.width(), 1, ch, ch, view.width() * ch}, stored.alpha_channel,
                             stored.space, PixelType::Float, 1);
    for (int64_t px = 0; px < view.width(); ++px, out += 3) {
        if (plane[size_t(px)])
            set_rgb(out, &raw[size_t(px * ch)], ch);
        else
            set_sky(out);
    }
    return 0;
}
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
        float v[sampler_max_channels];
        sample(source, method, sampler, fp, v, &fetches);
        set_rgb(pixel, v, source.channels());
    });
    return fetches;
}

// A row through a file's tile cache, with the sampler options its wraps give.
using CachedRow = std::function<uint64_t(const TileCache&, const SamplerOptions&, int64_t, float*)>;
// A row through OpenImageIO's TextureSystem.
using OiioRow = std::function<uint64_t(const OiioTextures&, const SamplerOptions&, const StoredValues&, int64_t,
                                       float*)>;
struct CachedBand {
    std::string name;
    CachedRow row;
    OiioRow oiio;  // instead of row, for OpenImageIO's methods
};

// The band of `method` over a file, through the view's footprints (a plane
// method's supersampling patterns project their own points instead: the
// caller's `pattern_row`).
template <class View>
CachedBand footprint_band(const View& view, const PlaneMethod& method, uint64_t seed)
{
    if (const OiioLookup* how = method.oiio())
        return {method.name, {}, [&view, how = *how](const OiioTextures& ts, const SamplerOptions& sampler,
                                                      const StoredValues& stored, int64_t py, float* out) {
                    return oiio_row(view, ts, how, sampler, stored, py, out);
                }};
    if (const PatternSamples* p = method.pattern())
        return {method.name, [&view, p = *p, seed](const TileCache& cache, const SamplerOptions& sampler, int64_t py,
                                                   float* out) {
                    return pattern_footprint_row(view, cache, sampler, p, seed, py, out);
                },
                {}};
    return {method.name, [&view, m = std::get<SampleMethod>(method.kind)](const TileCache& cache,
                                                                           const SamplerOptions& sampler, int64_t py,
                                                                           float* out) {
                return footprint_row(view, cache, sampler, m, py, out);
            },
            {}};
}

// The methods' bands and the reference's over o.texture, each band through its
// own cold cache every run (so its time includes its reads, and its tiles are
// its own; OpenImageIO's methods through their own TextureSystem, started
// cold); fills result.bands, reference_band, texture, tiles and level_tiles
// (the run's tile totals are mipkit's caches', not OpenImageIO's).
void texture_bands(const StripOptions& o, const ColorConfig& colors, int64_t width, int64_t rows,
                   const std::vector<CachedBand>& methods, const CachedBand& reference, StripResult& result);

}  // namespace mip::detail
