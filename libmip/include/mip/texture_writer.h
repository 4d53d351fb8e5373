// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Writing tiled, MIP-mapped textures through OpenImageIO: TIFF (.tx, .tif, .tiff)
// with one directory per level, or OpenEXR (.exr) with MIPMAP levels rounded
// down. The metadata is what OIIO's TextureSystem reads: textureformat "Plain
// Texture", wrapmodes, oiio:ColorSpace, associated alpha, oiio:AverageColor.
//
// The file is written under a temporary name in the output's directory and
// renamed into place only when complete, so a failure never leaves a partial file
// and never touches an existing one.

#include "mip/color.h"
#include "mip/image.h"
#include "mip/pixel_type.h"
#include "mip/wrap.h"

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mip {

enum class FileFormat { Tiff, OpenEXR };

struct FileFormatInfo {
    FileFormat format;
    std::string_view name;         // as mipkit names it
    std::string_view oiio_name;    // OIIO's plugin name
    std::string_view extensions;   // space-separated, with dots
    std::string_view compressions; // space-separated; the first is the default
    int tile_multiple;             // tile sizes must be multiples of this
    bool integer_types;            // can store uint8 and uint16
};

inline constexpr std::array<FileFormatInfo, 2> file_format_table{{
    {FileFormat::Tiff, "tiff", "tiff", ".tx .tif .tiff", "zip none lzw packbits", 16, true},
    {FileFormat::OpenEXR, "exr", "openexr", ".exr",
     "zip none zips rle piz pxr24 b44 b44a dwaa dwab", 1, false},
}};

const FileFormatInfo& info(FileFormat format);
// From the path's extension (case-insensitive); nullopt if none matches.
std::optional<FileFormat> format_for_path(const std::string& path);
bool supports_compression(FileFormat format, std::string_view compression);
// The type a file of this format gets when the caller asked for none: `wanted`
// if the format stores it, else half (OpenEXR has no 8/16-bit integers).
PixelType storable_type(FileFormat format, PixelType wanted);

// The format of path, after checking that it can take the compression and tile
// size; throws mip::UsageError otherwise.
FileFormat check_output(const std::string& path, const std::string& compression, int tile_width,
                        int tile_height);

struct TextureWriteOptions {
    PixelType data_type = PixelType::UInt8;
    int tile_width = 64;
    int tile_height = 64;
    std::string compression = "zip";
    WrapMode wrap_s = WrapMode::Clamp;
    WrapMode wrap_t = WrapMode::Clamp;
    ColorSpace colorspace;              // the encoding of the stored values
    int alpha_channel = -1;
    bool alpha_associated = true;       // stored colour is premultiplied by alpha
    std::vector<std::string> channel_names;
    int threads = 0;
};

// Encodes every level (linear float) into options.data_type and writes them all.
// Throws mip::UsageError for options the format cannot take, mip::Error naming
// the path for I/O failures.
void write_texture(const std::string& path, const std::vector<Image>& levels,
                   const ColorConfig& colors, const TextureWriteOptions& options);

}  // namespace mip
