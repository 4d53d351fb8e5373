// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/strip/strip.h"

#include "core/enum_table.h"
#include "mip/core/error.h"
#include "mip/strip/line_coverage.h"
#include "mip/core/parallel.h"
#include "strip/footprint_scene.h"
#include "strip/strip_bands.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <functional>

namespace mip {

static_assert(strip_scene_table.size() == 2, "one row per StripScene");
static_assert(line_method_table.size() == 3, "one row per LineMethod");

std::optional<StripScene> parse_strip_scene(std::string_view name)
{
    if (const auto* row = detail::find_by_name(strip_scene_table, name))
        return row->scene;
    return std::nullopt;
}

std::string strip_scene_names(std::string_view separator) { return detail::join_names(strip_scene_table, separator); }

std::optional<LineMethod> parse_line_method(std::string_view name)
{
    if (const auto* row = detail::find_by_name(line_method_table, name))
        return row->method;
    return std::nullopt;
}

const LineMethodInfo& info(LineMethod method)
{
    if (const auto* row = detail::find_row(line_method_table, &LineMethodInfo::method, method))
        return *row;
    MIP_UNREACHABLE("LineMethod missing from line_method_table");
}

std::vector<std::string> default_strip_methods(StripScene scene)
{
    std::vector<std::string> names;
    if (scene == StripScene::Lines)
        return {"point", "ss4", "ss16", "ss64", "gupta-sproull"};
    for (const SampleMethodInfo& m : sample_method_table)
        names.emplace_back(m.name);
    for (const char* ss : {"ss4", "ss16", "ss64"})
        names.emplace_back(ss);
    return names;
}

std::vector<std::string> convergence_methods()
{
    std::vector<std::string> names;
    for (const SamplePatternInfo& p : sample_pattern_table)
        for (int n : convergence_counts)
            names.push_back(PatternSamples{p.pattern, n}.name());
    return names;
}

std::string strip_method_names(StripScene scene, std::string_view separator)
{
    const std::string patterns = pattern_names(separator);
    if (scene == StripScene::Lines)
        return detail::join_names(line_method_table, separator) + std::string(separator) + patterns;
    return sample_method_names(separator) + std::string(separator) + patterns + std::string(separator) +
           oiio_lookup_names();
}

namespace {

// The plane over a texture source (MipLevels or TileCache).
template <class Source>
struct PlaneRender {
    const PlaneView& view;
    const Source& source;
    SamplerOptions sampler;

    // The pattern's samples of each pixel, each projected exactly, bilinear in level 0.
    uint64_t pattern_row(const PatternSamples& pattern, uint64_t seed, int64_t py, float* out) const
    {
        uint64_t fetches = 0;
        float v[sampler_max_channels];
        std::vector<PixelPoint> points;
        const double w = 1.0 / double(pattern.count);
        for (int64_t px = 0; px < view.width(); ++px, out += 3) {
            pattern_points(pattern, seed, px, py, points);
            double acc[3] = {};
            for (const PixelPoint& p : points) {
                Footprint fp;
                float rgb[3];
                if (view.texture_at(double(px) + p.x, double(py) + p.y, fp.s, fp.t)) {
                    sample(source, SampleMethod::Bilinear, sampler, fp, v, &fetches);
                    detail::set_rgb(rgb, v, source.channels());
                } else {
                    detail::set_sky(rgb);
                }
                for (int c = 0; c < 3; ++c)
                    acc[c] += w * rgb[c];
            }
            for (int c = 0; c < 3; ++c)
                out[c] = float(acc[c]);
        }
        return fetches;
    }

