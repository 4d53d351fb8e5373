// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "internal/tiff_image_writer.h"

#include "internal/tiff_tags.h"

#include <algorithm>

namespace mip::detail {

std::optional<std::string> write_tiff_image(const std::string& path, const PlainImageSpec& spec,
                                            const unsigned char* pixels)
{
    const std::optional<uint16_t> compression = tiff_compression(spec.compression.empty() ? "zip" : spec.compression);
    if (!compression)
        return std::nullopt;
    const size_t row_bytes = size_t(spec.width) * size_t(spec.channels) * info(spec.data_type).bytes;
    const bool big = double(row_bytes) * double(spec.height) > 3.5e9;
    std::string error;
    TIFFOpenOptions* open = TIFFOpenOptionsAlloc();
    TIFFOpenOptionsSetErrorHandlerExtR(open, record_tiff_error, &error);
    TIFFOpenOptionsSetWarningHandlerExtR(open, ignore_tiff_warning, nullptr);
    TIFF* tif = TIFFOpenExt(path.c_str(), big ? "w8" : "w", open);
    TIFFOpenOptionsFree(open);
    if (!tif)
        return error.empty() ? std::string("cannot create the file") : error;
    set_tiff_layout(tif, spec.width, spec.height, spec.data_type, spec.channels, spec.alpha_channel,
                    spec.alpha_associated, *compression);
    constexpr int64_t rows_per_strip = 64;
    TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, uint32_t(std::min(rows_per_strip, spec.height)));
    bool ok = true;
    for (int64_t y = 0, strip = 0; ok && y < spec.height; y += rows_per_strip, ++strip) {
        const int64_t rows = std::min(rows_per_strip, spec.height - y);
        // libtiff reads the rows (its predictor works on a copy of them).
        ok = TIFFWriteEncodedStrip(tif, uint32_t(strip), const_cast<unsigned char*>(pixels) + size_t(y) * row_bytes,
                                   tmsize_t(size_t(rows) * row_bytes)) >= 0;
    }
    ok = ok && TIFFWriteDirectory(tif);
    if (ok && spec.colorspace_tag == "sRGB")
        ok = link_exif_srgb(tif);
    TIFFClose(tif);
    if (!ok || !error.empty())
        return error.empty() ? std::string("cannot write") : error;
    return std::string();
}

}  // namespace mip::detail
