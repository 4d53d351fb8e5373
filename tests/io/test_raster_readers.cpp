// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// mipkit's own Targa, BMP, Photoshop and Radiance HDR decoders
// (io/raster_readers.h) on the layouts OpenImageIO does not write but reads:
// colour-mapped and top-down Targa, raw and RLE, packets across rows; top-down
// BMP; PackBits Photoshop; flat and RLE Radiance rows. Each file is written
// here byte by byte from its format's description and read both ways: the
// values are OpenImageIO's exactly. Then every file cut short anywhere in its
// pixels, or with its run-length data broken, is an error of one line naming
// it, never an image.

#include "io/file_magic.h"
#include "io/oiio_backend.h"
#include "io/raster_readers.h"
#include "mip/core/error.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <vector>

using namespace mip;

namespace {

using Bytes = std::vector<uint8_t>;

void le(Bytes& b, uint32_t v, int n)
{
    for (int i = 0; i < n; ++i)
        b.push_back(uint8_t(v >> (8 * i)));
}
void be(Bytes& b, uint32_t v, int n)
{
    for (int i = n - 1; i >= 0; --i)
        b.push_back(uint8_t(v >> (8 * i)));
}

std::string put(const std::string& name, const Bytes& b)
{
    const std::string path = testutil::scratch(name);
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
    return path;
}

// Codes with runs (so that RLE has repeats to find) and noise.
Bytes codes(size_t n, uint32_t seed)
{
    std::mt19937 rng(seed);
    Bytes v(n);
    for (size_t i = 0; i < n; ++i)
        v[i] = (i / 7) % 3 == 0 ? uint8_t(i / 21) : uint8_t(rng());
    return v;
}

// Targa RLE packets over `pixels` of `bytes` each: runs of equal pixels, raw
// packets between, crossing rows as the format allows.
void targa_rle(Bytes& out, const Bytes& pixels, int bytes)
{
    const size_t n = pixels.size() / size_t(bytes);
    const auto same = [&](size_t a, size_t b) {
        return std::memcmp(&pixels[a * size_t(bytes)], &pixels[b * size_t(bytes)], size_t(bytes)) == 0;
    };
    for (size_t i = 0; i < n;) {
        size_t run = 1;
        while (i + run < n && run < 128 && same(i, i + run))
            ++run;
        if (run > 1) {
            out.push_back(uint8_t(0x80 | (run - 1)));
            out.insert(out.end(), &pixels[i * size_t(bytes)], &pixels[(i + 1) * size_t(bytes)]);
        } else {
            size_t raw = 1;
            while (i + raw < n && raw < 128 && !(i + raw + 1 < n && same(i + raw, i + raw + 1)))
                ++raw;
            out.push_back(uint8_t(raw - 1));
            out.insert(out.end(), &pixels[i * size_t(bytes)], &pixels[(i + raw) * size_t(bytes)]);
            run = raw;
        }
        i += run;
    }
}

struct Targa {
    int type;  // 1, 2, 3; +8 for RLE
    int w, h, bits;
    int map_bits = 0, map_first = 0, map_length = 0;
    bool top_down = false;
};

std::string write_targa(const std::string& name, const Targa& t)
{
    Bytes b;
    const bool mapped = (t.type & 7) == 1;
    b.push_back(3);  // image ID length
    b.push_back(mapped ? 1 : 0);
    b.push_back(uint8_t(t.type));
    le(b, uint32_t(t.map_first), 2);
    le(b, uint32_t(t.map_length), 2);
    b.push_back(uint8_t(t.map_bits));
    le(b, 0, 4);
    le(b, uint32_t(t.w), 2);
    le(b, uint32_t(t.h), 2);
    b.push_back(uint8_t(t.bits));
    b.push_back(uint8_t((t.top_down ? 0x20 : 0) | (t.bits == 32 || t.map_bits == 32 ? 8 : 0)));  // alpha bits
    b.insert(b.end(), {'i', 'd', '!'});
    if (mapped) {
        const Bytes map = codes(size_t(t.map_length) * size_t(t.map_bits / 8), 7);
        b.insert(b.end(), map.begin(), map.end());
    }
    const int bytes = t.bits / 8;
    Bytes pixels = codes(size_t(t.w) * size_t(t.h) * size_t(bytes), uint32_t(t.w + t.type));
    if (mapped)
        for (uint8_t& p : pixels)
            p = uint8_t(t.map_first + p % t.map_length);
    if (t.type & 8)
        targa_rle(b, pixels, bytes);
    else
        b.insert(b.end(), pixels.begin(), pixels.end());
    return put(name, b);
}

std::string write_bmp(const std::string& name, int w, int h)
{
    const int rows = std::abs(h), stride = (w * 3 + 3) / 4 * 4;
    Bytes b{'B', 'M'};
    le(b, uint32_t(54 + stride * rows), 4);
    le(b, 0, 4);
    le(b, 54, 4);
    le(b, 40, 4);
    le(b, uint32_t(w), 4);
    le(b, uint32_t(h), 4);
    le(b, 1, 2);
    le(b, 24, 2);
    for (int i = 0; i < 6; ++i)
        le(b, 0, 4);
    const Bytes px = codes(size_t(stride) * size_t(rows), 3);
    b.insert(b.end(), px.begin(), px.end());
    return put(name, b);
}

// PackBits: runs of 3 or more as -(n-1), literals as n-1.
void packbits(Bytes& out, const uint8_t* row, size_t n)
{
    for (size_t i = 0; i < n;) {
        size_t run = 1;
        while (i + run < n && run < 128 && row[i + run] == row[i])
            ++run;
        if (run >= 3) {
            out.push_back(uint8_t(int8_t(1 - int(run))));
            out.push_back(row[i]);
            i += run;
            continue;
        }
        size_t lit = 0;
        while (i + lit < n && lit < 128 &&
               !(i + lit + 2 < n && row[i + lit] == row[i + lit + 1] && row[i + lit] == row[i + lit + 2]))
            ++lit;
        out.push_back(uint8_t(lit - 1));
        out.insert(out.end(), row + i, row + i + lit);
        i += lit;
    }
}

std::string write_psd_rle(const std::string& name, int w, int h)
{
    Bytes b{'8', 'B', 'P', 'S'};
    be(b, 1, 2);
    be(b, 0, 4);
    be(b, 0, 2);
    be(b, 3, 2);
    be(b, uint32_t(h), 4);
    be(b, uint32_t(w), 4);
    be(b, 8, 2);
    be(b, 3, 2);
    be(b, 0, 4);
    be(b, 12, 4);  // image resources: one, empty, to skip
    b.insert(b.end(), {'8', 'B', 'I', 'M', 0x0f, 0xa0, 0, 0, 0, 0, 0, 0});
    be(b, 0, 4);
    be(b, 1, 2);  // RLE
    const Bytes px = codes(size_t(w) * size_t(h) * 3, 5);
    std::vector<Bytes> rows;
    for (int c = 0; c < 3; ++c)
        for (int y = 0; y < h; ++y) {
            rows.emplace_back();
            packbits(rows.back(), px.data() + size_t(c * h + y) * size_t(w), size_t(w));
        }
    for (const Bytes& r : rows)
        be(b, uint32_t(r.size()), 2);
    for (const Bytes& r : rows)
        b.insert(b.end(), r.begin(), r.end());
    return put(name, b);
}

// Rows flat or RLE (RLE only where the width allows it).
std::string write_hdr(const std::string& name, int w, int h, bool rle)
{
    const std::string head = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\nEXPOSURE=1\n\n-Y " + std::to_string(h) + " +X " +
                             std::to_string(w) + "\n";
    Bytes b(head.begin(), head.end());
    Bytes px = codes(size_t(w) * size_t(h) * 4, 9);
    for (size_t i = 3; i < px.size(); i += 4)
        px[i] = uint8_t(px[i] % 3 == 0 ? 0 : 120 + px[i] % 20);  // some zero exponents
    for (int y = 0; y < h; ++y) {
        const uint8_t* row = px.data() + size_t(y) * size_t(w) * 4;
        if (!rle) {
            if (w >= 8) {  // a flat row must not open as an RLE one does
                EXPECT_FALSE(row[0] == 2 && row[1] == 2);
            }
            b.insert(b.end(), row, row + size_t(w) * 4);
            continue;
        }
        b.insert(b.end(), {2, 2, uint8_t(w >> 8), uint8_t(w & 255)});
        for (int c = 0; c < 4; ++c)
            for (int x = 0; x < w;) {
                int run = 1;
                while (x + run < w && run < 127 && row[4 * (x + run) + c] == row[4 * x + c])
                    ++run;
                if (run >= 3) {
                    b.push_back(uint8_t(128 + run));
                    b.push_back(row[4 * x + c]);
                } else {
                    run = std::min(w - x, 2);
                    b.push_back(uint8_t(run));
                    for (int k = 0; k < run; ++k)
                        b.push_back(row[4 * (x + k) + c]);
                }
                x += run;
            }
    }
    return put(name, b);
}

void expect_oiio_values(const std::string& path)
{
    SCOPED_TRACE(path);
    ReadOptions o;
    const std::optional<LoadedImage> ours = detail::read_direct(path, o);
    ASSERT_TRUE(ours.has_value());
    const LoadedImage oiio = detail::oiio_backend().read_image(path, o);
    EXPECT_EQ(ours->width, oiio.width);
    EXPECT_EQ(ours->height, oiio.height);
    EXPECT_EQ(ours->channels, oiio.channels);
    EXPECT_EQ(ours->stored_type, oiio.stored_type);
    EXPECT_EQ(ours->alpha_channel, oiio.alpha_channel);
    EXPECT_TRUE(ours->stored == oiio.stored);
    ASSERT_EQ(ours->pixels.size(), oiio.pixels.size());
    for (size_t i = 0; i < ours->pixels.size(); ++i)
        ASSERT_EQ(ours->pixels.data()[i], oiio.pixels.data()[i]) << "value " << i;
}

// An error of one line that starts with the path.
void expect_refused(const std::string& path, const std::string& why)
{
    SCOPED_TRACE(why);
    try {
        detail::read_direct(path, ReadOptions{});
        ADD_FAILURE() << path << " read as an image";
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind(path + ": ", 0), 0u) << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
}

// Cut at 16 points from just after the header to one byte short of the end.
void expect_every_cut_refused(const std::string& path, size_t header)
{
    const std::string whole = testutil::read_file(path);
    const std::string cut = path + ".cut" + std::filesystem::path(path).extension().string();
    for (int k = 0; k < 16; ++k) {
        const size_t at = header + (whole.size() - 1 - header) * size_t(k) / 15;
        std::ofstream(cut, std::ios::binary).write(whole.data(), std::streamsize(at));
        expect_refused(cut, path + " cut at " + std::to_string(at) + " of " + std::to_string(whole.size()));
    }
}

const Targa targas[] = {
    {.type = 2, .w = 37, .h = 19, .bits = 24},
    {.type = 2, .w = 37, .h = 19, .bits = 32, .top_down = true},
    {.type = 10, .w = 64, .h = 33, .bits = 24, .top_down = true},
    {.type = 10, .w = 5, .h = 41, .bits = 32},
    {.type = 3, .w = 29, .h = 3, .bits = 8, .top_down = true},
    {.type = 11, .w = 29, .h = 30, .bits = 8},
    {.type = 1, .w = 31, .h = 17, .bits = 8, .map_bits = 24, .map_length = 200},
    {.type = 9, .w = 31, .h = 17, .bits = 8, .map_bits = 24, .map_length = 256, .top_down = true},
};

std::string targa_name(const Targa& t, size_t i)
{
    return "raster_" + std::to_string(i) + "_type" + std::to_string(t.type) + ".tga";
}

}  // namespace

