// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Tiled TIFF textures written with libtiff directly, so that tiles can be
// compressed in parallel (libdeflate, zlib-wrapped "Adobe Deflate" with the
// horizontal predictor for integer samples, as OIIO writes them) and handed to
// libtiff as raw tiles in a fixed order: the bytes do not depend on the thread
// count. The tags are those OIIO's TIFF writer uses for a texture (textureformat
// and wrapmodes in the Pixar tags, hints in ImageDescription), so OIIO's reader
// and TextureSystem see the same file.

#include "mip/core/pixel_type.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace mip::detail {

struct TiffTextureOptions {
    PixelType data_type = PixelType::UInt8;
    int channels = 3;
    int alpha_channel = -1;
    bool alpha_associated = true;
    int64_t tile_width = 64;
    int64_t tile_height = 64;
    // COMPRESSION_ADOBE_DEFLATE (compressed here, in parallel), _NONE, or _LZW
    // and _PACKBITS (compressed by libtiff as tiles are written, in order).
    uint16_t compression = 8;  // COMPRESSION_ADOBE_DEFLATE (tiffio.h stays out of this header)
    std::string description;
    std::string date_time;  // empty: none written
    std::string software;   // the Software tag; empty: none written
    std::string texture_format = "Plain Texture";
    std::string wrap_modes = "clamp,clamp";
    bool exif_srgb = false;  // Exif ColorSpace 1 in level 0, which OIIO reads as "sRGB"
    int threads = 0;
};

class TiffTextureWriter {
public:
    // Throws mip::Error naming shown_path when the file cannot be created.
    TiffTextureWriter(const std::string& path, const std::string& shown_path, const TiffTextureOptions& options,
                      bool big);
    ~TiffTextureWriter();
    TiffTextureWriter(const TiffTextureWriter&) = delete;
    TiffTextureWriter& operator=(const TiffTextureWriter&) = delete;

    void begin_level(int64_t width, int64_t height);
    // One band of encoded rows [y0, y0 + rows), rows == tile height except at the
    // bottom, interleaved, width x rows values of data_type.
    void write_band(const unsigned char* pixels, int64_t y0, int64_t rows);
    // Writes the pixels of one tile's part of the level, cols x rows at (x0, y0),
    // as the file stores them, packed (cols pixels a row) into out, and returns
    // how many values it clamped. Called on any of the writer's threads, for
    // several tiles at once.
    using TileSource =
        std::function<uint64_t(int64_t x0, int64_t y0, int64_t cols, int64_t rows, unsigned char* out)>;
    // Every tile of the level begun, each made by the thread that compresses it
    // (no band of encoded rows handed from one thread to another); returns the
    // sum of the source's counts. The level still needs end_level().
    uint64_t write_tiles(const TileSource& source);
    // Compresses one tile waiting for a thread, on the calling one (any thread,
    // while another writes bands): false when none is waiting.
    bool help();
    void end_level();
    // Replaces the ImageDescription of the level being written and those after.
    void set_description(const std::string& text);
    void close();

private:
    struct Impl;
    std::unique_ptr<Impl> m;
};

}  // namespace mip::detail
