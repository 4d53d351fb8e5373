// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Reading strip TIFFs with libtiff directly, the pixels on several threads:
// each thread opens the file with its own libtiff handle and decodes its own
// strips (libtiff does the decompression and the predictor). OpenImageIO 2.4
// decodes a TIFF's strips one after another, and linking it costs a process
// 0.25 s (oiio_backend.h).
//
// Only the plain layouts are taken: 8- or 16-bit unsigned, half or float
// samples, one plane, grey or RGB with an optional alpha, top-left orientation,
// any compression libtiff decodes but JPEG, no colour space but Exif's sRGB.
// For those the result is what OIIO's reader gives (the same bytes, type,
// channel names, alpha and its association, colour-space tag); every other file,
// and any file that does not decode, is declined and read through OIIO, which
// reports the problem in its words.

#include "io/loaded_image.h"

#include <tiffio.h>

#include <optional>
#include <string>

namespace mip::detail {

// TIFFOpen for reading with libtiff's errors and warnings dropped (the
// caller says what is wrong); null when it cannot open the file.
TIFF* open_tiff_quietly(const std::string& path);

// Integer and half files keep their stored values.
std::optional<LoadedImage> read_tiff(const std::string& path, const LoadOptions& options);

// The first directory's ImageDescription ("" without one); nullopt when
// libtiff cannot open the file.
std::optional<std::string> read_tiff_description(const std::string& path);

}  // namespace mip::detail
