// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Colour handling: decode to linear light on load, filter in linear float, encode
// on store. The sRGB curve is implemented here exactly (IEC 61966-2-1, piecewise,
// evaluated in double); any other colour space goes through OpenColorIO, from the
// space to the config's scene_linear role and back. "raw" (data: normals, masks,
// roughness) is never transformed. Alpha is never transfer-encoded.
//
// Colour channels: channels 0..2 that are not the alpha channel. Further channels
// are data and pass through untouched.

#include "mip/core/image.h"
#include "mip/core/pixel_type.h"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mip {

// Exact piecewise sRGB, in double.
double srgb_to_linear(double encoded);
double linear_to_srgb(double linear);

// Round to nearest integer code of [0, 1] (NaN and negatives to 0).
uint8_t quantize_u8(float value);
uint16_t quantize_u16(float value);
// The nearest sRGB code of a linear value: round(255 * linear_to_srgb(x)), exactly.
uint8_t linear_to_srgb_u8(float linear);
uint16_t linear_to_srgb_u16(float linear);
// srgb_to_linear(code / 65535) from a table (an 8-bit code k is the 16-bit 257 k).
float srgb_u16_to_linear(uint16_t code);

enum class TransferKind {
    Linear,  // already linear: no transform
    SRGB,    // the exact sRGB curve
    Raw,     // data: no transform, no premultiplication by mkmip
    OCIO,    // an OpenColorIO colour space, to and from scene_linear
};

struct ColorSpace {
    TransferKind kind = TransferKind::Linear;
    std::string name;  // "srgb", "linear", "raw", or the OCIO config's name
    // The oiio:ColorSpace attribute to write for it.
    std::string tag() const;
};

class ColorConfig {
public:
    // The built-in config (data/ocio/config.ocio, compiled in).
    ColorConfig();
    // A config file. Throws mip::Error naming the file.
    static ColorConfig from_file(const std::string& path);
    // override_path if not empty, else $OCIO if set and not empty, else built-in.
    static ColorConfig load(const std::string& override_path);

    // The file the config came from; empty for the built-in one.
    const std::string& source() const;
    // OCIO's identifier of the config's content (changes when the config does).
    std::string cache_id() const;

    // srgb, linear and raw are built in (in any case: sRGB, Linear); anything
    // else must name a colour space (or alias) of the config. Names match case-insensitively,
    // as OCIO matches them. Throws mip::UsageError for an unknown name, listing
    // the config's names and the nearest one.
    ColorSpace resolve(std::string_view name) const;
    // The config's active colour spaces, by name.
    std::vector<std::string> names() const;
    // The colour space an oiio:ColorSpace tag names, if mipkit knows it.
    std::optional<ColorSpace> from_tag(std::string_view tag) const;

    // In place. source_type says which grid the values lie on: integer types are
    // decoded through exact tables.
    void to_linear(ImageView image, int alpha_channel, const ColorSpace& space,
                   PixelType source_type, int threads) const;
    // From integer codes (uint8 for bits == 8, uint16 for 16), interleaved like
    // `out`, into linear float `out`, through exact tables.
    void decode_codes(const void* codes, int bits, ImageView out, int alpha_channel, const ColorSpace& space,
                      int threads) const;
    // In place, to encoded float values.
    void from_linear(ImageView image, int alpha_channel, const ColorSpace& space,
                     int threads) const;
    // Linear float -> interleaved values of out_type in `out` (width*height*channels
    // values), encoded in `space`, integers rounded to nearest.
    void encode(ConstImageView linear, int alpha_channel, const ColorSpace& space,
                PixelType out_type, void* out, int threads) const;

    struct Impl;

private:
    explicit ColorConfig(std::shared_ptr<const Impl> impl);
    std::shared_ptr<const Impl> m_impl;
};

// Colour channels times alpha, in place (linear values).
void premultiply(ImageView image, int alpha_channel, int threads);
// The inverse: colour divided by alpha where alpha > 0, zero where it is not.
void unpremultiply(ImageView image, int alpha_channel, int threads);

// What stored colour values are kept within: colour >= color_floor, alpha in
// [alpha_low, alpha_high]. By default the colour range (colour >= 0, alpha in
// [0, 1]); a float texture's coarser levels keep within its level 0's own
// values where they reach further (mkmip's RANGES).
struct ColorRange {
    float color_floor = 0.0f;
    float alpha_low = 0.0f;
    float alpha_high = 1.0f;
    // This range, widened to every value of image.
    ColorRange widened_to(ConstImageView image, int alpha_channel, int threads) const;
};

// After a filter with negative lobes: colour and alpha outside `range` moved
// to its bounds, in place. Returns how many values changed. Not for data ("raw").
uint64_t clamp_to_color_range(ImageView image, int alpha_channel, int threads, const ColorRange& range = {});
// How many values clamp_to_color_range would change (the colour range); the image is not touched.
uint64_t count_outside_color_range(ConstImageView image, int alpha_channel, int threads);

}  // namespace mip
