// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// Targa (Truevision TGA 2.0): an 18-byte header, an image ID, an optional
// colour map, then the pixels, raw or in run-length packets that may cross
// rows. Pixels are stored BGR(A), rows bottom-up unless the descriptor's
// bit 5 says top-down.
#include "io/byte_cursor.h"
#include "io/raster_readers.h"
#include "mip/io/memory_cap.h"

#include <algorithm>
#include <array>
#include <vector>

namespace mip::detail {

namespace {

struct TargaHeader {
    int id_length, map_type, type, map_first, map_length, map_bits, width, height, bits, descriptor;
    bool rle() const { return type & 8; }
    int base_type() const { return type & ~8; }
};

TargaHeader parse(ByteCursor& in)
{
    TargaHeader h{};
    h.id_length = in.u8();
    h.map_type = in.u8();
    h.type = in.u8();
    h.map_first = int(in.le(2));
    h.map_length = int(in.le(2));
    h.map_bits = in.u8();
    in.take(4);  // x and y origin
    h.width = int(in.le(2));
    h.height = int(in.le(2));
    h.bits = in.u8();
    h.descriptor = in.u8();
    return h;
}

// 8-bit grey, 24/32-bit true colour, 8-bit indices into a 24-bit map whose
// first entry is 0; left-to-right rows. Anything else is OpenImageIO's
// (which reads a 32-bit map as RGB, and indexes a map of another first entry
// its own way).
bool taken(const TargaHeader& h)
{
    const int t = h.base_type();
    if (h.width == 0 || h.height == 0 || (h.descriptor & 0x10))
        return false;
    if (t == 1)
        return h.map_type == 1 && h.bits == 8 && h.map_bits == 24 && h.map_first == 0;
    return (t == 2 && (h.bits == 24 || h.bits == 32)) || (t == 3 && h.bits == 8);
}

// One stored pixel (BGR(A), grey or an index) to the output's channels.
class PixelMap {
public:
    PixelMap(const TargaHeader& h, ByteCursor& in) : m_bytes(h.bits / 8), m_index(h.base_type() == 1)
    {
        m_channels = m_index ? h.map_bits / 8 : m_bytes;
        if (!m_index)
            return;
        const uint8_t* map = in.take(size_t(h.map_length) * size_t(m_channels), "the colour map");
        m_map.resize(size_t(h.map_length) * size_t(m_channels));
        for (int e = 0; e < h.map_length; ++e)
            to_rgba(map + e * m_channels, m_map.data() + e * m_channels);
    }
    int channels() const { return m_channels; }
    int stored_bytes() const { return m_bytes; }
    void operator()(const uint8_t* stored, uint8_t* out, const ByteCursor& in) const
    {
        if (!m_index) {
            to_rgba(stored, out);
            return;
        }
        const int e = stored[0];
        if (size_t(e) * size_t(m_channels) >= m_map.size())
            in.corrupt("colour index " + std::to_string(stored[0]) + " is outside the colour map");
        std::copy_n(m_map.data() + e * m_channels, m_channels, out);
    }

private:
    void to_rgba(const uint8_t* bgra, uint8_t* out) const
    {
        if (m_channels == 1) {
            out[0] = bgra[0];
            return;
        }
        out[0] = bgra[2];
        out[1] = bgra[1];
        out[2] = bgra[0];
        if (m_channels == 4)
            out[3] = bgra[3];
    }
    int m_bytes, m_channels = 0;
    bool m_index;
    std::vector<uint8_t> m_map;
};

// The pixels in file order (first stored row first) into `out`.
void decode_pixels(const TargaHeader& h, const PixelMap& map, ByteCursor& in, uint8_t* out)
{
    const size_t count = size_t(h.width) * size_t(h.height), step = size_t(map.channels());
    const int bytes = map.stored_bytes();
    if (!h.rle()) {
        in.require_end(in.pos() + count * size_t(bytes),
                       "its " + std::to_string(h.width) + "x" + std::to_string(h.height) + " pixels");
        const uint8_t* p = in.take(count * size_t(bytes));
        for (size_t i = 0; i < count; ++i)
            map(p + i * size_t(bytes), out + i * step, in);
        return;
    }
    for (size_t i = 0; i < count;) {
        // Checked here so that the message is built only when it is needed.
        const auto need = [&](size_t n) {
            if (n > in.left())
                in.truncated(("the RLE pixels, at pixel " + std::to_string(i) + " of " + std::to_string(count)).c_str());
        };
        need(1);
        const uint8_t packet = in.u8();
        // A packet past the last pixel is cut to it: it adds nothing.
        const size_t n = std::min<size_t>((packet & 0x7f) + 1u, count - i);
        if (packet & 0x80) {
            need(size_t(bytes));
            map(in.take(size_t(bytes)), out + i * step, in);
            for (size_t k = 1; k < n; ++k)
                std::copy_n(out + i * step, step, out + (i + k) * step);
        } else {
            need(n * size_t(bytes));
            const uint8_t* p = in.take(n * size_t(bytes));
            for (size_t k = 0; k < n; ++k)
                map(p + k * size_t(bytes), out + (i + k) * step, in);
        }
        i += n;
    }
}

}  // namespace

std::optional<LoadedImage> read_targa(const std::string& path, const ReadOptions& options)
{
    ByteCursor in(path);
    const TargaHeader h = parse(in);
    if (!taken(h))
        return std::nullopt;
    in.take(size_t(h.id_length), "the image ID");
    if (h.map_type == 1 && h.base_type() != 1)  // a colour map the pixels do not use
        in.take(size_t(h.map_length) * size_t((h.map_bits + 7) / 8), "the colour map");
    const PixelMap map(h, in);
    check_memory_cap(path, h.width, h.height, map.channels(), options.max_bytes);
    LoadedImage out = uint8_image(h.width, h.height, map.channels(), "targa");
    decode_pixels(h, map, in, out.stored.data());
    if (!(h.descriptor & 0x20)) {  // bottom-up: the first stored row is the last
        const size_t row = size_t(h.width) * size_t(map.channels());
        for (int y = 0; y < h.height / 2; ++y)
            std::swap_ranges(out.stored.data() + size_t(y) * row, out.stored.data() + size_t(y + 1) * row,
                             out.stored.data() + size_t(h.height - 1 - y) * row);
    }
    return out;
}

}  // namespace mip::detail
