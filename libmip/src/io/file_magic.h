// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Which direct reader to try for a file, by its first bytes (each reader
// checks the file again, and declines what it does not take).

#include "io/loaded_image.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

namespace mip::detail {

enum class Magic { Tiff, Png, OpenExr, Jpeg, Bmp, Psd, Hdr, Targa, Other };

inline Magic sniff_format(const std::string& path)
{
    unsigned char b[10] = {};
    std::ifstream in(path, std::ios::binary);
    in.read(reinterpret_cast<char*>(b), sizeof b);
    if (in.gcount() < 4)
        return Magic::Other;
    // Classic (42) and BigTIFF (43), either byte order.
    if ((b[0] == 'I' && b[1] == 'I' && (b[2] == 42 || b[2] == 43) && b[3] == 0) ||
        (b[0] == 'M' && b[1] == 'M' && b[2] == 0 && (b[3] == 42 || b[3] == 43)))
        return Magic::Tiff;
    if (b[0] == 0x89 && b[1] == 'P' && b[2] == 'N' && b[3] == 'G')
        return Magic::Png;
    if (b[0] == 0x76 && b[1] == 0x2f && b[2] == 0x31 && b[3] == 0x01)
        return Magic::OpenExr;
    if (b[0] == 0xff && b[1] == 0xd8 && b[2] == 0xff)
        return Magic::Jpeg;
    if (b[0] == 'B' && b[1] == 'M')
        return Magic::Bmp;
    if (std::memcmp(b, "8BPS", 4) == 0)
        return Magic::Psd;
    if (std::memcmp(b, "#?RADIANCE", 10) == 0 || std::memcmp(b, "#?RGBE", 6) == 0)
        return Magic::Hdr;
    // Targa has no signature: its extension says it is one.
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (ext == ".tga" || ext == ".tpic")
        return Magic::Targa;
    return Magic::Other;
}

// The file through the direct reader its first bytes name (tiff_reader.h,
// png_reader.h, exr_reader.h, jpeg_reader.h, raster_readers.h); nullopt when none takes it (then OIIO reads it).
std::optional<LoadedImage> read_direct(const std::string& path, const LoadOptions& options);

}  // namespace mip::detail
