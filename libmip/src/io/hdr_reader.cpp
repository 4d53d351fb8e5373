// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// Radiance RGBE: text header lines up to an empty one, a resolution line
// ("-Y H +X W": rows top-down, left to right), then each row flat (four
// bytes a pixel) or, for widths of 8 to 32767, run-length encoded: the bytes
// 2 2 W>>8 W&255, then each of R, G, B and E as runs (a count above 128:
// count-128 copies of one byte) and literals (a count of 1 to 128: that
// many bytes). A pixel is (R, G, B) x 2^(E-136), or 0 where E is 0.
#include "io/byte_cursor.h"
#include "io/raster_readers.h"
#include "mip/io/memory_cap.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace mip::detail {

namespace {

// The next header line, without its newline.
std::string line(ByteCursor& in)
{
    std::string text;
    for (;;) {
        const char c = char(in.u8());
        if (c == '\n')
            return text;
        text += c;
    }
}

// One RLE row's four planes into `rgbe` (width x 4 bytes).
void unpack_row(ByteCursor& in, int64_t width, uint8_t* rgbe, const std::string& where)
{
    for (int c = 0; c < 4; ++c)
        for (int64_t x = 0; x < width;) {
            const int count = in.u8(where.c_str());
            const bool run = count > 128;
            const int64_t n = run ? count - 128 : count;
            if (n == 0 || n > width - x)
                in.corrupt("the RLE data of " + where + " does not decode to its width");
            const uint8_t* p = in.take(size_t(run ? 1 : n), where.c_str());
            for (int64_t k = 0; k < n; ++k)
                rgbe[4 * (x + k) + c] = run ? p[0] : p[k];
            x += n;
        }
}

}  // namespace

std::optional<LoadedImage> read_hdr(const std::string& path, const ReadOptions& options)
{
    ByteCursor in(path);
    const std::string magic = line(in);
    if (magic != "#?RADIANCE" && magic != "#?RGBE")
        return std::nullopt;
    for (std::string l = line(in); !l.empty(); l = line(in))
        if (l.rfind("FORMAT=", 0) == 0 && l != "FORMAT=32-bit_rle_rgbe")
            return std::nullopt;  // XYZE: OpenImageIO's
    long long height = 0, width = 0;
    char tail = 0;
    const std::string resolution = line(in);
    if (std::sscanf(resolution.c_str(), "-Y %lld +X %lld%c", &height, &width, &tail) != 2 || width <= 0 ||
        height <= 0 || width > (1 << 24) || height > (1 << 24))
        return std::nullopt;  // other orientations: OpenImageIO's
    check_memory_cap(path, width, height, 3, options.max_bytes);
    LoadedImage out;
    out.width = width;
    out.height = height;
    out.channels = 3;
    out.channel_names = default_channel_names(3, -1);
    out.format_name = "hdr";
    out.colorspace_tag = "linear";
    out.stored_type = PixelType::Float;
    out.pixels = Image::uninitialized(width, height, 3);
    std::vector<uint8_t> rgbe(size_t(width) * 4);
    for (int64_t y = 0; y < height; ++y) {
        const std::string where = "row " + std::to_string(y) + " of " + std::to_string(height);
        const bool rle = width >= 8 && width < 32768 && in.left() >= 4 && in.peek_at(in.pos()) == 2 &&
                         in.peek_at(in.pos() + 1) == 2 && !(in.peek_at(in.pos() + 2) & 0x80);
        if (rle) {
            const uint8_t* start = in.take(4);
            if ((int64_t(start[2]) << 8 | start[3]) != width)
                in.corrupt(where + " says it is " + std::to_string(start[2] << 8 | start[3]) + " wide, not " +
                           std::to_string(width));
            unpack_row(in, width, rgbe.data(), where);
        } else {
            const uint8_t* p = in.take(rgbe.size(), where.c_str());
            std::copy_n(p, rgbe.size(), rgbe.data());
        }
        float* row = out.pixels.row(y);
        for (int64_t x = 0; x < width; ++x) {
            const uint8_t* e = rgbe.data() + 4 * x;
            const float scale = e[3] ? std::ldexp(1.0f, int(e[3]) - 136) : 0.0f;
            for (int c = 0; c < 3; ++c)
                row[3 * x + c] = float(e[c]) * scale;
        }
    }
    return out;
}

}  // namespace mip::detail
