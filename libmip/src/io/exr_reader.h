// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Reading OpenEXR images with OpenEXR directly, on its threads (OpenImageIO
// 2.4 decodes an EXR's chunks one after another, and linking it costs a process
// 0.25 s: oiio_backend.h). Only the plain case: one part, not deep, data window
// at the origin, channels R,G,B[,A] or Y[,A] of one type (half or float),
// unsubsampled. The result is what OIIO gives (values, channel order R,G,B,A,
// associated alpha, the oiio:ColorSpace attribute or "Linear"); anything else,
// and any file OpenEXR fails on, is declined and read through OIIO.

#include "io/loaded_image.h"

#include <optional>
#include <string>

namespace mip::detail {

// Half files keep their stored values.
std::optional<LoadedImage> read_exr(const std::string& path, const ReadOptions& options);

// A string attribute of the (first part's) header, "" when absent; nullopt when
// OpenEXR cannot read the header.
std::optional<std::string> read_exr_string_attribute(const std::string& path, const std::string& name);

}  // namespace mip::detail
