// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Plain (scanline) OpenEXR images written with OpenEXR directly, for
// mipkit::write_image and resample. Textures are exr_container.cpp's.

#include "io/plain_image.h"
#include "mip/core/pixel_type.h"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace mip::detail {

// A plain (scanline) OpenEXR image of half or float values: channels as named
// (channel_names.h when not), the oiio:ColorSpace attribute unless linear, no
// date. Returns "" when written, the reason when not, nullopt (nothing written)
// for a compression OpenEXR does not have.
std::optional<std::string> write_exr_image(const std::string& path, const PlainImageSpec& spec,
                                           const unsigned char* pixels, int threads);

}  // namespace mip::detail
