// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Plain (strip) TIFF images written with libtiff directly, tagged as
// OpenImageIO's TIFF writer tags them (tiff_tags.h), so resample's TIFF outputs
// need no OpenImageIO (oiio_backend.h). Compression none, zip (the default),
// lzw or packbits.

#include "io/plain_image.h"

#include <optional>
#include <string>

namespace mip::detail {

// Writes path; returns "" when written, the reason when it could not be, and
// nullopt (nothing written) for a compression not done here.
std::optional<std::string> write_tiff_image(const std::string& path, const PlainImageSpec& spec,
                                            const unsigned char* pixels);

}  // namespace mip::detail
