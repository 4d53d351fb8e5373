// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Reading JPEG files with libjpeg-turbo's TurboJPEG API directly, as PNG is
// read with libpng: OpenImageIO's module costs a process 0.25 s to load, more
// than decoding a small JPEG. Grey and YCbCr/RGB files give the bytes,
// channels and tag OpenImageIO's reader gives (accurate DCT and fancy
// upsampling, as libjpeg's defaults are). CMYK and YCCK files, and files
// libjpeg only warns about (extraneous bytes, a premature end), are declined
// and left to OpenImageIO, which decides as it always has.

#include "io/loaded_image.h"

#include <optional>
#include <string>

namespace mip::detail {

// The 8-bit codes, kept as stored.
std::optional<LoadedImage> read_jpeg(const std::string& path, const ReadOptions& options);

}  // namespace mip::detail
