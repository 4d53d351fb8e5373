// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Reading PNG files with libpng directly (see oiio_backend.h for why not
// through OpenImageIO). Grey, grey+alpha, RGB, RGBA and palette files of any
// bit depth, interlaced or not, are expanded as OIIO expands them (palette to
// RGB, tRNS to an alpha channel, 1/2/4-bit grey to 8 bits) and give the same
// bytes, type, channel names, straight alpha and colour-space tag ("sRGB": an
// sRGB chunk, or none of gAMA, cHRM and iCCP). Files with those chunks and no
// sRGB chunk are declined and read through OIIO; files libpng cannot decode
// throw mip::Error("PATH: ...") (OIIO, through libpng too, would fail as well).

#include "mip/io/image_io.h"

#include <optional>
#include <string>

namespace mip::detail {

// Only when options.keep_stored (PNG stores 8- or 16-bit codes).
std::optional<LoadedImage> read_png(const std::string& path, const ReadOptions& options);

}  // namespace mip::detail
