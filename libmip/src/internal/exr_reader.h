// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Reading an OpenEXR image's pixels with OpenEXR directly, on its threads
// (OpenImageIO 2.4 decodes an EXR's chunks one after another). Only the plain
// case: data window at the origin of the given size, every channel of one type
// (half or float) and unsubsampled, named as OpenImageIO named them; the values
// are those OpenImageIO would give, interleaved in that channel order.

#include <cstdint>
#include <string>
#include <vector>

namespace mip::detail {

// Fills dst and returns true, or returns false (dst unspecified) when the file is
// not such a case or OpenEXR fails; the caller then reads it through OIIO.
bool read_exr_pixels(const std::string& path, int64_t width, int64_t height, const std::vector<std::string>& names,
                     bool half, unsigned char* dst, int threads);

}  // namespace mip::detail
