// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/strip/strip_report.h"
#include "strip/format_number.h"

#include "io/error_text.h"
#include "mip/core/error.h"
#include "mip/strip/footprints.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numeric>

namespace mip {

namespace {

// A font OIIO can render with: DejaVu Sans (fonts-dejavu-core) where it is,
// else OIIO's own search.
std::string label_font()
{
    for (const char* path : {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
                             "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
                             "/usr/share/fonts/truetype/freefont/FreeSans.ttf"}) {
        std::error_code ec;
        if (std::filesystem::is_regular_file(path, ec))
            return path;
    }
    return {};
}

void copy_band(const Image& band, Image& out, int64_t x0, int64_t y0)
{
    for (int64_t y = 0; y < band.height(); ++y)
        std::copy_n(band.row(y), band.width() * 3, out.row(y0 + y) + x0 * 3);
}

// |a - b| averaged over RGB, through a black-red-yellow-white ramp.
void copy_error_band(const Image& a, const Image& b, Image& out, int64_t x0, int64_t y0)
{
    for (int64_t y = 0; y < a.height(); ++y) {
        const float* p = a.row(y);
        const float* q = b.row(y);
        float* o = out.row(y0 + y) + x0 * 3;
        for (int64_t x = 0; x < a.width(); ++x, p += 3, q += 3, o += 3) {
            const double e = (std::abs(double(p[0]) - q[0]) + std::abs(double(p[1]) - q[1]) +
                              std::abs(double(p[2]) - q[2])) / 3;
            const double t = std::clamp(e / strip_error_scale, 0.0, 1.0);
            for (int c = 0; c < 3; ++c)
                o[c] = float(std::clamp(3 * t - c, 0.0, 1.0));
        }
    }
}

struct Label {
    int64_t top;
    std::string line1, line2;
};

void draw_labels(Image& image, const std::vector<Label>& labels, int64_t band_rows)
{
    OIIO::ImageSpec spec(int(image.width()), int(image.height()), 3, OIIO::TypeDesc::FLOAT);
    OIIO::ImageBuf buf(spec, image.data());
    const std::string font = label_font();
    const int size = int(std::clamp<int64_t>(band_rows / 5, 9, 16));
    const float white[3] = {1.0f, 1.0f, 1.0f};
    const float grey[3] = {0.6f, 0.6f, 0.6f};
    if (band_rows < size + 4)
        return;  // no room for a line of text: the margin stays blank
    for (const Label& l : labels) {
        const OIIO::ROI roi(0, int(strip_label_width), int(l.top), int(l.top + band_rows));
        const int y1 = int(l.top) + size + 3;
        if (!OIIO::ImageBufAlgo::render_text(buf, 6, y1, l.line1, size, font, white,
                                             OIIO::ImageBufAlgo::TextAlignX::Left,
                                             OIIO::ImageBufAlgo::TextAlignY::Baseline, 0, roi))
            throw Error("cannot draw the labels (" + detail::first_line(buf.geterror()) +
                        "); install a font such as fonts-dejavu-core, or use --no-labels");
        if (!l.line2.empty() && y1 + size + 2 <= l.top + band_rows)
            OIIO::ImageBufAlgo::render_text(buf, 6, y1 + size + 3, l.line2, size * 4 / 5, font, grey,
                                            OIIO::ImageBufAlgo::TextAlignX::Left,
                                            OIIO::ImageBufAlgo::TextAlignY::Baseline, 0, roi);
    }
}

// No times in the image: they vary from run to run, the pixels must not.
std::string error_text(const StripBand& b)
{
    if (b.openimageio)
        return "rmse " + detail::format_number("%.3g", b.rmse) + ", OpenImageIO";
    return "rmse " + detail::format_number("%.3g", b.rmse) + ", " + detail::format_number("%.3g", b.cost_per_pixel) + " per px";
}

}  // namespace

Image compose_strip(const StripResult& r, const StripImageOptions& o)
{
    const int64_t w = r.reference_band.pixels.width(), h = r.reference_band.pixels.height();
    const int64_t margin = o.labels ? strip_label_width : 0;
    const int64_t count = int64_t(r.bands.size()) * (o.error_bands ? 2 : 1) + 1;
    Image out(margin + w, count * h, 3);
    for (int64_t y = 0; y < out.height(); ++y)
        std::fill_n(out.row(y), margin * 3, 0.015f);
    std::vector<Label> labels;
    int64_t top = 0;
    for (const StripBand& b : r.bands) {
        copy_band(b.pixels, out, margin, top);
        labels.push_back({top, b.name, error_text(b)});
        top += h;
        if (o.error_bands) {
            copy_error_band(b.pixels, r.reference_band.pixels, out, margin, top);
            labels.push_back({top, "|" + b.name + " - ref|", "black 0, white " + detail::format_number("%g", strip_error_scale)});
            top += h;
        }
    }
    copy_band(r.reference_band.pixels, out, margin, top);
    labels.push_back({top, "reference: " + r.reference, detail::format_number("%.3g per px", r.reference_band.cost_per_pixel)});
    if (o.labels)
        draw_labels(out, labels, h);
    return out;
}

StripChoice strip_choice(const StripResult& r, const ErrorTarget& target)
{
    StripChoice out;
    if (r.measured_pixels > 0 && double(r.capped_pixels) > choice_capped_share * double(r.measured_pixels)) {
        out.declined = true;
        return out;
    }
    const auto choose = [&](const auto& error_of) {
        std::vector<Candidate> c;
        for (const StripBand& b : r.bands)
            c.push_back({b.ms, error_of(b), b.cost_per_pixel});
        return cheapest_meeting(c, target);
    };
    out.whole = choose([](const StripBand& b) { return b.rmse; });
    for (size_t i = 0; i < 3; ++i)
        out.parts[i] = choose([i](const StripBand& b) { return b.part_rmse[i]; });
    return out;
}

namespace {

// "0-3", "0, 2-4": the levels with a touched tile; "-" for none.
std::string levels_text(const std::vector<LevelTiles>& levels)
{
    std::string t;
    for (size_t i = 0; i < levels.size(); ++i) {
        if (!levels[i].touched)
            continue;
        size_t j = i;
        while (j + 1 < levels.size() && levels[j + 1].touched)
            ++j;
        t += (t.empty() ? "" : ",") + std::to_string(i) + (j > i ? "-" + std::to_string(j) : "");
        i = j;
    }
    return t.empty() ? "-" : t;
}

// What the view needs of the file: each level's share of tiles touched by some
// band, and the bytes those tiles take as stored against the whole file's.
std::string needs_line(const StripResult& r)
{
    std::string t = "needs:";
    for (const LevelTiles& l : r.level_tiles)
        if (l.touched)
            t += " level " + std::to_string(l.level) + " " + std::to_string(l.touched) + "/" +
                 std::to_string(l.tiles) + " tiles (" +
                 detail::format_number("%.1f%%", 100.0 * double(l.touched) / double(std::max<uint64_t>(1, l.tiles))) + "),";
    t += " " + detail::format_number("%.2f MB", double(r.resident_bytes) / 1e6) + " of the file's " +
         detail::format_number("%.2f MB", double(r.file_tile_bytes) / 1e6) + " of tiles as stored (" +
         detail::format_number("%.1f%%", 100.0 * double(r.resident_bytes) / double(std::max<uint64_t>(1, r.file_tile_bytes))) + ")";
    return t + "\n";
}

Json level_tiles_json(const std::vector<LevelTiles>& levels)
{
    Json out = Json::array();
    for (const LevelTiles& l : levels) {
        Json j = Json::object();
        j["level"] = l.level;
        j["width"] = l.width;
        j["height"] = l.height;
        j["tiles"] = l.tiles;
        j["tiles_touched"] = l.touched;
        j["share"] = l.tiles ? double(l.touched) / double(l.tiles) : 0.0;
        out.push_back(std::move(j));
    }
    return out;
}

std::string choice_line(const StripResult& r, const ErrorTarget& target)
{
    const StripChoice c = strip_choice(r, target);
    if (c.declined)
        return "choice (" + target.text() + "): none named: the reference was capped for " +
               detail::format_number("%.1f%%", 100.0 * double(r.capped_pixels) / double(r.measured_pixels)) +
               " of the pixels (raise --reference-spp)\n";
    const auto name = [&](const std::optional<size_t>& i) { return i ? r.bands[*i].name : std::string("none"); };
    std::string t = "choice (" + target.text() + "): " + name(c.whole);
    if (c.whole) {
        const StripBand& b = r.bands[*c.whole];
        t += detail::format_number(", rmse %.3e", b.rmse) + detail::format_number(", psnr %.2f dB", b.psnr) + detail::format_number(", %.2f ms", b.ms);
    }
    t += ";";
    for (size_t i = 0; i < 3; ++i)
        t += " " + r.part_names[i] + ": " + name(c.parts[i]) + (i < 2 ? "," : "");
    return t + "\n";
}

Json choice_json(const StripBand& b, double rmse)
{
    Json c = Json::object();
    c["name"] = b.name;
    c["rmse"] = rmse;
    c["psnr"] = rmse > 0 ? Json(psnr_of(rmse)) : Json();
    c["ms"] = b.ms;
    return c;
}

// {name (null when none meets the target), rmse, psnr, ms, target, regions}.
Json choice_report(const StripResult& r, const ErrorTarget& target)
{
    const StripChoice c = strip_choice(r, target);
    Json choice = c.whole ? choice_json(r.bands[*c.whole], r.bands[*c.whole].rmse) : Json::object();
    if (!c.whole)
        choice["name"] = Json();
    choice["target"] = target.text();
    if (c.declined)
        choice["declined"] = "the reference was capped for more than " +
                             detail::format_number("%g%%", 100 * choice_capped_share) + " of the pixels";
    Json regions = Json::object();
    for (size_t i = 0; i < 3; ++i)
        regions[r.part_names[i]] =
            c.parts[i] ? choice_json(r.bands[*c.parts[i]], r.bands[*c.parts[i]].part_rmse[i]) : Json();
    choice["regions"] = std::move(regions);
    return choice;
}

std::string slope_text(const std::optional<double>& slope)
{
    return slope ? detail::format_number("%.3f", *slope) : std::string("-");
}

// Each pattern's error at each count, and the fitted slopes.
std::string convergence_lines(const StripResult& r)
{
    if (r.convergence.empty())
        return {};
    std::string t = "convergence: rmse at N samples per pixel (median ms); slopes of log rmse against log N and "
                    "against log ms\n";
    for (const ConvergenceSeries& c : r.convergence) {
        t += "  " + c.pattern + ":";
        for (const ConvergencePoint& p : c.points)
            t += " " + std::to_string(p.samples) + " " + detail::format_number("%.3e", p.rmse) + " (" +
                 detail::format_number("%.2f", p.ms) + " ms),";
        t += " slope " + slope_text(c.slope) + " (N), " + slope_text(c.time_slope) + " (ms)\n";
    }
    return t;
}

}  // namespace

std::string strip_table(const StripResult& r, const ErrorTarget& target)
{
    std::string t;
    const int64_t w = r.reference_band.pixels.width(), h = r.reference_band.pixels.height();
    const std::string texture = r.texture == "checkerboard"
                                    ? "procedural checkerboard (" + std::to_string(checkerboard_size) + "x" +
                                          std::to_string(checkerboard_size) + " texels, " +
                                          std::to_string(checkerboard_checks) + "x" +
                                          std::to_string(checkerboard_checks) + " checks)"
                                    : r.texture;
    const std::string size = std::to_string(w) + "x" + std::to_string(h);
    if (r.scene == "plane")
        t += "texstrip: plane, " + texture + ", " + size + ", horizon at y = " + detail::format_number("%.2f", r.horizon);
    else if (r.scene == "footprints")
        t += "texstrip: footprints " + r.footprints + ", " + texture + ", " + size;
    else
        t += "texstrip: lines, " + size;
    t += ", reference " + r.reference + "; rmse in linear light over " +
         (r.scene == "footprints" ? std::to_string(r.measured_pixels) + " pixels"
                                  : std::to_string(r.measured_rows) + " rows") +
         "\n";
    char line[256];
    const std::string cost = r.cost_unit + "/px";
    const auto tiles = [](const StripBand& b) {
        return b.tiles ? std::to_string(b.tiles->tiles_read) + " " + levels_text(b.level_tiles) : std::string();
    };
    // The method column fits the longest name (14 for mipkit's own).
    int name_width = 14;
    for (const StripBand& b : r.bands)
        name_width = std::max(name_width, int(b.name.size()));
    std::snprintf(line, sizeof line, "%-*s %10s %8s %10s %10s %10s %10s %17s %5s %11s %s\n", name_width, "method", "rmse",
                  "psnr_db", r.part_names[0].c_str(), r.part_names[1].c_str(), r.part_names[2].c_str(), "ms",
                  "ms_min-ms_max", "runs", cost.c_str(), r.tiles ? "tiles levels" : "");
    t += line;
    for (const StripBand& b : r.bands) {
        const std::string spread = detail::format_number("%.2f", b.ms_min) + "-" + detail::format_number("%.2f", b.ms_max);
        const std::string per_pixel = std::isfinite(b.cost_per_pixel) ? detail::format_number("%.2f", b.cost_per_pixel) : "-";
        std::snprintf(line, sizeof line, "%-*s %10.3e %8.2f %10.3e %10.3e %10.3e %10.2f %17s %5d %11s %s\n",
                      name_width, b.name.c_str(), b.rmse, b.psnr, b.part_rmse[0], b.part_rmse[1], b.part_rmse[2], b.ms,
                      spread.c_str(), b.runs, per_pixel.c_str(), tiles(b).c_str());
        t += line;
    }
    std::snprintf(line, sizeof line, "%-*s %10s %8s %10s %10s %10s %10.2f %17s %5d %11.2f %s\n", name_width,
                  ("(" + r.reference + ")").c_str(), "-", "-", "-", "-", "-", r.reference_band.ms, "-", 1,
                  r.reference_band.cost_per_pixel, tiles(r.reference_band).c_str());
    t += line;
    if (r.tiles) {
        const TileCacheStats& s = *r.tiles;
        std::snprintf(line, sizeof line,
                      "tiles: %llu of the file's %llu read by some band (%.1f%%); %llu bytes read over the run "
                      "(each band from a cold cache); at most %.1f MB decoded at once\n",
                      (unsigned long long)s.tiles_read, (unsigned long long)s.tiles_in_file,
                      s.tiles_in_file ? 100.0 * double(s.tiles_read) / double(s.tiles_in_file) : 0.0,
                      (unsigned long long)s.bytes_read, double(s.peak_resident_bytes) / 1e6);
        t += line;
        t += needs_line(r);
    }
    if (r.capped_pixels && r.reference == "exact")
        t += "note: " + std::to_string(r.capped_pixels) +
             " pixel footprints needed more than 2^22 runs and 65536 series terms; their far part was taken at the checkerboard's mean\n";
    else if (r.capped_pixels)
        t += "note: " + std::to_string(r.capped_pixels) +
             " footprints needed more than --reference-spp samples at " +
             detail::format_number("%g", footprint_reference_density) + " per texel; their reference was sampled more sparsely\n";
    t += convergence_lines(r);
    if (std::any_of(r.bands.begin(), r.bands.end(), [](const StripBand& b) { return b.openimageio; }))
        t += "oiio-*: OpenImageIO's TextureSystem; its tiles are the tiles it created and its bytes the pixel data "
             "it read, uncompressed (its own counts), and it counts no texels\n";
    if (target.active())
        t += choice_line(r, target);
    return t;
}

namespace {

// One entry of the report's "methods".
Json method_json(const StripResult& r, const StripBand& b)
{
    Json m = Json::object();
    m["name"] = b.name;
    m["rmse"] = b.rmse;
    m["psnr"] = std::isfinite(b.psnr) ? Json(b.psnr) : Json();
    Json parts = Json::object();
    for (size_t i = 0; i < 3; ++i)
        parts[r.part_names[i]] = b.part_rmse[i];
    m["rmse_thirds"] = std::move(parts);
    m["ms"] = b.ms;
    m["ms_min"] = b.ms_min;
    m["ms_max"] = b.ms_max;
    m["runs"] = b.runs;
    m[r.cost_unit + "_per_pixel"] = std::isfinite(b.cost_per_pixel) ? Json(b.cost_per_pixel) : Json();
    m["engine"] = b.openimageio ? "OpenImageIO TextureSystem" : "mipkit";
    if (b.tiles) {
        m["tiles_read"] = b.tiles->tiles_read;
        m["bytes_read"] = b.tiles->bytes_read;
        Json levels = Json::array(), touched = Json::array();
        for (const LevelTiles& l : b.level_tiles) {
            if (l.touched)
                levels.push_back(l.level);
            touched.push_back(l.touched);
        }
        m["levels_read"] = std::move(levels);
        m["tiles_by_level"] = std::move(touched);
        m["resident_bytes"] = b.resident_bytes;
    }
    return m;
}

Json convergence_json(const StripResult& r)
{
    Json out = Json::array();
    for (const ConvergenceSeries& c : r.convergence) {
        Json series = Json::object();
        series["pattern"] = c.pattern;
        Json points = Json::array();
        for (const ConvergencePoint& p : c.points) {
            Json point = Json::object();
            point["samples"] = p.samples;
            point["method"] = p.method;
            point["rmse"] = p.rmse;
            point["ms"] = p.ms;
            points.push_back(std::move(point));
        }
        series["points"] = std::move(points);
        series["slope"] = c.slope ? Json(*c.slope) : Json();
        series["time_slope"] = c.time_slope ? Json(*c.time_slope) : Json();
        out.push_back(std::move(series));
    }
    return out;
}

// The report's "tile_cache", which mipmem --touched reads.
Json tile_cache_json(const StripResult& r, const StripOptions& o)
{
    const TileCacheStats& s = *r.tiles;
    Json cache = Json::object();
    cache["file"] = r.texture;
    cache["tiles_read"] = s.tiles_read;
    cache["tiles_in_file"] = s.tiles_in_file;
    cache["bytes_read"] = s.bytes_read;
    cache["peak_resident_bytes"] = s.peak_resident_bytes;
    cache["evictions"] = s.evictions;
    cache["max_bytes"] = o.cache_bytes;
    cache["levels"] = level_tiles_json(r.level_tiles);
    cache["resident_bytes"] = r.resident_bytes;
    cache["file_tile_bytes"] = r.file_tile_bytes;
    return cache;
}

}  // namespace

Json strip_json(const StripResult& r, const StripOptions& o, const ErrorTarget& target)
{
    Json out = Json::object();
    out["scene"] = r.scene;
    out["texture"] = r.texture.empty() ? Json() : Json(r.texture);
    out["reference"] = r.reference;
    Json size = Json::array();
    size.push_back(r.reference_band.pixels.width());
    size.push_back(r.reference_band.pixels.height());
    out["size"] = std::move(size);
    if (r.scene == "plane") {
        Json cam = Json::object();
        cam["height"] = o.camera.height;
        cam["pitch"] = o.camera.pitch_deg;
        cam["fov"] = o.camera.fov_deg;
        cam["repeat"] = o.camera.repeat;
        out["camera"] = std::move(cam);
        out["horizon"] = r.horizon;
        out["lod"] = o.lod == LodFormula::Max ? "max" : "length";
    }
    if (r.scene == "footprints") {
        out["footprints"] = r.footprints;
        out["lod"] = o.lod == LodFormula::Max ? "max" : "length";
    }
    out["measured_rows"] = r.measured_rows;
    out["measured_pixels"] = r.measured_pixels;
    Json methods = Json::array();
    for (const StripBand& b : r.bands)
        methods.push_back(method_json(r, b));
    out["methods"] = std::move(methods);
    Json pareto = Json::array();
    for (size_t i : pareto_front(r))
        pareto.push_back(r.bands[i].name);
    out["pareto"] = std::move(pareto);
    out["reference_ms"] = r.reference_band.ms;
    if (r.reference_band.tiles)
        out["reference_tiles_read"] = r.reference_band.tiles->tiles_read;
    if (r.tiles) {
        const TileCacheStats& s = *r.tiles;
        out["tiles_read"] = s.tiles_read;
        out["tiles_total"] = s.tiles_in_file;
        out["bytes_read"] = s.bytes_read;
        out["tile_cache"] = tile_cache_json(r, o);
    } else {
        out["tiles_read"] = Json();
        out["tiles_total"] = Json();
        out["bytes_read"] = Json();
    }
    if (r.reference == "exact" || r.reference == "footprint")
        out["reference_capped_pixels"] = r.capped_pixels;
    out["convergence"] = convergence_json(r);
    if (o.seed != default_pattern_seed || !r.convergence.empty())
        out["seed"] = o.seed;
    if (target.active())
        out["choice"] = choice_report(r, target);
    out["warnings"] = r.warnings;
    return out;
}

}  // namespace mip
