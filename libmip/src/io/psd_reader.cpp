// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// Photoshop's composite image: a 26-byte header, three length-prefixed
// sections (colour mode data, image resources, layers and masks) skipped,
// then a compression word and the channels one after another, raw or as
// PackBits rows whose byte counts come first (channels x height 16-bit
// counts). Only 8-bit RGB files of three channels are taken (mode 3).
#include "io/byte_cursor.h"
#include "io/raster_readers.h"
#include "mip/io/memory_cap.h"

#include <algorithm>

namespace mip::detail {

namespace {

// One PackBits row of `count` bytes into `width` values of channel c (every
// third byte of `out`); corrupt unless it gives exactly `width`.
void unpack_row(const uint8_t* in, size_t count, uint8_t* out, size_t width, const ByteCursor& file,
                const std::string& where)
{
    size_t x = 0;
    for (size_t i = 0; i < count;) {
        const int n = int8_t(in[i++]);
        if (n == -128)
            continue;
        const size_t run = n < 0 ? size_t(1 - n) : size_t(n + 1);
        if (run > width - x || (n >= 0 && run > count - i) || (n < 0 && i >= count))
            file.corrupt("the RLE data of " + where + " does not decode to its width");
        for (size_t k = 0; k < run; ++k)
            out[3 * (x + k)] = n < 0 ? in[i] : in[i + k];
        i += n < 0 ? 1 : run;
        x += run;
    }
    if (x != width)
        file.corrupt("the RLE data of " + where + " does not decode to its width");
}

}  // namespace

std::optional<LoadedImage> read_psd(const std::string& path, const ReadOptions& options)
{
    ByteCursor in(path);
    in.take(4);  // 8BPS
    const uint32_t version = in.be(2);
    in.take(6);
    const uint32_t channels = in.be(2), height = in.be(4), width = in.be(4), depth = in.be(2), mode = in.be(2);
    if (version != 1 || channels != 3 || depth != 8 || mode != 3 || width == 0 || height == 0)
        return std::nullopt;
    for (const char* section : {"the colour mode data", "the image resources", "the layers"}) {
        const uint32_t length = in.be(4);
        in.take(length, section);
    }
    const uint32_t compression = in.be(2);
    if (compression > 1)
        return std::nullopt;  // ZIP: OpenImageIO's
    check_memory_cap(path, width, height, 3, options.max_bytes);
    LoadedImage out = uint8_image(width, height, 3, "psd");
    const size_t plane = size_t(width) * size_t(height);
    if (compression == 0) {
        in.require_end(in.pos() + 3 * plane, "its " + std::to_string(width) + "x" + std::to_string(height) + " pixels");
        for (size_t c = 0; c < 3; ++c) {
            const uint8_t* p = in.take(plane);
            for (size_t i = 0; i < plane; ++i)
                out.stored[3 * i + c] = p[i];
        }
        return out;
    }
    const uint8_t* counts = in.take(size_t(3) * height * 2, "the RLE row counts");
    for (uint32_t c = 0; c < 3; ++c)
        for (uint32_t y = 0; y < height; ++y) {
            const size_t k = size_t(c) * height + y, count = size_t(counts[2 * k]) << 8 | counts[2 * k + 1];
            const std::string where = "channel " + std::to_string(c) + " row " + std::to_string(y);
            if (count > in.left())
                in.truncated(where.c_str());
            unpack_row(in.take(count), count, out.stored.data() + size_t(y) * width * 3 + c, width, in, where);
        }
    return out;
}

}  // namespace mip::detail
