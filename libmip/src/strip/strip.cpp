// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/strip/strip.h"

#include "mip/core/choice.h"
#include "mip/core/timing.h"

#include "core/enum_table.h"
#include "mip/core/error.h"
#include "mip/strip/line_coverage.h"
#include "mip/core/parallel.h"
#include "mip/texture/pyramid.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <cmath>
#include <functional>

namespace mip {

static_assert(strip_scene_table.size() == 2, "one row per StripScene");
static_assert(line_method_table.size() == 6, "one row per LineMethod");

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
    if (scene == StripScene::Plane)
        for (const SampleMethodInfo& m : sample_method_table)
            names.emplace_back(m.name);
    else
        for (const LineMethodInfo& m : line_method_table)
            if (m.method != LineMethod::Area)
                names.emplace_back(m.name);
    return names;
}

std::string strip_method_names(StripScene scene, std::string_view separator)
{
    return scene == StripScene::Plane ? sample_method_names(separator) : detail::join_names(line_method_table, separator);
}

namespace {

using Clock = std::chrono::steady_clock;

// Renders one band row by row: row(py, out_row) returns the row's cost. Rows run
// in passes of strip_pass_rows; between passes `between` runs on one thread.
StripBand render_band(std::string name, int64_t width, int64_t rows, int threads,
                      const std::function<uint64_t(int64_t, float*)>& row, const std::function<void()>& between)
{
    StripBand band;
    band.name = std::move(name);
    band.pixels = Image(width, rows, 3);
    std::vector<uint64_t> cost(size_t(rows), 0);
    const auto start = Clock::now();
    for (int64_t first = 0; first < rows; first += strip_pass_rows) {
        const int64_t n = std::min<int64_t>(strip_pass_rows, rows - first);
        parallel_for(n, threads, [&](int64_t b, int64_t e) {
            for (int64_t i = b; i < e; ++i)
                cost[size_t(first + i)] = row(first + i, band.pixels.row(first + i));
        });
        if (between)
            between();
    }
    band.ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    uint64_t total = 0;
    for (uint64_t c : cost)
        total += c;
    band.cost_per_pixel = double(total) / double(width * rows);
    return band;
}

// Each maker renders its band; all of them are timed round-robin
// (mip/core/timing.h), and each band keeps its last rendering, which every run
// gives alike, with the median, fastest and slowest time of its runs.
std::vector<StripBand> timed_bands(const std::vector<std::function<StripBand()>>& makers, const TimingOptions& timing)
{
    std::vector<StripBand> bands(makers.size());
    std::vector<std::function<void()>> jobs;
    for (size_t i = 0; i < makers.size(); ++i)
        jobs.push_back([&, i] { bands[i] = makers[i](); });
    const std::vector<RunTimes> times = time_round_robin(jobs, timing);
    for (size_t i = 0; i < bands.size(); ++i) {
        bands[i].ms = times[i].median_ms;
        bands[i].ms_min = times[i].min_ms;
        bands[i].ms_max = times[i].max_ms;
        bands[i].runs = times[i].runs;
    }
    return bands;
}

// Errors of `band` against `ref` over rows [first, rows), split by part_of(row).
void measure(StripBand& band, const StripBand& ref, int64_t first, const std::function<int(int64_t)>& part_of)
{
    const Image& a = band.pixels;
    const Image& b = ref.pixels;
    double sum = 0, part_sum[3] = {};
    int64_t count = 0, part_count[3] = {};
    for (int64_t y = first; y < a.height(); ++y) {
        const float* p = a.row(y);
        const float* q = b.row(y);
        double row_sum = 0;
        for (int64_t i = 0; i < a.width() * 3; ++i) {
            const double d = double(p[i]) - double(q[i]);
            row_sum += d * d;
        }
        sum += row_sum;
        count += a.width() * 3;
        const int part = part_of(y);
        part_sum[part] += row_sum;
        part_count[part] += a.width() * 3;
    }
    band.rmse = count ? std::sqrt(sum / double(count)) : 0.0;
    band.psnr = psnr_of(band.rmse);
    for (int i = 0; i < 3; ++i)
        band.part_rmse[size_t(i)] = part_count[i] ? std::sqrt(part_sum[i] / double(part_count[i])) : 0.0;
}

void set_rgb(float* out, const float* v, int channels)
{
    if (channels >= 3) {
        out[0] = v[0];
        out[1] = v[1];
        out[2] = v[2];
    } else {
        out[0] = out[1] = out[2] = v[0];
    }
}

void set_sky(float* out)
{
    out[0] = strip_sky[0];
    out[1] = strip_sky[1];
    out[2] = strip_sky[2];
}

std::vector<const StripBand*> all_bands(const StripResult& r)
{
    std::vector<const StripBand*> out;
    for (const StripBand& b : r.bands)
        out.push_back(&b);
    out.push_back(&r.reference_band);
    return out;
}

// The plane over a texture source (MipLevels or TileCache).
template <class Source>
struct PlaneRender {
    const PlaneView& view;
    const Source& source;
    SamplerOptions sampler;

