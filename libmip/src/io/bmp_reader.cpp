// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// BMP: a 14-byte file header (the pixels' offset at byte 10), an info header
// of 40 bytes or more, then rows of BGR padded to four bytes, bottom-up for
// a positive height and top-down for a negative one. Only uncompressed 24-bit
// files are taken: their size is fixed by the header and checked first.
#include "io/byte_cursor.h"
#include "io/raster_readers.h"
#include "mip/io/memory_cap.h"

#include <cstdlib>

namespace mip::detail {

std::optional<LoadedImage> read_bmp(const std::string& path, const ReadOptions& options)
{
    ByteCursor in(path);
    in.take(10);
    const uint32_t offset = in.le(4), header = in.le(4);
    if (header < 40)
        return std::nullopt;  // OS/2's 12-byte header: OpenImageIO's
    const int64_t width = int32_t(in.le(4)), height = int32_t(in.le(4));
    in.take(2);  // planes
    const uint32_t bits = in.le(2), compression = in.le(4);
    if (bits != 24 || compression != 0 || width <= 0 || height == 0 || height == INT32_MIN)
        return std::nullopt;
    const int64_t rows = std::llabs(height);
    if (offset < 14 + uint64_t(header))
        in.corrupt("the pixels' offset " + std::to_string(offset) + " is inside the header");
    check_memory_cap(path, width, rows, 3, options.max_bytes);
    const uint64_t stride = (uint64_t(width) * 3 + 3) / 4 * 4;
    // The last row's padding may be left out.
    in.require_end(offset + stride * uint64_t(rows - 1) + uint64_t(width) * 3,
                   "its " + std::to_string(width) + "x" + std::to_string(rows) + " pixels");
    LoadedImage out = uint8_image(width, rows, 3, "bmp");
    in.seek(offset);
    for (int64_t r = 0; r < rows; ++r) {
        const uint8_t* p = in.take(size_t(width) * 3);
        if (r + 1 < rows)
            in.take(size_t(stride) - size_t(width) * 3);
        uint8_t* row = out.stored.data() + size_t(height > 0 ? rows - 1 - r : r) * size_t(width) * 3;
        for (int64_t x = 0; x < width; ++x) {
            row[3 * x] = p[3 * x + 2];
            row[3 * x + 1] = p[3 * x + 1];
            row[3 * x + 2] = p[3 * x];
        }
    }
    return out;
}

}  // namespace mip::detail
