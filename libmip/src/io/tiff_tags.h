// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// The TIFF tags mipkit's two libtiff writers (tiled textures, plain images)
// share, set as OpenImageIO's TIFF writer sets them, so its reader (and
// mipkit's, tiff_reader.h) sees the same image: sample layout, alpha, the
// compression codes by name, and sRGB as Exif ColorSpace 1.

#include "mip/core/pixel_type.h"

#include <tiffio.h>

#include <cstdarg>
#include <optional>
#include <string>
#include <string_view>

namespace mip::detail {

// "none", "zip", "lzw", "packbits" -> libtiff's code; nullopt for other names.
std::optional<uint16_t> tiff_compression(std::string_view name);

// Size, sample type, photometric (RGB for three or more colour channels, else
// grey), planar, orientation, ExtraSamples (the alpha's association, other
// extras unspecified), compression and the horizontal predictor (integer
// samples under deflate or LZW).
void set_tiff_layout(TIFF* tif, int64_t width, int64_t height, PixelType type, int channels, int alpha_channel,
                     bool alpha_associated, uint16_t compression);

// Before any field of directory 0 is set: an Exif directory with ColorSpace 1
// (sRGB), written first, and directory 0's Exif IFD tag pointing at it.
// (Writing it after directory 0 meant re-reading directory 0 to link it, and
// libtiff 4.5 leaks 288 bytes of every directory re-read that way.)
bool write_exif_srgb(TIFF* tif);

// libtiff handlers: record the first error in *user (a std::string), ignore warnings.
int record_tiff_error(TIFF*, void* user, const char* module, const char* fmt, va_list ap);
int ignore_tiff_warning(TIFF*, void*, const char*, const char*, va_list);

}  // namespace mip::detail