    uint64_t footprint_row(SampleMethod method, int64_t py, float* out) const
    {
        uint64_t fetches = 0;
        float v[16];
        for (int64_t px = 0; px < view.camera().width; ++px, out += 3) {
            Footprint fp;
            if (view.footprint(px, py, fp)) {
                sample(source, method, sampler, fp, v, &fetches);
                set_rgb(out, v, source.channels());
            } else {
                set_sky(out);
            }
        }
        return fetches;
    }

    // side x side samples per pixel, each projected exactly, bilinear in level 0.
    uint64_t supersample_row(int side, int64_t py, float* out) const
    {
        uint64_t fetches = 0;
        float v[16];
        const double w = 1.0 / (double(side) * side);
        for (int64_t px = 0; px < view.camera().width; ++px, out += 3) {
            double acc[3] = {};
            for (int b = 0; b < side; ++b)
                for (int a = 0; a < side; ++a) {
                    Footprint fp;
                    const double x = double(px) + (a + 0.5) / side, y = double(py) + (b + 0.5) / side;
                    float rgb[3];
                    if (view.texture_at(x, y, fp.s, fp.t)) {
                        sample(source, SampleMethod::Bilinear, sampler, fp, v, &fetches);
                        set_rgb(rgb, v, source.channels());
                    } else {
                        set_sky(rgb);
                    }
                    for (int c = 0; c < 3; ++c)
                        acc[c] += w * rgb[c];
                }
            for (int c = 0; c < 3; ++c)
                out[c] = float(acc[c]);
        }
        return fetches;
    }