TEST(RasterReaders, TargaLayoutsAreOpenImageIOsValues)
{
    for (size_t i = 0; i < std::size(targas); ++i)
        expect_oiio_values(write_targa(targa_name(targas[i], i), targas[i]));
}

TEST(RasterReaders, BmpPsdHdrLayoutsAreOpenImageIOsValues)
{
    expect_oiio_values(write_bmp("raster_bottom_up.bmp", 33, 17));
    expect_oiio_values(write_bmp("raster_top_down.bmp", 33, -17));
    expect_oiio_values(write_psd_rle("raster_rle.psd", 70, 9));
    expect_oiio_values(write_hdr("raster_flat_narrow.hdr", 5, 7, false));
    expect_oiio_values(write_hdr("raster_rle.hdr", 70, 9, true));
}

TEST(RasterReaders, EveryCutInThePixelsIsRefused)
{
    for (size_t i = 0; i < std::size(targas); ++i)
        expect_every_cut_refused(write_targa(targa_name(targas[i], i), targas[i]), 18);
    expect_every_cut_refused(write_bmp("raster_cut.bmp", 32, 17), 54);  // rows unpadded: every byte a pixel's
    expect_every_cut_refused(write_psd_rle("raster_cut.psd", 70, 9), 26);
    // From the end of write_hdr's header (its resolution line).
    expect_every_cut_refused(write_hdr("raster_cut_flat.hdr", 5, 7, false), 56);
    expect_every_cut_refused(write_hdr("raster_cut_rle.hdr", 70, 9, true), 57);
}

