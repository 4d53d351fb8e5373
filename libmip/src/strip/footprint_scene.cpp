// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "strip/footprint_scene.h"

#include "mip/core/error.h"
#include "mip/io/image_io.h"
#include "mip/texture/block_texture.h"
#include "mip/strip/checker.h"
#include "mip/strip/footprints.h"
#include "strip/strip_bands.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>

namespace mip::detail {

namespace {

bool finite_derivatives(const Footprint& fp)
{
    return std::isfinite(fp.dsdx) && std::isfinite(fp.dtdx) && std::isfinite(fp.dsdy) && std::isfinite(fp.dtdy);
}

// The texture's mean over each footprint's parallelogram (mip/strip/footprints.h).
template <class Source>
uint64_t reference_row(const FootprintMap& map, const Source& source, const SamplerOptions& sampler, int max_samples,
                       int64_t py, float* out, std::atomic<uint64_t>& capped)
{
    uint64_t fetches = 0;
    shade_row(map, py, out, [&](const Footprint& fp, float* pixel) {
        float v[sampler_max_channels];
        if (!finite_derivatives(fp)) {
            // Infinite: the sampler's top level, the texture's mean.
            sample(source, SampleMethod::Trilinear, sampler, fp, v, &fetches);
            set_rgb(pixel, v, source.channels());
            return;
        }
        const FootprintGrid g = footprint_grid(fp, source.width(0), source.height(0), max_samples);
        if (g.capped)
            ++capped;
        const double w = 1.0 / (double(g.along_x) * double(g.along_y));
        double acc[3] = {};
        for (int j = 0; j < g.along_y; ++j) {
            const double b = (j + 0.5) / g.along_y - 0.5;
            for (int i = 0; i < g.along_x; ++i) {
                const double a = (i + 0.5) / g.along_x - 0.5;
                Footprint at;
                at.s = fp.s + a * fp.dsdx + b * fp.dsdy;
                at.t = fp.t + a * fp.dtdx + b * fp.dtdy;
                float rgb[3];
                sample(source, SampleMethod::Bilinear, sampler, at, v, &fetches);
                set_rgb(rgb, v, source.channels());
                for (int c = 0; c < 3; ++c)
                    acc[c] += w * rgb[c];
            }
        }
        for (int c = 0; c < 3; ++c)
            pixel[c] = float(acc[c]);
    });
    return fetches;
}

// The checkerboard's exact mean over each footprint's parallelogram
// (mip/strip/checker.h), in checks.
uint64_t checker_reference_row(const FootprintMap& map, int64_t py, float* out, std::atomic<uint64_t>& capped)
{
    const double checks = checkerboard_checks;
    shade_row(map, py, out, [&](const Footprint& fp, float* pixel) {
        if (!finite_derivatives(fp)) {
            pixel[0] = pixel[1] = pixel[2] = 0.5f;  // an infinite footprint: the checkerboard's mean
            return;
        }
        const auto finite = [](double v) { return std::isfinite(v) ? v : 0.0; };  // as the sampler reads them
        const CheckerParallelogram p{finite(fp.s) * checks, finite(fp.t) * checks, fp.dsdx * checks,
                                     fp.dtdx * checks,      fp.dsdy * checks,      fp.dtdy * checks};
        const CheckerMean m = checker_parallelogram_mean(p, 1.0, 0.0);
        if (m.capped)
            ++capped;
        pixel[0] = pixel[1] = pixel[2] = float(m.mean);
    });
    return 0;
}

// Thirds by footprint size; background pixels are not measured.
PixelParts size_thirds(const FootprintMap& map, LodFormula formula, int64_t width0, int64_t height0)
{
    std::vector<std::pair<double, int64_t>> measured;
    for (int64_t py = 0; py < map.rows(); ++py)
        for (int64_t px = 0; px < map.width(); ++px) {
            Footprint fp;
            if (!map.footprint(px, py, fp))
                continue;
            const double w = double(width0), h = double(height0);
            double lod = level_of_detail(formula, fp.dsdx * w, fp.dtdx * h, fp.dsdy * w, fp.dtdy * h);
            if (std::isnan(lod))
                lod = INFINITY;
            measured.emplace_back(lod, py * map.width() + px);
        }
    std::sort(measured.begin(), measured.end());
    PixelParts parts(size_t(map.width() * map.rows()), -1);
    const size_t n = measured.size();
    for (size_t k = 0; k < n; ++k)
        parts[size_t(measured[k].second)] = static_cast<signed char>(k * 3 / n);
    return parts;
}

int64_t rows_measured(const PixelParts& parts, int64_t width)
{
    int64_t rows = 0;
    for (size_t y = 0; y * size_t(width) < parts.size(); ++y)
        rows += std::any_of(parts.begin() + int64_t(y) * width, parts.begin() + int64_t(y + 1) * width,
                            [](signed char p) { return p >= 0; });
    return rows;
}

void over_checkerboard(const StripOptions& o, const FootprintMap& map, StripResult& result)
{
    result.texture = "checkerboard";
    result.reference = "exact";
    const std::vector<Image> levels = checkerboard_pyramid();
    const MipLevels source(levels);
    const SamplerOptions sampler{WrapMode::Periodic, WrapMode::Periodic, o.lod};
    std::vector<std::function<StripBand()>> makers;
    for (const PlaneMethod& m : plane_methods(o.methods))
        makers.push_back([&, m] {
            return render_band(m.name, map.width(), map.rows(), o.threads, [&](int64_t py, float* out) {
                if (const PatternSamples* p = m.pattern())
                    return pattern_footprint_row(map, source, sampler, *p, o.seed, py, out);
                return footprint_row(map, source, sampler, std::get<SampleMethod>(m.kind), py, out);
            }, {});
        });
    result.bands = timed_bands(makers, o.timing);
    std::atomic<uint64_t> capped{0};
    result.reference_band = render_band(
        result.reference, map.width(), map.rows(), o.threads,
        [&](int64_t py, float* out) { return checker_reference_row(map, py, out, capped); }, {});
    result.capped_pixels = capped.load();
}

void over_texture(const StripOptions& o, const ColorConfig& colors, const FootprintMap& map, StripResult& result)
{
    std::vector<CachedBand> methods;
    for (const PlaneMethod& m : plane_methods(o.methods))
        methods.push_back(footprint_band(map, m, o.seed));
    std::atomic<uint64_t> capped{0};
    const CachedBand reference{result.reference, [&](const TileCache& cache, const SamplerOptions& sampler,
                                                     int64_t py, float* out) {
                                   return reference_row(map, cache, sampler, o.reference_spp, py, out, capped);
                               },
                               {}};
    texture_bands(o, colors, map.width(), map.rows(), methods, reference, result);
    result.capped_pixels = capped.load();
}

}  // namespace

void footprint_scene(const StripOptions& o, const ColorConfig& colors, StripResult& result)
{
    const FootprintMap map = read_footprints(o.footprints, o.max_memory);
    result.scene = "footprints";
    result.footprints = o.footprints;
    result.reference = "footprint";
    int64_t width0 = checkerboard_size, height0 = checkerboard_size;
    if (!o.texture.empty()) {
        const std::optional<TextureHeader> blocks = block_texture_header(o.texture);
        const TextureHeader h = blocks ? *blocks : read_texture_header(o.texture, o.max_memory);
        if (h.level_sizes.empty())
            throw Error(o.texture + ": has no image");
        width0 = int64_t(h.level_sizes[0].first);
        height0 = int64_t(h.level_sizes[0].second);
    }
    const PixelParts parts = size_thirds(map, o.lod, width0, height0);
    if (o.texture.empty())
        over_checkerboard(o, map, result);
    else
        over_texture(o, colors, map, result);
    result.measured_rows = rows_measured(parts, map.width());
    measure_bands(result, parts);
}

}  // namespace mip::detail
