// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Plain PNG images written with libpng directly (oiio_backend.h for why not
// through OpenImageIO): 8- or 16-bit grey, grey+alpha, RGB or RGBA, straight
// alpha, sRGB as OIIO's writer marks it (sRGB chunk with its gAMA and cHRM),
// zlib's default level.

#include "io/plain_image.h"

#include <optional>
#include <string>

namespace mip::detail {

// Writes path; returns "" when written, the reason when not, and nullopt
// (nothing written) for what is left to OIIO: a colour space other than sRGB
// (OIIO records gamma for those), more than four channels, an alpha channel
// that is not the last.
std::optional<std::string> write_png_image(const std::string& path, const PlainImageSpec& spec,
                                           const unsigned char* pixels);

}  // namespace mip::detail