TEST(RasterReaders, RunLengthDataThatDoesNotDecodeIsRefused)
{
    // A Radiance row whose count is 0 (stb_image looped on it for ever), or
    // whose run passes the row's end.
    std::string hdr = testutil::read_file(write_hdr("raster_bad.hdr", 70, 9, true));
    const size_t row = hdr.find("+X 70\n") + 6;
    std::string zero = hdr;
    zero[row + 4] = 0;
    expect_refused(put("raster_zero_count.hdr", Bytes(zero.begin(), zero.end())), "zero count");
    std::string over = hdr;
    over[row + 4] = char(128 + 127);
    expect_refused(put("raster_long_run.hdr", Bytes(over.begin(), over.end())), "run past the row");
    std::string wide = hdr;
    wide[row + 3] = 71;
    expect_refused(put("raster_wrong_width.hdr", Bytes(wide.begin(), wide.end())), "row of another width");
    // A Photoshop row whose count is one byte short of its PackBits data.
    std::string psd = testutil::read_file(write_psd_rle("raster_bad.psd", 70, 9));
    const size_t counts = 26 + 4 + 4 + 12 + 4 + 2;
    psd[counts + 1] = char(uint8_t(psd[counts + 1]) - 1);
    expect_refused(put("raster_short_row.psd", Bytes(psd.begin(), psd.end())), "short PackBits row");
    // A Targa index outside its colour map.
    Targa t = targas[6];
    std::string tga = testutil::read_file(write_targa("raster_bad_index.tga", t));
    tga.back() = char(230);  // past the map's 200 entries
    expect_refused(put("raster_bad_index.tga", Bytes(tga.begin(), tga.end())), "index outside the map");
}

