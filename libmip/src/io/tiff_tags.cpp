// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "io/tiff_tags.h"

#include <array>
#include <cstdio>
#include <utility>
#include <vector>

namespace mip::detail {

namespace {

constexpr std::array<std::pair<std::string_view, uint16_t>, 4> compressions{{
    {"none", COMPRESSION_NONE},
    {"zip", COMPRESSION_ADOBE_DEFLATE},
    {"lzw", COMPRESSION_LZW},
    {"packbits", COMPRESSION_PACKBITS},
}};

}  // namespace

std::optional<uint16_t> tiff_compression(std::string_view name)
{
    for (const auto& [n, code] : compressions)
        if (n == name)
            return code;
    return std::nullopt;
}

void set_tiff_layout(TIFF* tif, int64_t width, int64_t height, PixelType type, int channels, int alpha_channel,
                     bool alpha_associated, uint16_t compression)
{
    const bool integer = info(type).is_integer;
    const int colour = channels >= 3 && (alpha_channel < 0 || alpha_channel >= 3) ? 3 : 1;
    TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, uint32_t(width));
    TIFFSetField(tif, TIFFTAG_IMAGELENGTH, uint32_t(height));
    TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, uint16_t(info(type).bytes * 8));
    TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, uint16_t(channels));
    TIFFSetField(tif, TIFFTAG_SAMPLEFORMAT, uint16_t(integer ? SAMPLEFORMAT_UINT : SAMPLEFORMAT_IEEEFP));
    TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, uint16_t(colour == 3 ? PHOTOMETRIC_RGB : PHOTOMETRIC_MINISBLACK));
    TIFFSetField(tif, TIFFTAG_PLANARCONFIG, uint16_t(PLANARCONFIG_CONTIG));
    TIFFSetField(tif, TIFFTAG_ORIENTATION, uint16_t(ORIENTATION_TOPLEFT));
    TIFFSetField(tif, TIFFTAG_COMPRESSION, compression);
    if (compression == COMPRESSION_ADOBE_DEFLATE || compression == COMPRESSION_LZW)
        TIFFSetField(tif, TIFFTAG_PREDICTOR, uint16_t(integer ? PREDICTOR_HORIZONTAL : PREDICTOR_NONE));
    if (channels > colour) {
        std::vector<uint16_t> extra(size_t(channels - colour), uint16_t(EXTRASAMPLE_UNSPECIFIED));
        if (alpha_channel >= colour)
            extra[size_t(alpha_channel - colour)] =
                uint16_t(alpha_associated ? EXTRASAMPLE_ASSOCALPHA : EXTRASAMPLE_UNASSALPHA);
        TIFFSetField(tif, TIFFTAG_EXTRASAMPLES, uint16_t(extra.size()), extra.data());
    }
}

bool write_exif_srgb(TIFF* tif)
{
    uint64_t exif = 0;
    if (TIFFCreateEXIFDirectory(tif) != 0 || !TIFFSetField(tif, EXIFTAG_COLORSPACE, uint16_t(1)) ||
        !TIFFWriteCustomDirectory(tif, &exif))
        return false;
    // Back to the standard tags, for directory 0; the custom one is freed.
    TIFFFreeDirectory(tif);
    TIFFCreateDirectory(tif);
    return TIFFSetField(tif, TIFFTAG_EXIFIFD, exif) != 0;
}

int record_tiff_error(TIFF*, void* user, const char* module, const char* fmt, va_list ap)
{
    char buf[512];
    std::vsnprintf(buf, sizeof buf, fmt, ap);
    auto* message = static_cast<std::string*>(user);
    if (message->empty())
        *message = std::string(module ? module : "libtiff") + ": " + buf;
    return 1;  // handled: libtiff prints nothing
}

int ignore_tiff_warning(TIFF*, void*, const char*, const char*, va_list) { return 1; }

}  // namespace mip::detail
