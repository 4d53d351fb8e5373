// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Targa, BMP, Photoshop and Radiance HDR, read by mipkit's own decoders (each
// a page, on io/byte_cursor.h) so that a build of thousands of small files
// does not load OpenImageIO's module for each, and so that a file cut short
// or whose run-length data does not decode is refused, never filled with
// zeros. The layouts taken are those OpenImageIO's readers give the same
// values for (tests/io/test_direct_read.cpp): 8-bit grey, RGB and RGBA Targa
// (raw or RLE, colour-mapped with a 24-bit map, either vertical
// origin; alpha straight), uncompressed 24-bit BMP, the composite image of an
// 8-bit RGB Photoshop file (raw or RLE), and Radiance RGBE (flat or RLE,
// -Y H +X W) as float. Other layouts are declined (nullopt) and left to
// OpenImageIO; a taken file that is truncated or corrupt throws
// mip::Error("PATH: ...").

#include "io/channel_names.h"
#include "io/loaded_image.h"

#include <optional>
#include <string>

namespace mip::detail {

std::optional<LoadedImage> read_targa(const std::string& path, const ReadOptions& options);
std::optional<LoadedImage> read_bmp(const std::string& path, const ReadOptions& options);
std::optional<LoadedImage> read_psd(const std::string& path, const ReadOptions& options);
std::optional<LoadedImage> read_hdr(const std::string& path, const ReadOptions& options);

// A LoadedImage of 8-bit codes (straight alpha last when there are 2 or 4
// channels), its stored values allocated for the decoder to fill.
inline LoadedImage uint8_image(int64_t width, int64_t height, int channels, const char* format_name)
{
    LoadedImage out;
    out.width = width;
    out.height = height;
    out.channels = channels;
    out.alpha_channel = channels == 2 || channels == 4 ? channels - 1 : -1;
    out.channel_names = default_channel_names(channels, out.alpha_channel);
    out.format_name = format_name;
    out.stored_type = PixelType::UInt8;
    out.stored.resize(size_t(width) * size_t(height) * size_t(channels));
    return out;
}

}  // namespace mip::detail
