// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Texture sampling over a MIP-mapped texture, the methods texstrip compares.
//
// Conventions: texture coordinates (s, t) span [0, 1) over the texture; texel
// (i, j) of a w x h level covers [i/w, (i+1)/w) x [j/h, (j+1)/h), its centre at
// ((i + 0.5)/w, (j + 0.5)/h). Derivatives are of (s, t) per screen pixel; the level
// of detail is computed from them in texels of level 0:
//   max:    lod = log2(max(|du/dx|, |dv/dx|, |du/dy|, |dv/dy|))
//   length: lod = log2(sqrt(du/dx^2 + dv/dx^2 + du/dy^2 + dv/dy^2))
// and clamped to [0, levels - 1]. Every method returns finite values for any
// footprint: zero derivatives give level 0, huge or non-finite ones the last
// level, non-finite coordinates the texel at (0, 0). Indices outside a level
// follow the texture's wrap modes (black reads zero). Coordinates are reduced
// in double before anything else: a periodic axis drops whole periods (a
// mirrored one, pairs of them) from the centre, exactly, and probes are placed
// from the reduced centre, so a footprint moved by whole periods gives the
// same value.
//
// Texels come from MipLevels (levels in memory) or a TileCache (a file's tiles),
// of at most sampler_max_channels channels (a TileCache refuses more),
// whose shared interface (levels(), width(l), height(l), channels(),
// texel(l, x, y)) is all the sampler uses.

#include "mip/core/image.h"
#include "mip/core/wrap.h"
#include "mip/strip/sample_pattern.h"

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace mip {

class TileCache;

inline constexpr int sampler_max_channels = 16;

enum class SampleMethod {
    Point,
    Bilinear,
    NearestMip,
    Trilinear,
    Aniso2,
    Aniso4,
    Aniso8,
    Aniso16,
    Ewa,
};

struct SampleMethodInfo {
    SampleMethod method;
    std::string_view name;
    int anisotropy;  // max probes for anisoN, 0 otherwise
    std::string_view description;
};

inline constexpr std::array<SampleMethodInfo, 9> sample_method_table{{
    {SampleMethod::Point, "point", 0, "nearest texel of level 0"},
    {SampleMethod::Bilinear, "bilinear", 0, "bilinear in level 0"},
    {SampleMethod::NearestMip, "nearest-mip", 0, "nearest texel of the nearest level"},
    {SampleMethod::Trilinear, "trilinear", 0, "bilinear in the two nearest levels, blended"},
    {SampleMethod::Aniso2, "aniso2", 2, "up to 2 trilinear probes along the major axis"},
    {SampleMethod::Aniso4, "aniso4", 4, "up to 4 trilinear probes along the major axis"},
    {SampleMethod::Aniso8, "aniso8", 8, "up to 8 trilinear probes along the major axis"},
    {SampleMethod::Aniso16, "aniso16", 16, "up to 16 trilinear probes along the major axis"},
    {SampleMethod::Ewa, "ewa", 0, "elliptical weighted average, Gaussian weights (Heckbert)"},
}};

const SampleMethodInfo& info(SampleMethod method);
std::optional<SampleMethod> parse_sample_method(std::string_view name);
std::string sample_method_names(std::string_view separator = ", ");

enum class LodFormula { Max, Length };

struct LodFormulaInfo {
    LodFormula formula;
    std::string_view name;
};

inline constexpr std::array<LodFormulaInfo, 2> lod_formula_table{{
    {LodFormula::Max, "max"},
    {LodFormula::Length, "length"},
}};

std::optional<LodFormula> parse_lod_formula(std::string_view name);

// Where a screen pixel looks: its centre in (s, t) and the derivatives.
struct Footprint {
    double s = 0, t = 0;
    double dsdx = 0, dtdx = 0, dsdy = 0, dtdy = 0;
};

// Unclamped level of detail for derivatives given in level-0 texels.
double level_of_detail(LodFormula formula, double dudx, double dvdx, double dudy, double dvdy);

// The most eccentric EWA ellipse used; longer ones are widened along the minor
// axis (and sampled from a coarser level), as in pbrt.
inline constexpr double ewa_max_eccentricity = 16.0;

struct SamplerOptions {
    WrapMode wrap_s = WrapMode::Periodic;
    WrapMode wrap_t = WrapMode::Periodic;
    LodFormula lod = LodFormula::Max;
};

// An in-memory MIP-mapped texture: levels[0] is the finest.
class MipLevels {
public:
    explicit MipLevels(std::span<const Image> levels);
    int levels() const { return int(m_levels.size()); }
    int64_t width(int l) const { return m_levels[size_t(l)].width(); }
    int64_t height(int l) const { return m_levels[size_t(l)].height(); }
    int channels() const { return m_levels[0].channels(); }
    const float* texel(int l, int64_t x, int64_t y) const { return m_levels[size_t(l)].view().pixel(x, y); }

private:
    std::span<const Image> m_levels;
};

// Samples `source` for one footprint into out[0..channels). Adds the texels
// read to *fetches when given.
void sample(const MipLevels& source, SampleMethod method, const SamplerOptions& options, const Footprint& footprint,
            float* out, uint64_t* fetches = nullptr);
// The same over a file's tiles, read as lookups touch them (mip/tile_cache.h).
void sample(const TileCache& source, SampleMethod method, const SamplerOptions& options, const Footprint& footprint,
            float* out, uint64_t* fetches = nullptr);

// Supersampling: the mean of bilinear level-0 lookups at `points` of the
// pixel (mip/strip/sample_pattern.h), each point (x, y) mapped through the
// footprint's parallelogram to (s + (x - 1/2) dsdx + (y - 1/2) dsdy, t +
// (x - 1/2) dtdx + (y - 1/2) dtdy). Non-finite derivatives read 0.
void sample_points(const MipLevels& source, std::span<const PixelPoint> points, const SamplerOptions& options,
                   const Footprint& footprint, float* out, uint64_t* fetches = nullptr);
void sample_points(const TileCache& source, std::span<const PixelPoint> points, const SamplerOptions& options,
                   const Footprint& footprint, float* out, uint64_t* fetches = nullptr);

}  // namespace mip
