// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "strip/strip_bands.h"

#include "mip/core/choice.h"
#include "mip/core/error.h"
#include "mip/core/names.h"
#include "mip/core/parallel.h"
#include "mip/core/timing.h"
#include "mip/texture/pyramid.h"

#include <algorithm>
#include <chrono>
#include <cctype>
#include <cmath>
#include <optional>

namespace mip::detail {

StripBand render_band(std::string name, int64_t width, int64_t rows, int threads,
                      const std::function<uint64_t(int64_t, float*)>& row, const std::function<void()>& between)
{
    using Clock = std::chrono::steady_clock;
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

namespace {

void measure(StripBand& band, const Image& ref, const PixelParts& parts)
{
    const Image& a = band.pixels;
    double sum = 0, part_sum[3] = {};
    int64_t count = 0, part_count[3] = {};
    for (int64_t y = 0; y < a.height(); ++y) {
        const float* p = a.row(y);
        const float* q = ref.row(y);
        for (int64_t x = 0; x < a.width(); ++x, p += 3, q += 3) {
            const int part = parts[size_t(y * a.width() + x)];
            if (part < 0)
                continue;
            double d2 = 0;
            for (int c = 0; c < 3; ++c) {
                const double d = double(p[c]) - double(q[c]);
                d2 += d * d;
            }
            sum += d2;
            count += 3;
            part_sum[part] += d2;
            part_count[part] += 3;
        }
    }
    band.rmse = count ? std::sqrt(sum / double(count)) : 0.0;
    band.psnr = psnr_of(band.rmse);
    for (int i = 0; i < 3; ++i)
        band.part_rmse[size_t(i)] = part_count[i] ? std::sqrt(part_sum[i] / double(part_count[i])) : 0.0;
}

}  // namespace

void measure_bands(StripResult& result, const PixelParts& parts)
{
    result.measured_pixels = int64_t(std::count_if(parts.begin(), parts.end(), [](signed char p) { return p >= 0; }));
    for (StripBand& band : result.bands)
        measure(band, result.reference_band.pixels, parts);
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

namespace {

// The name as typed, in lower case (names match case-insensitively).
std::string oiio_method_name(std::string_view typed)
{
    std::string name(typed);
    for (char& c : name)
        c = char(std::tolower(static_cast<unsigned char>(c)));
    return name;
}

}  // namespace

std::vector<PlaneMethod> plane_methods(const std::vector<std::string>& names)
{
    std::vector<PlaneMethod> out;
    for (const std::string& n : names) {
        if (const auto m = parse_sample_method(n))
            out.push_back({std::string(info(*m).name), *m});
        else if (const auto p = parse_pattern(n))
            out.push_back({p->name(), *p});
        else if (const auto o = parse_oiio_lookup(n))
            out.push_back({oiio_method_name(n), *o});
        else
            throw UsageError("--methods: unknown method '" + n + "' for the plane scene (one of: " +
                             strip_method_names(StripScene::Plane) + ")");
    }
    return out;
}

void check_oiio_methods(const std::vector<PlaneMethod>& methods, const StripOptions& o)
{
    if (!o.texture.empty())
        return;
    for (const PlaneMethod& m : methods)
        if (m.oiio())
            throw UsageError("--methods " + m.name +
                             ": OpenImageIO's methods read a texture file; give one (mkmip makes them)");
}

std::vector<Image> checkerboard_pyramid()
{
    Image img(checkerboard_size, checkerboard_size, 1);
    const int64_t check = checkerboard_size / checkerboard_checks;
    for (int64_t y = 0; y < img.height(); ++y)
        for (int64_t x = 0; x < img.width(); ++x)
            img.at(x, y, 0) = ((x / check + y / check) % 2 == 0) ? 1.0f : 0.0f;
    PyramidOptions pyramid;
    pyramid.filter = FilterKind::Box;
    pyramid.wrap_s = pyramid.wrap_t = WrapMode::Periodic;
    return build_pyramid(img, pyramid);
}

namespace {

// Flags of every tile any of `seen` marked.
std::vector<bool> any_of(const std::vector<std::vector<bool>>& seen)
{
    std::vector<bool> any;
    for (const std::vector<bool>& read : seen) {
        any.resize(std::max(any.size(), read.size()));
        for (size_t k = 0; k < read.size(); ++k)
            any[k] = any[k] || read[k];
    }
    return any;
}

uint64_t touched_bytes(const std::vector<LevelTiles>& levels, uint64_t tile_bytes)
{
    uint64_t tiles = 0;
    for (const LevelTiles& l : levels)
        tiles += l.touched;
    return tiles * tile_bytes;
}

// The plane reaches the horizon: its far texture coordinates grow without
// bound on both axes, past a clamp or black texture's [0,1] square, where
// every method shows the texture's edge and the table ranks methods by it.
void warn_of_edges(const StripOptions& o, const SamplerOptions& sampler, StripResult& result)
{
    const auto edged = [](WrapMode m) { return m == WrapMode::Clamp || m == WrapMode::Black; };
    if (!o.footprints.empty() || !(edged(sampler.wrap_s) || edged(sampler.wrap_t)))
        return;
    warn(o, result, o.texture + ": wrap " + std::string(to_string(sampler.wrap_s)) + "," +
                        std::string(to_string(sampler.wrap_t)) +
                        ": the plane runs far outside the texture's [0,1] square, where every method shows its "
                        "edge; --wrap periodic tiles it");
}

}  // namespace

void warn(const StripOptions& o, StripResult& result, std::string text)
{
    if (o.on_warning)
        o.on_warning(text);
    result.warnings.push_back(std::move(text));
}

void texture_bands(const StripOptions& o, const ColorConfig& colors, int64_t width, int64_t rows,
                   const std::vector<CachedBand>& methods, const CachedBand& reference, StripResult& result)
{
    result.texture = o.texture;
    // seen[i]: the tiles band i read (the reference's last).
    std::vector<std::vector<bool>> seen(methods.size() + 1);
    uint64_t tile_bytes = 0, file_tile_bytes = 0;
    // The file's headers, once, for OpenImageIO's bands: not timed.
    std::optional<TileCache> headers;
    StoredValues stored{&colors, {}, -1};
    SamplerOptions header_wraps;
    const auto oiio_band = [&](const CachedBand& b) {
        OiioTextures ts(o.texture, o.cache_bytes);
        StripBand band = render_band(b.name, width, rows, o.threads, [&](int64_t py, float* out) {
            return b.oiio(ts, header_wraps, stored, py, out);
        }, {});
        band.openimageio = true;
        band.cost_per_pixel = std::nan("");  // OpenImageIO counts no texels
        band.tiles = ts.stats(headers->stats().tiles_in_file, headers->stored_tile_bytes());
        band.resident_bytes = band.tiles->tiles_read * headers->stored_tile_bytes();
        return band;
    };
    for (const CachedBand& b : methods)
        if (b.oiio && !headers) {
            headers.emplace(o.texture, colors, o.cache_bytes);
            stored.space = headers->colorspace();
            stored.alpha_channel = headers->alpha_channel();
            header_wraps = {o.wrap.value_or(headers->wrap_s()), o.wrap.value_or(headers->wrap_t()), o.lod};
        }
    const auto cached_band = [&](const CachedBand& b, std::vector<bool>& read) {
        if (b.oiio)
            return oiio_band(b);
        TileCache cache(o.texture, colors, o.cache_bytes, o.max_memory);
        const SamplerOptions sampler{o.wrap.value_or(cache.wrap_s()), o.wrap.value_or(cache.wrap_t()), o.lod};
        if (&b == &reference)
            warn_of_edges(o, sampler, result);
        StripBand band = render_band(b.name, width, rows, o.threads,
                                     [&](int64_t py, float* out) { return b.row(cache, sampler, py, out); },
                                     [&] { cache.collect(); });
        band.tiles = cache.stats();
        read.clear();
        cache.mark_read(read);
        band.level_tiles = cache.tiles_by_level(read);
        tile_bytes = cache.stored_tile_bytes();
        file_tile_bytes = band.tiles->tiles_in_file * tile_bytes;
        band.resident_bytes = touched_bytes(band.level_tiles, tile_bytes);
        if (&b == &reference)
            result.level_tiles = cache.tiles_by_level(any_of(seen));
        return band;
    };
    std::vector<std::function<StripBand()>> makers;
    for (size_t i = 0; i < methods.size(); ++i)
        makers.push_back([&, i] { return cached_band(methods[i], seen[i]); });
    result.bands = timed_bands(makers, o.timing);
    result.reference_band = cached_band(reference, seen.back());
    TileCacheStats total;
    const auto add = [&](const StripBand& band) {
        if (band.openimageio)
            return;
        total.tiles_in_file = band.tiles->tiles_in_file;
        total.bytes_read += band.tiles->bytes_read;
        total.peak_resident_bytes = std::max(total.peak_resident_bytes, band.tiles->peak_resident_bytes);
        total.evictions += band.tiles->evictions;
    };
    for (const StripBand& band : result.bands)
        add(band);
    add(result.reference_band);
    const std::vector<bool> any = any_of(seen);
    total.tiles_read = uint64_t(std::count(any.begin(), any.end(), true));
    result.tiles = total;
    result.resident_bytes = touched_bytes(result.level_tiles, tile_bytes);
    result.file_tile_bytes = file_tile_bytes;
}

}  // namespace mip::detail
