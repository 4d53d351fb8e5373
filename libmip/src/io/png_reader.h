// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Reading PNG files with libpng directly (see oiio_backend.h for why not
// through OpenImageIO). Grey, grey+alpha, RGB, RGBA and palette files of any
// bit depth, interlaced or not, are expanded as OIIO expands them (palette to
// RGB, tRNS to an alpha channel, 1/2/4-bit grey to 8 bits) and give the same
// bytes, type, channel names, straight alpha and colour-space tag ("sRGB": an
// sRGB chunk, or none of gAMA, cHRM and iCCP). Files with those chunks and no
// sRGB chunk are decoded (to find damage) and then declined, read through OIIO;
// files libpng cannot decode throw mip::Error("PATH: ...") (OIIO, through
// libpng too, would fail as well, after printing libpng's complaint).

#include "io/loaded_image.h"

#include <optional>
#include <string>

namespace mip::detail {

// The header as read_texture_header gives it (no tiles, one level; file_bytes
// left for the caller), nullopt when the file is no PNG; libpng's complaints
// in the error thrown, never on stderr.
std::optional<TextureHeader> read_png_header(const std::string& path);

// The 8- or 16-bit codes, kept as stored.
std::optional<LoadedImage> read_png(const std::string& path, const LoadOptions& options);

}  // namespace mip::detail