TEST(RasterReaders, PhotoshopLayersAreBoundedBeforeOpenImageIOReadsThem)
{
    // A grey PSD is OpenImageIO's to read; its layer records are checked
    // first (OpenImageIO allocates each layer channel by its rectangle: a
    // 483-byte file claiming 16 GB took 16 GB and 87 s).
    const auto grey_psd = [](const std::string& name, uint32_t side, uint32_t compression) {
        Bytes b{'8', 'B', 'P', 'S'};
        be(b, 1, 2);
        be(b, 0, 4);
        be(b, 0, 2);
        be(b, 1, 2);  // one channel
        be(b, 4, 4);
        be(b, 4, 4);
        be(b, 8, 2);
        be(b, 1, 2);  // grey
        be(b, 0, 4);
        be(b, 0, 4);
        Bytes layers;
        be(layers, 1, 2);  // one layer
        for (const uint32_t v : {0u, 0u, side, side})
            be(layers, v, 4);
        be(layers, 1, 2);  // one channel: ID 0, 2 bytes of data
        be(layers, 0, 2);
        be(layers, 2, 4);
        layers.insert(layers.end(), {'8', 'B', 'I', 'M', 'n', 'o', 'r', 'm', 255, 0, 0, 0});
        be(layers, 0, 4);  // no extra data
        be(layers, 0, 2);  // the channel's data: raw, nothing else
        Bytes section;
        be(section, uint32_t(layers.size()), 4);
        section.insert(section.end(), layers.begin(), layers.end());
        be(b, uint32_t(section.size()), 4);
        b.insert(b.end(), section.begin(), section.end());
        be(b, compression, 2);
        b.insert(b.end(), 16, 0x80);
        return put(name, b);
    };
    const std::string huge = grey_psd("raster_huge_layer.psd", 100000, 0);
    try {
        detail::read_direct(huge, ReadOptions{});
        ADD_FAILURE() << "a 100000^2 layer passed";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()).rfind(huge + ": layer 0 is 100000x100000 with 1 channels, more than the memory cap", 0), 0u)
            << e.what();
    }
    // A layer of the image's own size is left to OpenImageIO, and a
    // compression word none of Photoshop's is refused.
    ReadOptions o;
    EXPECT_FALSE(detail::read_direct(grey_psd("raster_small_layer.psd", 4, 0), o).has_value());
    expect_refused(grey_psd("raster_bad_compression.psd", 4, 20521), "compression 20521");
}
