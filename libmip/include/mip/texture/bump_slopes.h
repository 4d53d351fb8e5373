// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Bump slopes, as OpenImageIO's maketx --bumpslopes defines them: six channels
// a renderer filters like any others and reads back as a height, its slopes
// and their second moments, so that a coarse level's b3 - b1^2 (and b4 - b2^2,
// b5 - b1 b2) is the variance (covariance) of the slopes under its texel:
//   b0_h       the height (-1 from a normal map, which has none)
//   b1_dhds    dh/ds      b2_dhdt    dh/dt
//   b3_dhds2   (dh/ds)^2  b4_dhdt2   (dh/dt)^2   b5_dh2dsdt  dh/ds dh/dt
// From a height map (channel 0): the Sobel gradient, 1/8 of
//   dh/ds: [-1 0 1; -2 0 2; -1 0 1],  dh/dt: [-1 -2 -1; 0 0 0; 1 2 1]
// over the 3x3 texels around each (t, the row, grows downward), edges read as
// the texture's wrap modes say (maketx always clamps). For h = sin(a x + b y)
// this gives sin(a) (1 + cos b)/2 cos(a x + b y) for a cos(a x + b y): the
// relative error is below a^2/6 + b^2/4 (dh/dt: b^2/6 + a^2/4) for waves of
// a and b radians per texel. From a normal map (unit vectors n, decoded as --normal-map does):
// dh/ds = -nx/nz, dh/dt = -ny/nz, with nz taken as at least 1e-4.
// Slopes are per texel; with uv_scale > 0, per unit of s and t divided by
// uv_scale (dh/ds x width / uv_scale, dh/dt x height / uv_scale), as maketx's
// --uvslopes_scale (256 keeps a 32k texture's slopes inside half's range).

#include "mip/core/image.h"
#include "mip/core/wrap.h"

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace mip {

enum class BumpFormat { Height, Normal, Auto };

struct BumpFormatInfo {
    BumpFormat format;
    std::string_view name;
    std::string_view description;
};

inline constexpr std::array<BumpFormatInfo, 3> bump_format_table{{
    {BumpFormat::Height, "height", "channel 0 is a height"},
    {BumpFormat::Normal, "normal", "RGB are unit normals, as --normal-map takes them"},
    {BumpFormat::Auto, "auto", "normals when there are 3 or more channels that are not all equal, else height"},
}};

std::optional<BumpFormat> parse_bump_format(std::string_view name);
std::string_view to_string(BumpFormat format);
// "height, normal, auto"
std::string bump_format_names(std::string_view separator = ", ");

inline constexpr std::array<std::string_view, 6> bump_slope_channels{"b0_h",     "b1_dhds",  "b2_dhdt",
                                                                      "b3_dhds2", "b4_dhdt2", "b5_dh2dsdt"};

// Auto resolved for this image (alpha_channel: -1 for none).
BumpFormat resolve_bump_format(ConstImageView image, int alpha_channel, BumpFormat format);

struct BumpSlopeOptions {
    BumpFormat format = BumpFormat::Height;  // resolved: Height or Normal
    bool normals_encoded = false;            // (n + 1)/2 codes (integer files): decoded first
    double uv_scale = 0;                     // 0: slopes per texel
    WrapMode wrap_s = WrapMode::Clamp;
    WrapMode wrap_t = WrapMode::Clamp;
    int threads = 0;
};

// The six channels, same width and height. Deterministic for any thread count.
Image bump_slopes(ConstImageView image, const BumpSlopeOptions& options);

}  // namespace mip
