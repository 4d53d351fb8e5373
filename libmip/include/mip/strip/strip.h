// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// texstrip's renders and measures: one band per method of a scene, a reference
// band, and each method's error against it and cost.
//
// Scenes:
//  - plane: the ground plane of mip/plane_view.h, textured with a file (read
//    through a TileCache) or, without one, with a procedural checkerboard:
//    checkerboard_size texels square, checkerboard_checks checks across, white
//    (1) and black (0), MIP-mapped with the box filter. The checkerboard's
//    reference is exact (mip/checker.h): the mean of the checkerboard over each
//    pixel's footprint in texture space. A file's reference is ssN (N =
//    reference_spp): the mean of a sqrt(N) x sqrt(N) grid of bilinear level-0
//    lookups through the exact projection of each sample. Above the horizon is
//    a constant sky; a pixel cut by the horizon mixes sky and plane by area,
//    the plane's part there being infinitely far (its mean, for the exact
//    reference). Errors are over the rows that see the plane, split into thirds
//    by row: far (nearest the horizon), middle, near.
//  - lines: mip/line_coverage.h's lines, black (0) on white (1); the reference
//    is exact area coverage. Errors are over the band, split by the three rows
//    of line widths.
// Texture methods are the lookups of mip/sampler.h, the supersampling patterns
// of mip/strip/sample_pattern.h (on the plane each point projected exactly; on
// a footprints file mapped through its derivatives, as sample_points does) and
// OpenImageIO's TextureSystem (mip/strip/oiio_lookup.h, a texture file only).
// Values are linear RGB. Bands are rendered in passes of strip_pass_rows rows.
// With a texture file every band has its own tile cache, started cold, so its
// time includes its own reads and its tile counts are its own; the cache is
// trimmed to its bound between passes. Pixels are computed
// independently, so every band is identical for any thread count.

#include "mip/color/color.h"
#include "mip/core/image.h"
#include "mip/core/timing.h"
#include "mip/strip/convergence.h"
#include "mip/strip/plane_view.h"
#include "mip/strip/sample_pattern.h"
#include "mip/strip/sampler.h"
#include "mip/strip/tile_cache.h"

#include <array>
#include <cstdint>
#include <optional>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace mip {

enum class StripScene { Plane, Lines };

struct StripSceneInfo {
    StripScene scene;
    std::string_view name;
    std::string_view description;
};

inline constexpr std::array<StripSceneInfo, 2> strip_scene_table{{
    {StripScene::Plane, "plane", "a textured ground plane receding to the horizon"},
    {StripScene::Lines, "lines", "thin dark lines at several angles and widths on white"},
}};

std::optional<StripScene> parse_strip_scene(std::string_view name);
std::string strip_scene_names(std::string_view separator = ", ");

// The lines scene's own methods; its supersampling patterns (ssN, jitterN,
// randomN) test N points of each pixel (mip/strip/sample_pattern.h).
enum class LineMethod { Area, Point, GuptaSproull };

struct LineMethodInfo {
    LineMethod method;
    std::string_view name;
    std::string_view description;
};

inline constexpr std::array<LineMethodInfo, 3> line_method_table{{
    {LineMethod::Area, "area", "exact area coverage (the reference)"},
    {LineMethod::Point, "point", "the pixel centre, inside or not (ss1)"},
    {LineMethod::GuptaSproull, "gupta-sproull", "coverage looked up by distance to the centre line"},
}};

std::optional<LineMethod> parse_line_method(std::string_view name);
const LineMethodInfo& info(LineMethod method);

// The scene's methods without --methods: the plane's lookups in table order
// and ss4, ss16, ss64; the lines' point, ss4, ss16, ss64, gupta-sproull.
std::vector<std::string> default_strip_methods(StripScene scene);
// What --convergence renders: each pattern at each of convergence_counts.
std::vector<std::string> convergence_methods();
// Every name --methods accepts for the scene.
std::string strip_method_names(StripScene scene, std::string_view separator = ", ");

inline constexpr int64_t checkerboard_size = 256;
inline constexpr int checkerboard_checks = 8;
inline constexpr int strip_pass_rows = 16;
inline constexpr float strip_sky[3] = {0.35f, 0.55f, 0.85f};