    uint64_t row(const detail::PlaneMethod& method, uint64_t seed, int64_t py, float* out) const
    {
        if (const PatternSamples* p = method.pattern())
            return pattern_row(*p, seed, py, out);
        return detail::footprint_row(view, source, sampler, std::get<SampleMethod>(method.kind), py, out);
    }
};

// The exact checkerboard over each pixel's footprint.
uint64_t checker_row(const PlaneView& view, int64_t py, float* out, std::atomic<uint64_t>& capped)
{
    const double checks = checkerboard_checks;
    for (int64_t px = 0; px < view.camera().width; ++px, out += 3) {
        const PixelRegion r = view.region(px, py);
        if (r.bounded) {
            CheckerTrapezoid q = r.st;
            q.v0 *= checks;
            q.v1 *= checks;
            q.left_a *= checks;
            q.right_a *= checks;
            const CheckerMean m = checker_mean(q, 1.0, 0.0);
            if (m.capped)
                ++capped;
            out[0] = out[1] = out[2] = float(m.mean);
        } else {
            for (int c = 0; c < 3; ++c)
                out[c] = float(r.below * 0.5 + (1 - r.below) * strip_sky[c]);
        }
    }
    return 0;
}

int reference_side(int spp)
{
    const int side = int(std::lround(std::sqrt(double(spp))));
    if (spp < 1 || side * side != spp || side > 256)
        throw UsageError("--reference-spp " + std::to_string(spp) + ": must be a square number from 1 to 65536");
    return side;
}

// The procedural checkerboard, against its exact box-filtered reference.
void plane_over_checkerboard(const StripOptions& o, const PlaneView& view, StripResult& result)
{
    const PlaneCamera& cam = view.camera();
    result.texture = "checkerboard";
    result.reference = "exact";
    const std::vector<Image> levels = detail::checkerboard_pyramid();
    const MipLevels source(levels);
    const PlaneRender<MipLevels> render{view, source, {WrapMode::Periodic, WrapMode::Periodic, o.lod}};
    std::vector<std::function<StripBand()>> makers;
    for (const detail::PlaneMethod& m : detail::plane_methods(o.methods))
        makers.push_back([&, m] {
            return detail::render_band(m.name, cam.width, cam.rows, o.threads,
                                       [&](int64_t py, float* out) { return render.row(m, o.seed, py, out); }, {});
        });
    result.bands = detail::timed_bands(makers, o.timing);
    std::atomic<uint64_t> capped{0};
    result.reference_band = detail::render_band(
        "exact", cam.width, cam.rows, o.threads,
        [&](int64_t py, float* out) { return checker_row(view, py, out, capped); }, {});
    result.capped_pixels = capped.load();
}

// The reference's side: o's, or, when that would take longer than the budget
// (or 1 s) and the user left it to texstrip, the largest that fits, but never
// under twice the largest ssN side measured. Judged from an ss4 band rendered
// once through a cold cache: the reference's cost is its samples'.
int fitted_side(const StripOptions& o, const ColorConfig& colors, const PlaneView& view, int side,
                StripResult& result)
{
    using Clock = std::chrono::steady_clock;
    const Clock::time_point start = Clock::now();
    {
        TileCache cache(o.texture, colors, o.cache_bytes, o.max_memory);
        const SamplerOptions sampler{o.wrap.value_or(cache.wrap_s()), o.wrap.value_or(cache.wrap_t()), o.lod};
        detail::render_band("probe", view.width(), view.rows(), o.threads, [&](int64_t py, float* out) {
            return PlaneRender<TileCache>{view, cache, sampler}.pattern_row({SamplePattern::Grid, 4}, 0, py, out);
        }, [&] { cache.collect(); });
    }
    const double per_sample = std::chrono::duration<double>(Clock::now() - start).count() / 4;
    const double allowed = std::max(o.timing.budget_seconds, 1.0);
    const auto seconds = [&](int s) { return per_sample * double(s) * double(s); };
    if (seconds(side) <= allowed)
        return side;
    int least = 2;
    for (const detail::PlaneMethod& m : detail::plane_methods(o.methods))
        if (const PatternSamples* p = m.pattern())
            least = std::max(least, 2 * int(std::ceil(std::sqrt(double(p->count)))));
    int fit = side;
    if (!o.reference_spp_fixed)
        while (fit > least && seconds(fit) > allowed)
            --fit;
    char text[320];
    if (fit == side)
        std::snprintf(text, sizeof text, "the reference, ss%d, will take about %.0f s, over --time-budget %g s%s",
                      side * side, seconds(side), o.timing.budget_seconds,
                      o.reference_spp_fixed ? " (as --reference-spp asks)" : "");
    else
        std::snprintf(text, sizeof text,
                      "reference ss%d (about %.1f s) instead of ss%d, which would take about %.0f s, over "
                      "--time-budget %g s (--reference-spp insists)",
                      fit * fit, seconds(fit), side * side, seconds(side), o.timing.budget_seconds);
    detail::warn(o, result, text);
    return fit;
}

// A texture file, against level 0 supersampled; each band's tiles counted.
void plane_over_texture(const StripOptions& o, const ColorConfig& colors, const PlaneView& view, int side,
                        StripResult& result)
{
    side = fitted_side(o, colors, view, side, result);
    result.reference = "ss" + std::to_string(side * side);
    std::vector<detail::CachedBand> methods;
    for (const detail::PlaneMethod& m : detail::plane_methods(o.methods)) {
        if (m.oiio()) {
            methods.push_back(detail::footprint_band(view, m, o.seed));
            continue;
        }
        methods.push_back({m.name, [&view, m, seed = o.seed](const TileCache& cache, const SamplerOptions& sampler,
                                                             int64_t py, float* out) {
                               return PlaneRender<TileCache>{view, cache, sampler}.row(m, seed, py, out);
                           },
                           {}});
    }
    const detail::CachedBand reference{
        result.reference, [&view, side](const TileCache& cache, const SamplerOptions& sampler, int64_t py, float* out) {
            return PlaneRender<TileCache>{view, cache, sampler}.pattern_row({SamplePattern::Grid, side * side}, 0, py,
                                                                            out);
        },
        {}};
    detail::texture_bands(o, colors, view.width(), view.rows(), methods, reference, result);
}

StripResult render_plane(const StripOptions& o, const ColorConfig& colors)
{
    StripResult result;
    result.part_names = {"near", "middle", "far"};
    result.cost_unit = "texels";
    const int side = reference_side(o.reference_spp);
    detail::check_oiio_methods(detail::plane_methods(o.methods), o);  // bad names fail before any work
    if (!o.footprints.empty()) {
        detail::footprint_scene(o, colors, result);
        return result;
    }
    const PlaneView view(o.camera);
    const PlaneCamera& cam = view.camera();
    result.scene = "plane";
    result.horizon = view.horizon();
    if (o.texture.empty())
        plane_over_checkerboard(o, view, result);
    else
        plane_over_texture(o, colors, view, side, result);
    // Rows that see the plane: from the one the horizon cuts (or the first below
    // it) down; thirds by row, the first third nearest the horizon.
    const int64_t first = std::clamp<int64_t>(int64_t(std::floor(view.horizon())), 0, cam.rows - 1);
    const int64_t count = cam.rows - first;
    result.measured_rows = count;
    detail::PixelParts parts(size_t(cam.width * cam.rows), -1);
    for (int64_t y = first; y < cam.rows; ++y)
        std::fill_n(parts.begin() + y * cam.width, cam.width, static_cast<signed char>(2 - (y - first) * 3 / count));
    detail::measure_bands(result, parts);
    return result;
}

// A method of the lines scene: its own (area, gupta-sproull) or a pattern's
// point tests (point is ss1).
struct LinesMethod {
    std::string name;
    LineMethod method = LineMethod::Point;
    PatternSamples pattern;
};

std::vector<LinesMethod> lines_methods(const std::vector<std::string>& names)
{
    std::vector<LinesMethod> out;
    for (const std::string& n : names) {
        if (const auto m = parse_line_method(n))
            out.push_back({std::string(info(*m).name), *m, {SamplePattern::Grid, 1}});
        else if (const auto p = parse_pattern(n))
            out.push_back({p->name(), LineMethod::Point, *p});
        else
            throw UsageError("--methods: unknown method '" + n + "' for the lines scene (one of: " +
                             strip_method_names(StripScene::Lines) + ")");
    }
    return out;
}

// Coverage of pixel (px, py) by one line, by method; adds the evaluations made.
double line_coverage(const LinesMethod& method, uint64_t seed, const LineRect& rect, const LineSegment& line,
                     const GuptaSproullTable& table, int64_t px, int64_t py, std::vector<PixelPoint>& points,
                     uint64_t& evaluations)
{
    switch (method.method) {
    case LineMethod::Area: ++evaluations; return rect_coverage(rect, px, py);
    case LineMethod::GuptaSproull: {
        ++evaluations;
        const double dx = line.x1 - line.x0, dy = line.y1 - line.y0;
        const double len = std::hypot(dx, dy);
        const double cx = double(px) + 0.5 - line.x0, cy = double(py) + 0.5 - line.y0;
        const double along = (cx * dx + cy * dy) / len;
        if (along < 0 || along > len)
            return 0;  // the method has no notion of the line's ends
        return table.lookup((cx * -dy + cy * dx) / len);
    }
    case LineMethod::Point: {
        pattern_points(method.pattern, seed, px, py, points);
        int inside = 0;
        for (const PixelPoint& p : points)
            inside += rect_contains(rect, double(px) + p.x, double(py) + p.y);
        evaluations += uint64_t(points.size());
        return double(inside) / double(points.size());
    }
    }
    MIP_UNREACHABLE("unhandled LineMethod");
}

StripResult render_lines(const StripOptions& o)
{
    const int64_t width = o.camera.width, rows = o.camera.rows;
    const std::vector<LinesMethod> methods = lines_methods(o.methods);
    const std::vector<LineSegment> lines = lines_scene(width, rows);
    std::vector<LineRect> rects;
    std::vector<GuptaSproullTable> tables;
    std::vector<PixelBox> boxes;
    for (const LineSegment& l : lines) {
        rects.push_back(line_rect(l));
        tables.emplace_back(l.width);
        // Gupta-Sproull reaches the disc's radius beyond the rectangle.
        boxes.push_back(rect_bounds(rects.back(), 1.0));
    }
    const auto band = [&](const LinesMethod& method) {
        return detail::render_band(method.name, width, rows, o.threads,
                           [&](int64_t py, float* out) {
                               uint64_t evaluations = 0;
                               std::vector<double> covered(size_t(width), 0.0);
                               std::vector<PixelPoint> points;
                               for (size_t i = 0; i < lines.size(); ++i) {
                                   const PixelBox& box = boxes[i];
                                   if (py < box.y0 || py >= box.y1)
                                       continue;
                                   for (int64_t px = std::max<int64_t>(0, box.x0); px < std::min(width, box.x1); ++px)
                                       covered[size_t(px)] += line_coverage(method, o.seed, rects[i], lines[i],
                                                                            tables[i], px, py, points, evaluations);
                               }
                               for (int64_t px = 0; px < width; ++px)
                                   out[3 * px] = out[3 * px + 1] = out[3 * px + 2] =
                                       float(std::max(0.0, 1.0 - covered[size_t(px)]));
                               return evaluations;
                           },
                           {});
    };
    StripResult result;
    result.scene = "lines";
    result.texture = "";
    result.reference = "area";
    result.cost_unit = "samples";
    result.part_names = {"0.5px", "1px", "2px"};
    std::vector<std::function<StripBand()>> makers;
    for (const LinesMethod& m : methods)
        makers.push_back([&band, &m] { return band(m); });
    result.bands = detail::timed_bands(makers, o.timing);
    result.reference_band = band({"area", LineMethod::Area, {}});
    result.measured_rows = rows;
    detail::PixelParts parts(size_t(width * rows));
    for (int64_t y = 0; y < rows; ++y)
        std::fill_n(parts.begin() + y * width, width, static_cast<signed char>(std::min<int64_t>(2, y * 3 / rows)));
    detail::measure_bands(result, parts);
    return result;
}

}  // namespace

StripResult render_strip(const StripOptions& options, const ColorConfig& colors)
{
    StripOptions o = options;
    if (o.methods.empty() && !o.convergence)
        o.methods = default_strip_methods(o.scene);
    if (o.convergence)
        for (const std::string& m : convergence_methods())
            if (std::find(o.methods.begin(), o.methods.end(), m) == o.methods.end())
                o.methods.push_back(m);
    StripResult result;
    if (o.scene == StripScene::Lines) {
        if (!o.texture.empty())
            throw UsageError("the lines scene takes no texture");
        if (o.camera.width < 1 || o.camera.rows < 1)
            throw UsageError("--size: the band needs at least one pixel");
        result = render_lines(o);
    } else {
        result = render_plane(o, colors);
    }
    result.convergence = convergence_series(result.bands);
    return result;
}

}  // namespace mip
