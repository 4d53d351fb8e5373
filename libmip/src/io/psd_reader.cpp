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
#include <cstdlib>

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

// Big-endian fields of a span, each read checked against its end.
class Span {
public:
    Span(const uint8_t* p, size_t n, const ByteCursor& file) : m_p(p), m_n(n), m_file(file) {}
    uint32_t be(int bytes)
    {
        const uint8_t* p = take(size_t(bytes));
        uint32_t v = 0;
        for (int i = 0; i < bytes; ++i)
            v = v << 8 | p[i];
        return v;
    }
    const uint8_t* take(size_t n)
    {
        if (n > m_n - m_at)
            m_file.corrupt("a layer record runs past the layers section");
        const uint8_t* p = m_p + m_at;
        m_at += n;
        return p;
    }
    size_t left() const { return m_n - m_at; }

private:
    const uint8_t* m_p;
    size_t m_n, m_at = 0;
    const ByteCursor& m_file;
};

// The layer records of the layers section (Photoshop's "layer and mask
// information"), for a file OpenImageIO reads: OpenImageIO allocates each
// layer channel by its rectangle, and a 483-byte file claiming a 16 GB layer
// took 16 GB and 87 s. Every record must lie within the section, and every
// layer's rectangle at float be within the memory cap, its channels' data
// within what the section holds.
void check_layers(const uint8_t* section, size_t length, const ByteCursor& file, int64_t max_bytes)
{
    if (length < 4)
        return;
    Span s(section, length, file);
    const uint32_t info = s.be(4);
    if (info == 0)
        return;
    if (info > s.left())
        file.corrupt("the layer information runs past the layers section");
    const int count = std::abs(int16_t(s.be(2)));
    uint64_t data = 0;
    for (int l = 0; l < count; ++l) {
        const int32_t top = int32_t(s.be(4)), left = int32_t(s.be(4)), bottom = int32_t(s.be(4)),
                      right = int32_t(s.be(4));
        const uint32_t channels = s.be(2);
        if (bottom < top || right < left)
            file.corrupt("layer " + std::to_string(l) + " has an inverted rectangle");
        const double bytes = (double(right) - left) * (double(bottom) - top) * std::max<uint32_t>(channels, 1) * 4.0;
        if (bytes > double(max_bytes))
            throw Error(file.path() + ": layer " + std::to_string(l) + " is " + std::to_string(int64_t(right) - left) +
                        "x" + std::to_string(int64_t(bottom) - top) + " with " + std::to_string(channels) +
                        " channels, more than the memory cap of " + byte_size_text(max_bytes) +
                        " at float (raise it with --max-memory or " + memory_cap_variable + ")");
        for (uint32_t c = 0; c < channels; ++c) {
            s.take(2);  // channel ID
            data += s.be(4);
        }
        s.take(12);  // blend mode signature and key, opacity, clipping, flags, filler
        s.take(s.be(4));  // mask, blending ranges, name, additional information
    }
    if (data > length)
        file.corrupt("the layers' channel data (" + std::to_string(data) + " bytes) is larger than the layers section");
}

}  // namespace

std::optional<LoadedImage> read_psd(const std::string& path, const ReadOptions& options)
{
    ByteCursor in(path);
    in.take(4);  // 8BPS
    const uint32_t version = in.be(2);
    in.take(6);
    const uint32_t channels = in.be(2), height = in.be(4), width = in.be(4), depth = in.be(2), mode = in.be(2);
    if (version != 1)
        return std::nullopt;  // PSB: OpenImageIO's
    const uint8_t* layers = nullptr;
    uint32_t layers_length = 0;
    for (const char* section : {"the colour mode data", "the image resources", "the layers"}) {
        const uint32_t length = in.be(4);
        layers = in.take(length, section);
        layers_length = length;
    }
    const uint32_t compression = in.be(2, "the image data");
    if (compression > 3)
        in.corrupt("image data compression " + std::to_string(compression) + " (Photoshop's are 0 to 3)");
    const bool taken = channels == 3 && depth == 8 && mode == 3 && width != 0 && height != 0 && compression <= 1;
    if (!taken) {  // grey, CMYK, 16-bit, four channels, ZIP: OpenImageIO's, once its layers are bounded
        check_layers(layers, layers_length, in, options.max_bytes > 0 ? options.max_bytes : default_memory_cap());
        return std::nullopt;
    }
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
