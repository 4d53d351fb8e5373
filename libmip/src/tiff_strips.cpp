// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "internal/tiff_strips.h"

#include "mip/parallel.h"

#include <tiffio.h>

#include <atomic>
#include <cstdarg>

namespace mip::detail {

namespace {

int quiet_handler(TIFF*, void*, const char*, const char*, va_list) { return 1; }

TIFF* open_quietly(const std::string& path)
{
    TIFFOpenOptions* options = TIFFOpenOptionsAlloc();
    TIFFOpenOptionsSetErrorHandlerExtR(options, quiet_handler, nullptr);
    TIFFOpenOptionsSetWarningHandlerExtR(options, quiet_handler, nullptr);
    TIFF* tif = TIFFOpenExt(path.c_str(), "r", options);
    TIFFOpenOptionsFree(options);
    return tif;
}

template <class T>
T field(TIFF* tif, ttag_t tag, T fallback)
{
    T value = fallback;
    return TIFFGetFieldDefaulted(tif, tag, &value) ? value : fallback;
}

// The layouts whose decoded strips are exactly OIIO's pixels.
bool plain_layout(TIFF* tif, int64_t width, int64_t height, int channels, int bytes_per_sample)
{
    uint32_t w = 0, h = 0;
    TIFFGetField(tif, TIFFTAG_IMAGEWIDTH, &w);
    TIFFGetField(tif, TIFFTAG_IMAGELENGTH, &h);
    const uint16_t photometric = field<uint16_t>(tif, TIFFTAG_PHOTOMETRIC, 0xffff);
    const uint16_t compression = field<uint16_t>(tif, TIFFTAG_COMPRESSION, COMPRESSION_NONE);
    return !TIFFIsTiled(tif) && int64_t(w) == width && int64_t(h) == height &&
           field<uint16_t>(tif, TIFFTAG_SAMPLESPERPIXEL, 1) == channels &&
           field<uint16_t>(tif, TIFFTAG_BITSPERSAMPLE, 1) == 8 * bytes_per_sample &&
           field<uint16_t>(tif, TIFFTAG_SAMPLEFORMAT, SAMPLEFORMAT_UINT) == SAMPLEFORMAT_UINT &&
           field<uint16_t>(tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG) == PLANARCONFIG_CONTIG &&
           field<uint16_t>(tif, TIFFTAG_ORIENTATION, ORIENTATION_TOPLEFT) == ORIENTATION_TOPLEFT &&
           (photometric == PHOTOMETRIC_MINISBLACK || (photometric == PHOTOMETRIC_RGB && channels >= 3)) &&
           compression != COMPRESSION_JPEG && compression != COMPRESSION_OJPEG && TIFFIsCODECConfigured(compression) &&
           TIFFScanlineSize64(tif) == uint64_t(width) * uint64_t(channels) * uint64_t(bytes_per_sample);
}

}  // namespace

bool read_tiff_strips(const std::string& path, int64_t width, int64_t height, int channels, int bytes_per_sample,
                      unsigned char* dst, int threads)
{
    TIFF* first = open_quietly(path);
    if (!first)
        return false;
    const bool plain = plain_layout(first, width, height, channels, bytes_per_sample);
    const uint32_t rows_per_strip = std::min<uint32_t>(field<uint32_t>(first, TIFFTAG_ROWSPERSTRIP, uint32_t(height)),
                                                       uint32_t(height));
    const int64_t strips = plain ? int64_t(TIFFNumberOfStrips(first)) : 0;
    TIFFClose(first);
    if (!plain || rows_per_strip == 0 || strips != (height + rows_per_strip - 1) / rows_per_strip)
        return false;
    const size_t row_bytes = size_t(width) * size_t(channels) * size_t(bytes_per_sample);
    std::atomic<bool> ok{true};
    // Contiguous runs of strips per thread, each with its own handle.
    parallel_for(strips, threads, [&](int64_t s0, int64_t s1) {
        TIFF* tif = open_quietly(path);
        if (!tif) {
            ok = false;
            return;
        }
        for (int64_t s = s0; s < s1 && ok; ++s) {
            const int64_t y = s * rows_per_strip;
            const int64_t rows = std::min<int64_t>(rows_per_strip, height - y);
            const tmsize_t want = tmsize_t(size_t(rows) * row_bytes);
            if (TIFFReadEncodedStrip(tif, uint32_t(s), dst + size_t(y) * row_bytes, want) != want)
                ok = false;
        }
        TIFFClose(tif);
    });
    return ok;
}

}  // namespace mip::detail