struct StripOptions {
    StripScene scene = StripScene::Plane;
    std::string texture;   // plane: a texture file; empty for the checkerboard
    std::string footprints;  // plane: a footprints file (mip/strip/footprints.h) instead of the camera
    // The cap at float of the footprints file (0: none) and of a DDS or KTX2
    // texture's level 0 (0: the default, memory_cap()), bytes.
    int64_t max_memory = 0;
    PlaneCamera camera;    // camera.width x camera.rows is the band size (both scenes)
    LodFormula lod = LodFormula::Max;
    // A texture file: the wrap mode of both axes instead of the file's "wrapmodes".
    std::optional<WrapMode> wrap;
    int reference_spp = 1024;        // a square number
    // The plane over a texture file: when false (texstrip without
    // --reference-spp), a reference of reference_spp that would take longer
    // than the time budget (or 1 s) is made smaller to fit, down to 4 times
    // the largest ssN measured (StripResult::warnings says so); when true, it
    // is kept, and a warning says how long it will take.
    bool reference_spp_fixed = true;
    // Called with each warning as it is known, before the work it is about
    // (they are also in StripResult::warnings).
    std::function<void(const std::string&)> on_warning;
    std::vector<std::string> methods;  // empty: default_strip_methods (or, with convergence, none)
    // Add convergence_methods() to the methods; StripResult::convergence
    // says how each pattern's error falls with its samples.
    bool convergence = false;
    uint64_t seed = default_pattern_seed;  // jitterN and randomN
    int threads = 0;
    uint64_t cache_bytes = uint64_t(256) << 20;
    TimingOptions timing;  // the methods' bands, round-robin (the reference: one run)
};

struct StripBand {
    std::string name;
    Image pixels;  // width x rows, RGB, linear
    double ms = 0;  // median of the timed runs (the reference: its one run)
    double ms_min = 0;
    double ms_max = 0;
    int runs = 0;   // timed runs, after one untimed run
    double rmse = 0;
    double psnr = 0;  // dB against a peak of 1; infinite when rmse is 0
    std::array<double, 3> part_rmse{};
    // Texel fetches (plane) or coverage evaluations (lines) per pixel; NaN for
    // OpenImageIO's methods, which count none.
    double cost_per_pixel = 0;
    bool openimageio = false;  // a lookup through OpenImageIO's TextureSystem
    std::optional<TileCacheStats> tiles;  // a texture file: this band's own cache, started cold
    std::vector<LevelTiles> level_tiles;  // a texture file: the tiles it touched, level by level
    uint64_t resident_bytes = 0;          // those tiles as the file stores them: what a renderer holds
};

struct StripResult {
    std::string scene;
    std::string texture;    // the file, or "checkerboard"
    std::string reference;  // "exact", "ssN" or "area"
    std::array<std::string, 3> part_names;
    std::string cost_unit;  // "texels" or "samples"
    std::vector<StripBand> bands;
    StripBand reference_band;
    // A texture file: tiles_read counts the distinct tiles any band read,
    // bytes_read all bytes read over the run, peak_resident_bytes the largest
    // band's, tiles_in_file the file's.
    std::optional<TileCacheStats> tiles;
    std::vector<LevelTiles> level_tiles;  // a texture file: tiles any band touched, level by level
    uint64_t resident_bytes = 0;          // those tiles as stored
    uint64_t file_tile_bytes = 0;         // every tile of the file as stored
    std::string footprints;               // the footprints file, for that scene
    double horizon = -1;                  // plane: screen y of the horizon
    int64_t measured_rows = 0;
    int64_t measured_pixels = 0;
    // Pixels whose reference was cut short: the exact reference's footprints
    // deeper than the depth cap, or footprints needing more than reference_spp.
    uint64_t capped_pixels = 0;
    // Each supersampling pattern measured at two counts or more, how its
    // error falls with samples (mip/strip/convergence.h).
    std::vector<ConvergenceSeries> convergence;
    // What a reader of the table should know before trusting it, one line each
    // (a plane that leaves a clamp or black texture's [0,1] square).
    std::vector<std::string> warnings;
};

// Throws mip::UsageError for unknown methods or a bad camera, mip::Error for an
// unreadable texture.
StripResult render_strip(const StripOptions& options, const ColorConfig& colors);

}  // namespace mip
