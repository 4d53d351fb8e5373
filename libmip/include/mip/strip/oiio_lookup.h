// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// OpenImageIO's TextureSystem as texstrip methods: the lookups OSL and many
// renderers make, measured beside mipkit's own on the same footprints.
//
// A method is oiio-MIP-INTERP: MIP one of TextureOpt's MIP modes (default,
// nomip, onelevel, trilinear, aniso; anisoN sets TextureOpt::anisotropic to N,
// plain aniso leaves OIIO's 32), INTERP one of its interpolation modes
// (closest, bilinear, bicubic, smartbicubic). Short names for the common ones
// are in oiio_method_table.
//
// Each pixel is one TextureSystem::texture() call through a TextureHandle, with
// the pixel's (s, t) and derivatives (dsdx, dtdx, dsdy, dtdy) as floats,
// unreduced: what a renderer passes. TextureOpt is its default but for
// mipmode, interpmode, anisotropic and swrap/twrap (the wraps mipkit's
// methods use: the file's, or --wrap). Non-finite coordinates are passed as
// 0 and derivatives beyond +-1e6 (or non-finite) as +-1e6, where every mode
// reads the last level. The TextureSystem is unshared (its own ImageCache,
// started cold), with max_memory_MB set to the cache bound; nothing else is
// set. Its results are the file's stored values, which texstrip decodes to
// linear light with the file's colour space after the lookup (OIIO filters
// the stored, possibly sRGB-encoded, values).

#include "mip/color/color.h"
#include "mip/core/image.h"
#include "mip/core/wrap.h"
#include "mip/strip/sampler.h"
#include "mip/strip/tile_cache.h"

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace mip {

enum class OiioMip { Default, NoMip, OneLevel, Trilinear, Aniso };
enum class OiioInterp { Closest, Bilinear, Bicubic, SmartBicubic };

struct OiioMipInfo {
    OiioMip mip;
    std::string_view name;
    std::string_view description;
};
inline constexpr std::array<OiioMipInfo, 5> oiio_mip_table{{
    {OiioMip::Default, "default", "MipModeDefault"},
    {OiioMip::NoMip, "nomip", "MipModeNoMIP: level 0 only"},
    {OiioMip::OneLevel, "onelevel", "MipModeOneLevel: the nearest level"},
    {OiioMip::Trilinear, "trilinear", "MipModeTrilinear: the two nearest levels, blended"},
    {OiioMip::Aniso, "aniso", "MipModeAniso: probes along the major axis"},
}};

struct OiioInterpInfo {
    OiioInterp interp;
    std::string_view name;
};
inline constexpr std::array<OiioInterpInfo, 4> oiio_interp_table{{
    {OiioInterp::Closest, "closest"},
    {OiioInterp::Bilinear, "bilinear"},
    {OiioInterp::Bicubic, "bicubic"},
    {OiioInterp::SmartBicubic, "smartbicubic"},
}};

inline constexpr int oiio_default_anisotropy = 32;  // TextureOpt's own

struct OiioLookup {
    OiioMip mip = OiioMip::Default;
    OiioInterp interp = OiioInterp::SmartBicubic;
    int anisotropy = oiio_default_anisotropy;
    // oiio-MIP-INTERP, MIP anisoN when anisotropy is not the default.
    std::string full_name() const;
};

struct OiioMethodInfo {
    std::string_view name;
    OiioLookup lookup;
    std::string_view description;
};
inline constexpr std::array<OiioMethodInfo, 6> oiio_method_table{{
    {"oiio-default", {OiioMip::Default, OiioInterp::SmartBicubic, oiio_default_anisotropy},
     "TextureOpt's defaults: oiio-default-smartbicubic, anisotropy 32"},
    {"oiio-closest", {OiioMip::NoMip, OiioInterp::Closest, oiio_default_anisotropy}, "oiio-nomip-closest"},
    {"oiio-bilinear", {OiioMip::NoMip, OiioInterp::Bilinear, oiio_default_anisotropy}, "oiio-nomip-bilinear"},
    {"oiio-nearest-mip", {OiioMip::OneLevel, OiioInterp::Closest, oiio_default_anisotropy}, "oiio-onelevel-closest"},
    {"oiio-trilinear", {OiioMip::Trilinear, OiioInterp::Bilinear, oiio_default_anisotropy},
     "oiio-trilinear-bilinear"},
    {"oiio-aniso", {OiioMip::Aniso, OiioInterp::Bilinear, oiio_default_anisotropy},
     "oiio-aniso-bilinear, anisotropy 32 (oiio-anisoN: N)"},
}};

// A name from oiio_method_table, oiio-anisoN, or oiio-MIP-INTERP (MIP may be
// anisoN), case-insensitive. Empty for a name not starting "oiio-"; throws
// mip::UsageError for one that does but names no lookup.
std::optional<OiioLookup> parse_oiio_lookup(std::string_view name);
// For --help: the short names and the grammar.
std::string oiio_lookup_names();

// One TextureSystem over one file, for the bands of one run.
class OiioTextures {
public:
    // Throws mip::Error("PATH: ...") when OIIO cannot open the file.
    OiioTextures(const std::string& path, uint64_t cache_bytes);
    ~OiioTextures();
    OiioTextures(const OiioTextures&) = delete;
    OiioTextures& operator=(const OiioTextures&) = delete;

    int channels() const { return m_channels; }
    // One lookup into out[0..channels()): the file's stored values, as
    // TextureSystem::texture() returns them. Thread-safe.
    void lookup(const OiioLookup& how, WrapMode wrap_s, WrapMode wrap_t, const Footprint& fp, float* out) const;
    // The TextureSystem's statistics: tiles_read its tiles created,
    // bytes_read its bytes read (uncompressed pixel data, as OIIO counts
    // them), peak_resident_bytes its peak tile count times tile_bytes.
    TileCacheStats stats(uint64_t tiles_in_file, uint64_t tile_bytes) const;

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
    int m_channels = 0;
};

}  // namespace mip