    uint64_t row(SampleMethod method, int64_t py, float* out) const
    {
        const int n = info(method).supersamples;
        if (n > 0)
            return supersample_row(int(std::lround(std::sqrt(double(n)))), py, out);
        return footprint_row(method, py, out);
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

Image checkerboard_level0()
{
    Image img(checkerboard_size, checkerboard_size, 1);
    const int64_t check = checkerboard_size / checkerboard_checks;
    for (int64_t y = 0; y < img.height(); ++y)
        for (int64_t x = 0; x < img.width(); ++x)
            img.at(x, y, 0) = ((x / check + y / check) % 2 == 0) ? 1.0f : 0.0f;
    return img;
}

std::vector<SampleMethod> plane_methods(const std::vector<std::string>& names)
{
    std::vector<SampleMethod> out;
    for (const std::string& n : names) {
        const auto m = parse_sample_method(n);
        if (!m)
            throw UsageError("--methods: unknown method '" + n + "' for the plane scene (one of: " +
                             sample_method_names() + ")");
        out.push_back(*m);
    }
    return out;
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
    PyramidOptions pyramid;
    pyramid.filter = FilterKind::Box;
    pyramid.wrap_s = pyramid.wrap_t = WrapMode::Periodic;
    const std::vector<Image> levels = build_pyramid(checkerboard_level0(), pyramid);
    const MipLevels source(levels);
    const PlaneRender<MipLevels> render{view, source, {WrapMode::Periodic, WrapMode::Periodic, o.lod}};
    std::vector<std::function<StripBand()>> makers;
    for (SampleMethod m : plane_methods(o.methods))
        makers.push_back([&, m] {
            return render_band(std::string(info(m).name), cam.width, cam.rows, o.threads,
                               [&](int64_t py, float* out) { return render.row(m, py, out); }, {});
        });
    result.bands = timed_bands(makers, o.timing);
    std::atomic<uint64_t> capped{0};
    result.reference_band = render_band("exact", cam.width, cam.rows, o.threads,
                                        [&](int64_t py, float* out) { return checker_row(view, py, out, capped); },
                                        {});
    result.capped_pixels = capped.load();
}

// A texture file, against level 0 supersampled; each band's tiles counted.
void plane_over_texture(const StripOptions& o, const ColorConfig& colors, const PlaneView& view, int side,
                        StripResult& result)
{
    const PlaneCamera& cam = view.camera();
    result.texture = o.texture;
    result.reference = "ss" + std::to_string(o.reference_spp);
    // Each band reads through its own cold cache, every run; seen[i] is the
    // tiles band i read (the reference's last).
    const std::vector<SampleMethod> methods = plane_methods(o.methods);
    std::vector<std::vector<bool>> seen(methods.size() + 1);
    const auto cached_band = [&](const std::string& name, std::vector<bool>& read, auto&& row_of) {
        TileCache cache(o.texture, colors, o.cache_bytes);
        const SamplerOptions sampler{cache.wrap_s(), cache.wrap_t(), o.lod};
        const PlaneRender<TileCache> render{view, cache, sampler};
        StripBand band = render_band(name, cam.width, cam.rows, o.threads,
                                     [&](int64_t py, float* out) { return row_of(render, py, out); },
                                     [&] { cache.collect(); });
        band.tiles = cache.stats();
        read.clear();
        cache.mark_read(read);
        return band;
    };
    std::vector<std::function<StripBand()>> makers;
    for (size_t i = 0; i < methods.size(); ++i)
        makers.push_back([&, i, m = methods[i]] {
            return cached_band(std::string(info(m).name), seen[i],
                               [m](const auto& render, int64_t py, float* out) { return render.row(m, py, out); });
        });
    result.bands = timed_bands(makers, o.timing);
    result.reference_band = cached_band(result.reference, seen.back(),
                                        [side](const auto& render, int64_t py, float* out) {
                                            return render.supersample_row(side, py, out);
                                        });
    TileCacheStats total;
    std::vector<bool> any;
    for (const StripBand* band : all_bands(result)) {
        total.tiles_in_file = band->tiles->tiles_in_file;
        total.bytes_read += band->tiles->bytes_read;
        total.peak_resident_bytes = std::max(total.peak_resident_bytes, band->tiles->peak_resident_bytes);
        total.evictions += band->tiles->evictions;
    }
    for (const std::vector<bool>& read : seen) {
        any.resize(std::max(any.size(), read.size()));
        for (size_t k = 0; k < read.size(); ++k)
            any[k] = any[k] || read[k];
    }
    total.tiles_read = uint64_t(std::count(any.begin(), any.end(), true));
    result.tiles = total;
}

StripResult render_plane(const StripOptions& o, const ColorConfig& colors)
{
    const PlaneView view(o.camera);
    const PlaneCamera& cam = view.camera();
    StripResult result;
    result.scene = "plane";
    result.part_names = {"near", "middle", "far"};
    result.cost_unit = "texels";
    result.horizon = view.horizon();
    const int side = reference_side(o.reference_spp);
    plane_methods(o.methods);  // unknown names fail before any work
    if (o.texture.empty())
        plane_over_checkerboard(o, view, result);
    else
        plane_over_texture(o, colors, view, side, result);
    // Rows that see the plane: from the one the horizon cuts (or the first below
    // it) down; thirds by row, the first third nearest the horizon.
    const int64_t first = std::clamp<int64_t>(int64_t(std::floor(view.horizon())), 0, cam.rows - 1);
    const int64_t count = cam.rows - first;
    result.measured_rows = count;
    const auto part_of = [&](int64_t y) { return 2 - int((y - first) * 3 / count); };
    for (StripBand& band : result.bands)
        measure(band, result.reference_band, first, part_of);
    return result;
}

// Coverage of pixel (px, py) by one line, by method; adds the evaluations made.
double line_coverage(LineMethod method, const LineRect& rect, const LineSegment& line,
                     const GuptaSproullTable& table, int64_t px, int64_t py, uint64_t& evaluations)
{
    switch (method) {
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
    case LineMethod::Point:
    case LineMethod::SS4:
    case LineMethod::SS16:
    case LineMethod::SS64: {
        const LineMethodInfo& m = info(method);
        const int side = int(std::lround(std::sqrt(double(m.samples))));
        int inside = 0;
        for (int b = 0; b < side; ++b)
            for (int a = 0; a < side; ++a)
                inside += rect_contains(rect, double(px) + (a + 0.5) / side, double(py) + (b + 0.5) / side);
        evaluations += uint64_t(side * side);
        return double(inside) / double(side * side);
    }
    }
    MIP_UNREACHABLE("unhandled LineMethod");
}

StripResult render_lines(const StripOptions& o)
{
    const int64_t width = o.camera.width, rows = o.camera.rows;
    std::vector<LineMethod> methods;
    for (const std::string& n : o.methods) {
        const auto m = parse_line_method(n);
        if (!m)
            throw UsageError("--methods: unknown method '" + n + "' for the lines scene (one of: " +
                             strip_method_names(StripScene::Lines) + ")");
        methods.push_back(*m);
    }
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
    const auto band = [&](LineMethod method) {
        return render_band(std::string(info(method).name), width, rows, o.threads,
                           [&](int64_t py, float* out) {
                               uint64_t evaluations = 0;
                               std::vector<double> covered(size_t(width), 0.0);
                               for (size_t i = 0; i < lines.size(); ++i) {
                                   const PixelBox& box = boxes[i];
                                   if (py < box.y0 || py >= box.y1)
                                       continue;
                                   for (int64_t px = std::max<int64_t>(0, box.x0); px < std::min(width, box.x1); ++px)
                                       covered[size_t(px)] += line_coverage(method, rects[i], lines[i], tables[i], px,
                                                                            py, evaluations);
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
    for (LineMethod m : methods)
        makers.push_back([&band, m] { return band(m); });
    result.bands = timed_bands(makers, o.timing);
    result.reference_band = band(LineMethod::Area);
    result.measured_rows = rows;
    const auto part_of = [&](int64_t y) { return std::min(2, int(y * 3 / rows)); };
    for (StripBand& b : result.bands)
        measure(b, result.reference_band, 0, part_of);
    return result;
}

}  // namespace

StripResult render_strip(const StripOptions& options, const ColorConfig& colors)
{
    StripOptions o = options;
    if (o.methods.empty())
        o.methods = default_strip_methods(o.scene);
    if (o.scene == StripScene::Lines) {
        if (!o.texture.empty())
            throw UsageError("the lines scene takes no texture");
        if (o.camera.width < 1 || o.camera.rows < 1)
            throw UsageError("--size: the band needs at least one pixel");
        return render_lines(o);
    }
    return render_plane(o, colors);
}

}  // namespace mip
