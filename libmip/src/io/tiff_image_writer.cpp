// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "io/tiff_image_writer.h"

#include "io/tiff_deflate.h"
#include "io/tiff_tags.h"

#include "mip/core/buffer.h"
#include "mip/core/parallel.h"

#include <algorithm>
#include <vector>

namespace mip::detail {

namespace {

// Strips encoded by libtiff as they are written (uncompressed, LZW, PackBits).
bool write_strips(TIFF* tif, const PlainImageSpec& spec, const unsigned char* pixels, int64_t rows_per_strip,
                  size_t row_bytes)
{
    for (int64_t y = 0, strip = 0; y < spec.height; y += rows_per_strip, ++strip) {
        const int64_t rows = std::min(rows_per_strip, spec.height - y);
        if (!spec.ready(y + rows))
            return false;
        // libtiff reads the rows (its predictor works on a copy of them).
        if (TIFFWriteEncodedStrip(tif, uint32_t(strip), const_cast<unsigned char*>(pixels) + size_t(y) * row_bytes,
                                  tmsize_t(size_t(rows) * row_bytes)) < 0)
            return false;
    }
    return true;
}

// Zip strips compressed on the pool, a few per thread at a time, and written
// in order: the file is the same for any thread count.
bool write_deflated_strips(TIFF* tif, const PlainImageSpec& spec, const unsigned char* pixels,
                           int64_t rows_per_strip, size_t row_bytes)
{
    const int64_t strips = (spec.height + rows_per_strip - 1) / rows_per_strip;
    const int threads = resolve_threads(spec.threads);
    const int64_t batch = std::min<int64_t>(strips, 4 * int64_t(threads));
    std::vector<ByteBuffer> compressed(static_cast<size_t>(batch));
    std::vector<char> made(static_cast<size_t>(batch));
    for (int64_t first = 0; first < strips; first += batch) {
        const int64_t count = std::min(batch, strips - first);
        if (!spec.ready(std::min(spec.height, (first + count) * rows_per_strip)))
            return false;
        parallel_for(count, threads, [&](int64_t b, int64_t e) {
            for (int64_t i = b; i < e; ++i) {
                const int64_t y = (first + i) * rows_per_strip;
                made[size_t(i)] = deflate_block(pixels + size_t(y) * row_bytes, spec.width,
                                                std::min(rows_per_strip, spec.height - y), spec.channels,
                                                spec.data_type, compressed[size_t(i)]);
            }
        });
        for (int64_t i = 0; i < count; ++i) {
            ByteBuffer& c = compressed[size_t(i)];
            if (!made[size_t(i)] || TIFFWriteRawStrip(tif, uint32_t(first + i), c.data(), tmsize_t(c.size())) < 0)
                return false;
        }
    }
    return true;
}

}  // namespace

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
    if (spec.colorspace_tag == "sRGB" && !write_exif_srgb(tif)) {
        TIFFClose(tif);
        return error.empty() ? std::string("cannot write the Exif colour space") : error;
    }
    set_tiff_layout(tif, spec.width, spec.height, spec.data_type, spec.channels, spec.alpha_channel,
                    spec.alpha_associated, *compression);
    constexpr int64_t rows_per_strip = 64;
    TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, uint32_t(std::min(rows_per_strip, spec.height)));
    const bool ok = *compression == COMPRESSION_ADOBE_DEFLATE
                        ? write_deflated_strips(tif, spec, pixels, rows_per_strip, row_bytes)
                        : write_strips(tif, spec, pixels, rows_per_strip, row_bytes);
    const bool written = ok && TIFFWriteDirectory(tif);
    TIFFClose(tif);
    if (!written || !error.empty())
        return error.empty() ? std::string("cannot write") : error;
    return std::string();
}

}  // namespace mip::detail
