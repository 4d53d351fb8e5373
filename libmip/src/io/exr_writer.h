// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Tiled, MIP-mapped OpenEXR textures written with OpenEXR directly: a band of
// tiles goes to OpenEXR in one call, which compresses its tiles on OpenEXR's
// threads and writes them in increasing y, so the bytes do not depend on the
// thread count. (OpenImageIO 2.4 hands OpenEXR one tile at a time, so its zip
// compression ran on one core.) The header carries what OIIO's writer put there
// for a texture: channel names, tiles, compression, "textureformat",
// "wrapmodes", and the string attributes given (oiio:AverageColor, mipkit:*).

#include "io/plain_image.h"
#include "mip/core/pixel_type.h"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace mip::detail {

struct ExrTextureOptions {
    PixelType data_type = PixelType::Half;  // half or float
    std::vector<std::string> channel_names;
    int64_t tile_width = 64;
    int64_t tile_height = 64;
    std::string compression = "zip";  // OpenEXR's names: none, rle, zips, zip, piz, pxr24, b44, b44a, dwaa, dwab
    bool mipmapped = true;
    std::string wrap_modes = "clamp,clamp";
    std::string date_time;  // capDate, when not empty
    std::vector<std::pair<std::string, std::string>> attributes;
    int threads = 0;
};

// Whether OpenEXR knows the compression name.
bool exr_compression_known(const std::string& name);

// A plain (scanline) OpenEXR image of half or float values: channels as named
// (channel_names.h when not), the oiio:ColorSpace attribute unless linear, no
// date. Returns "" when written, the reason when not, nullopt (nothing written)
// for a compression OpenEXR does not have.
std::optional<std::string> write_exr_image(const std::string& path, const PlainImageSpec& spec,
                                           const unsigned char* pixels, int threads);

class ExrTextureWriter {
public:
    // Creates path for a level 0 of width x height. Throws mip::Error naming
    // shown_path.
    ExrTextureWriter(const std::string& path, const std::string& shown_path, const ExrTextureOptions& options,
                     int64_t width, int64_t height);
    ~ExrTextureWriter();
    ExrTextureWriter(const ExrTextureWriter&) = delete;
    ExrTextureWriter& operator=(const ExrTextureWriter&) = delete;

    // Rows [y0, y0 + rows) of `level` (a multiple of the tile height, or the
    // last rows), interleaved values of data_type, width of the level.
    void write_band(int level, const unsigned char* pixels, int64_t y0, int64_t rows);
    // Writes the offsets and closes the file.
    void close();

private:
    struct Impl;
    std::unique_ptr<Impl> m;
};

}  // namespace mip::detail
