// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// The direct readers (libtiff, libpng, OpenEXR; libmip/src/internal/*_reader.h)
// give exactly what OpenImageIO's reader gives — the stored bytes, type, shape,
// channel names, alpha channel and its association, colour-space tag, format —
// for every file they take, decline the files they do not, and read_image gives
// OIIO's answer either way. OIIO is the independent reference here: each file is
// also read through the OIIO module.

#include "io/exr_reader.h"
#include "io/pending_rows.h"
#include "io/file_magic.h"
#include "io/oiio_backend.h"
#include "io/png_reader.h"
#include "io/png_writer.h"
#include "io/tiff_reader.h"
#include "mip/core/error.h"
#include "io/loaded_image.h"
#include "test_util.h"

#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <png.h>
#include <tiffio.h>
#include <turbojpeg.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>
#include <vector>

using namespace mip;

namespace {

void expect_same_image(const LoadedImage& a, const LoadedImage& b, const std::string& what)
{
    EXPECT_EQ(a.width, b.width) << what;
    EXPECT_EQ(a.height, b.height) << what;
    EXPECT_EQ(a.channels, b.channels) << what;
    EXPECT_EQ(a.stored_type, b.stored_type) << what;
    EXPECT_EQ(a.channel_names, b.channel_names) << what;
    EXPECT_EQ(a.alpha_channel, b.alpha_channel) << what;
    EXPECT_EQ(a.alpha_associated, b.alpha_associated) << what;
    EXPECT_EQ(a.colorspace_tag, b.colorspace_tag) << what;
    EXPECT_EQ(a.format_name, b.format_name) << what;
    EXPECT_TRUE(a.stored == b.stored) << what;
    ASSERT_EQ(a.pixels.size(), b.pixels.size()) << what;
    if (a.pixels.size() > 0) {  // memcmp of two empty images' null pointers is undefined
        EXPECT_EQ(std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)), 0) << what;
    }
}

// The direct reader takes (or declines) the file as expected, and what
// read_image returns, for one and two threads, is what OIIO returns.
void check_file(const std::string& path, bool taken)
{
    const std::string name = std::filesystem::path(path).filename().string();
    LoadOptions o;
    o.threads = 2;
    const LoadedImage oiio = detail::oiio_backend().read_image(path, o);
    const std::optional<LoadedImage> direct = detail::read_direct(path, o);
    EXPECT_EQ(direct.has_value(), taken) << name;
    if (direct)
        expect_same_image(*direct, oiio, name + " (direct)");
    expect_same_image(read_image(path, o), oiio, name + " (read_image, 2 threads)");
    o.threads = 1;
    expect_same_image(read_image(path, o), oiio, name + " (read_image, 1 thread)");
}

std::vector<float> test_pixels(int w, int h, int channels, float lo, float hi)
{
    std::vector<float> px(size_t(w) * size_t(h) * size_t(channels));
    std::mt19937 rng(uint32_t(w * 7 + channels));
    std::uniform_real_distribution<float> noise(lo, hi);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < channels; ++c)
                // Half smooth (predictors matter), half noise.
                px[(size_t(y) * size_t(w) + size_t(x)) * size_t(channels) + size_t(c)] =
                    x < w / 2 ? lo + (hi - lo) * float(x + y + c) / float(w + h + channels) : noise(rng);
    return px;
}

struct OiioFile {
    const char* name;
    int w, h, channels;
    OIIO::TypeDesc type;
    const char* compression;
    int alpha;            // alpha channel, or -1
    bool unassociated;    // oiio:UnassociatedAlpha=1
    const char* colorspace;
    int rows_per_strip;   // TIFF; 0: OIIO's choice
    bool tiled;
};

std::string write_with_oiio(const OiioFile& f)
{
    const std::string path = testutil::scratch(f.name);
    OIIO::ImageSpec spec(f.w, f.h, f.channels, f.type);
    if (*f.compression)
        spec.attribute("compression", f.compression);
    if (f.rows_per_strip > 0)
        spec.attribute("tiff:RowsPerStrip", f.rows_per_strip);
    spec.alpha_channel = f.alpha;
    if (f.unassociated)
        spec.attribute("oiio:UnassociatedAlpha", 1);
    if (*f.colorspace)
        spec.attribute("oiio:ColorSpace", f.colorspace);
    if (f.tiled) {
        spec.tile_width = spec.tile_height = 16;
    }
    const bool is_float = f.type == OIIO::TypeDesc::FLOAT || f.type == OIIO::TypeDesc::HALF;
    testutil::write_oiio_image(path, spec, test_pixels(f.w, f.h, f.channels, is_float ? -1.0f : 0.0f,
                                                       is_float ? 70000.0f : 1.0f));
    return path;
}

// A strip TIFF written with libtiff, for tag combinations OIIO does not write.
std::string write_tiff_tags(const std::string& name, int channels, uint16_t photometric,
                            const std::vector<uint16_t>& extras, bool extras_tag)
{
    const std::string path = testutil::scratch(name);
    const int w = 37, h = 23;
    TIFF* tif = TIFFOpen(path.c_str(), "w");
    EXPECT_TRUE(tif);
    TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, uint32_t(w));
    TIFFSetField(tif, TIFFTAG_IMAGELENGTH, uint32_t(h));
    TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, uint16_t(8));
    TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, uint16_t(channels));
    TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, photometric);
    TIFFSetField(tif, TIFFTAG_PLANARCONFIG, uint16_t(PLANARCONFIG_CONTIG));
    TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, uint32_t(8));
    if (extras_tag)
        TIFFSetField(tif, TIFFTAG_EXTRASAMPLES, uint16_t(extras.size()), extras.data());
    std::vector<unsigned char> row(size_t(w) * size_t(channels));
    for (int y = 0; y < h; ++y) {
        for (size_t i = 0; i < row.size(); ++i)
            row[i] = (unsigned char)((i * 7 + size_t(y) * 13) & 0xff);
        TIFFWriteScanline(tif, row.data(), uint32_t(y), 0);
    }
    TIFFClose(tif);
    return path;
}

struct PngFile {
    const char* name;
    int color_type;
    int depth;
    bool interlace;
    bool trns;
    int chunk;  // 0 none, 1 sRGB, 2 gAMA only, 3 sRGB with its gAMA and cHRM
};

// A PNG written with libpng, for the colour types and chunks OIIO does not write.
std::string write_png(const PngFile& f)
{
    const std::string path = testutil::scratch(f.name);
    const int w = 45, h = 31;
    std::FILE* fp = std::fopen(path.c_str(), "wb");
    EXPECT_TRUE(fp);
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png_create_info_struct(png);
    png_init_io(png, fp);
    png_set_IHDR(png, info, png_uint_32(w), png_uint_32(h), f.depth, f.color_type,
                 f.interlace ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    if (f.color_type == PNG_COLOR_TYPE_PALETTE) {
        png_color palette[16];
        for (int i = 0; i < 16; ++i)
            palette[i] = {png_byte(i * 16), png_byte(255 - i * 16), png_byte(i * 5)};
        png_set_PLTE(png, info, palette, 16);
    }
    if (f.trns) {
        if (f.color_type == PNG_COLOR_TYPE_PALETTE) {
            png_byte alpha[4] = {0, 64, 128, 200};
            png_set_tRNS(png, info, alpha, 4, nullptr);
        } else {
            png_color_16 key{};
            key.gray = 3;
            key.red = 3;
            key.green = 10;
            key.blue = 17;
            png_set_tRNS(png, info, nullptr, 0, &key);
        }
    }
    if (f.chunk == 1)
        png_set_sRGB(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
    else if (f.chunk == 2)
        png_set_gAMA(png, info, 1.0 / 1.8);
    else if (f.chunk == 3)
        png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
    png_write_info(png, info);
    if (f.depth == 16)
        png_set_swap(png);
    const size_t row_bytes = png_get_rowbytes(png, info);
    std::vector<png_byte> image(row_bytes * size_t(h));
    for (size_t i = 0; i < image.size(); ++i)
        image[i] = png_byte((i * 29 + i / row_bytes * 3) & 0xff);
    if (f.color_type == PNG_COLOR_TYPE_PALETTE && f.depth == 8)
        for (png_byte& b : image)
            b &= 15;
    std::vector<png_bytep> rows(static_cast<size_t>(h));
    for (int y = 0; y < h; ++y)
        rows[size_t(y)] = image.data() + size_t(y) * row_bytes;
    png_write_image(png, rows.data());
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    std::fclose(fp);
    return path;
}

// An OpenEXR file written with OpenEXR, for channel sets and types OIIO would reorder.
std::string write_exr(const std::string& name, const std::vector<std::pair<std::string, Imf::PixelType>>& channels,
                      int x0 = 0, const std::string& colorspace = "")
{
    const std::string path = testutil::scratch(name);
    const int w = 41, h = 19;
    Imf::Header header(Imath::Box2i({x0, 0}, {x0 + w - 1, h - 1}), Imath::Box2i({x0, 0}, {x0 + w - 1, h - 1}));
    for (const auto& [n, t] : channels)
        header.channels().insert(n, Imf::Channel(t));
    if (!colorspace.empty())
        header.insert("oiio:ColorSpace", Imf::StringAttribute(colorspace));
    // OpenEXR writes a channel from a slice of its own type.
    std::vector<std::vector<float>> planes;
    std::vector<std::vector<half>> half_planes;
    planes.reserve(channels.size());
    half_planes.reserve(channels.size());
    Imf::FrameBuffer fb;
    for (const auto& [n, t] : channels) {
        planes.push_back(test_pixels(w, h, 1, -2.0f, 9.0f));
        if (t == Imf::HALF) {
            half_planes.emplace_back(planes.back().begin(), planes.back().end());
            fb.insert(n, Imf::Slice(Imf::HALF, reinterpret_cast<char*>(half_planes.back().data() - x0), sizeof(half),
                                    sizeof(half) * size_t(w)));
        } else {
            fb.insert(n, Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(planes.back().data() - x0), sizeof(float),
                                    sizeof(float) * size_t(w)));
        }
    }
    Imf::OutputFile out(path.c_str(), header);
    out.setFrameBuffer(fb);
    out.writePixels(h);
    return path;
}

}  // namespace

TEST(DirectRead, TiffSameAsOpenImageIO)
{
    using T = OIIO::TypeDesc;
    const OiioFile taken[] = {
        {"d_zip_rgb8.tif", 301, 203, 3, T::UINT8, "zip", -1, false, "", 0, false},
        {"d_zip_rgba8.tif", 129, 77, 4, T::UINT8, "zip", 3, false, "", 16, false},
        {"d_unassoc_rgba8.tif", 64, 20, 4, T::UINT8, "zip", 3, true, "", 0, false},
        {"d_srgb_rgb8.tif", 50, 40, 3, T::UINT8, "lzw", -1, false, "sRGB", 0, false},
        {"d_lzw_grey16.tif", 200, 131, 1, T::UINT16, "lzw", -1, false, "", 7, false},
        {"d_none_rgb16.tif", 64, 65, 3, T::UINT16, "none", -1, false, "", 0, false},
        {"d_packbits_ga8.tif", 90, 33, 2, T::UINT8, "packbits", 1, false, "", 1, false},
        {"d_zip_1xN.tif", 1, 97, 3, T::UINT8, "zip", -1, false, "", 5, false},
        {"d_Nx1.tif", 97, 1, 3, T::UINT8, "zip", -1, false, "", 0, false},
        {"d_float.tif", 40, 30, 3, T::FLOAT, "zip", -1, false, "", 0, false},
        {"d_half.tif", 40, 30, 4, T::HALF, "none", 3, false, "", 0, false},
    };
    for (const OiioFile& f : taken)
        check_file(write_with_oiio(f), true);
    const OiioFile declined[] = {
        {"d_tiled.tif", 40, 30, 3, T::UINT8, "zip", -1, false, "", 0, true},
        {"d_five.tif", 20, 10, 5, T::UINT8, "zip", -1, false, "", 0, false},
        {"d_int32.tif", 20, 10, 3, T::UINT32, "zip", -1, false, "", 0, false},
    };
    for (const OiioFile& f : declined)
        check_file(write_with_oiio(f), false);
    // Extra samples as other writers tag them.
    check_file(write_tiff_tags("d_rgba_untagged.tif", 4, PHOTOMETRIC_RGB, {}, false), true);
    check_file(write_tiff_tags("d_rgba_unspecified.tif", 4, PHOTOMETRIC_RGB, {EXTRASAMPLE_UNSPECIFIED}, true), false);
    check_file(write_tiff_tags("d_ga_untagged.tif", 2, PHOTOMETRIC_MINISBLACK, {}, false), false);
    check_file(write_tiff_tags("d_minwhite.tif", 1, PHOTOMETRIC_MINISWHITE, {}, false), false);
}

TEST(DirectRead, PngSameAsOpenImageIO)
{
    using T = OIIO::TypeDesc;
    const OiioFile oiio_written[] = {
        {"d_rgb8.png", 301, 203, 3, T::UINT8, "", -1, false, "", 0, false},
        {"d_rgba8.png", 129, 77, 4, T::UINT8, "", 3, true, "", 0, false},
        {"d_grey16.png", 64, 65, 1, T::UINT16, "", -1, false, "", 0, false},
        {"d_ga16.png", 33, 90, 2, T::UINT16, "", 1, true, "", 0, false},
        {"d_1xN.png", 1, 97, 3, T::UINT8, "", -1, false, "", 0, false},
    };
    for (const OiioFile& f : oiio_written)
        check_file(write_with_oiio(f), true);
    const PngFile taken[] = {
        {"d_palette.png", PNG_COLOR_TYPE_PALETTE, 8, false, false, 0},
        {"d_palette4_trns.png", PNG_COLOR_TYPE_PALETTE, 4, false, true, 0},
        {"d_grey1.png", PNG_COLOR_TYPE_GRAY, 1, false, false, 0},
        {"d_grey2_trns.png", PNG_COLOR_TYPE_GRAY, 2, false, true, 0},
        {"d_rgb_trns.png", PNG_COLOR_TYPE_RGB, 8, false, true, 1},
        {"d_rgb16_interlaced.png", PNG_COLOR_TYPE_RGB, 16, true, false, 0},
        {"d_rgba_interlaced.png", PNG_COLOR_TYPE_RGB_ALPHA, 8, true, false, 1},
        {"d_srgb_and_gamma.png", PNG_COLOR_TYPE_RGB, 8, false, false, 3},
    };
    for (const PngFile& f : taken)
        check_file(write_png(f), true);
    check_file(write_png({"d_gamma.png", PNG_COLOR_TYPE_RGB, 8, false, false, 2}), false);
}

// A JPEG as other tools write them: no Exif block, any subsampling, progressive or not.
std::string write_turbojpeg(const std::string& name, int w, int h, int channels, int subsampling, int flags)
{
    const std::vector<float> px = test_pixels(w, h, channels, 0.0f, 1.0f);
    std::vector<unsigned char> codes(px.size());
    for (size_t i = 0; i < px.size(); ++i)
        codes[i] = static_cast<unsigned char>(px[i] * 255.0f + 0.5f);
    tjhandle tj = tjInitCompress();
    unsigned char* jpeg = nullptr;
    unsigned long size = 0;
    EXPECT_EQ(tjCompress2(tj, codes.data(), w, w * channels, h, channels == 1 ? TJPF_GRAY : TJPF_RGB, &jpeg, &size,
                          subsampling, 90, flags),
              0);
    tjDestroy(tj);
    const std::string path = testutil::scratch(name);
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(jpeg), std::streamsize(size));
    tjFree(jpeg);
    return path;
}

// A Photoshop file as its format describes it: no colour mode data, image
// resources or layers, the composite image's channels one after another.
std::string write_psd(const std::string& name, int w, int h, int channels, int mode, int depth = 8)
{
    std::vector<unsigned char> b{'8', 'B', 'P', 'S', 0, 1, 0, 0, 0, 0, 0, 0};
    const auto be = [&](uint32_t v, int bytes) {
        for (int i = bytes - 1; i >= 0; --i)
            b.push_back(static_cast<unsigned char>(v >> (8 * i)));
    };
    be(uint32_t(channels), 2);
    be(uint32_t(h), 4);
    be(uint32_t(w), 4);
    be(uint32_t(depth), 2);
    be(uint32_t(mode), 2);
    be(0, 4);  // colour mode data
    be(0, 4);  // image resources
    be(0, 4);  // layer and mask information
    be(0, 2);  // raw
    const std::vector<float> px = test_pixels(w, h, channels, 0.0f, 1.0f);
    for (int c = 0; c < channels; ++c)
        for (int i = 0; i < w * h; ++i)
            for (int k = 0; k < depth / 8; ++k)
                b.push_back(static_cast<unsigned char>(px[size_t(i * channels + c)] * 255.0f + 0.5f));
    const std::string path = testutil::scratch(name);
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
    return path;
}

TEST(DirectRead, JpegTargaBmpPsdHdrSameAsOpenImageIO)
{
    using T = OIIO::TypeDesc;
    const OiioFile taken[] = {
        {"d_rgb.jpg", 301, 203, 3, T::UINT8, "", -1, false, "", 0, false},
        {"d_grey.jpg", 64, 65, 1, T::UINT8, "", -1, false, "", 0, false},
        {"d_1xN.jpg", 1, 97, 3, T::UINT8, "", -1, false, "", 0, false},
        {"d_rgb.tga", 129, 77, 3, T::UINT8, "", -1, false, "", 0, false},
        {"d_rgba.tga", 129, 77, 4, T::UINT8, "", 3, true, "", 0, false},
        {"d_rgba_rle.tga", 130, 61, 4, T::UINT8, "rle", 3, true, "", 0, false},
        {"d_grey.tga", 33, 90, 1, T::UINT8, "", -1, false, "", 0, false},
        {"d_rgb.bmp", 301, 203, 3, T::UINT8, "", -1, false, "", 0, false},
        {"d_rgb.hdr", 67, 45, 3, T::FLOAT, "", -1, false, "", 0, false},
    };
    for (const OiioFile& f : taken)
        check_file(write_with_oiio(f), true);
    check_file(write_turbojpeg("d_tj420.jpg", 97, 61, 3, TJSAMP_420, 0), true);
    check_file(write_turbojpeg("d_tj444_progressive.jpg", 64, 64, 3, TJSAMP_444, TJFLAG_PROGRESSIVE), true);
    check_file(write_turbojpeg("d_tj_grey.jpg", 50, 31, 1, TJSAMP_GRAY, 0), true);
    check_file(write_psd("d_rgb.psd", 13, 7, 3, 3), true);
    check_file(write_psd("d_grey.psd", 9, 5, 1, 1), false);
    check_file(write_psd("d_rgba.psd", 9, 5, 4, 3), false);  // OpenImageIO reads three of its channels
    check_file(write_psd("d_rgb16.psd", 9, 5, 3, 3, 16), false);
    // Left to OpenImageIO: BMPs other than 24-bit, and a JPEG cut short (which
    // libjpeg only warns about).
    check_file(write_with_oiio({"d_rgba.bmp", 40, 30, 4, T::UINT8, "", 3, false, "", 0, false}), false);
    const std::string whole = write_turbojpeg("d_whole.jpg", 200, 200, 3, TJSAMP_420, 0);
    const std::string cut = testutil::scratch("d_cut.jpg");
    std::filesystem::copy_file(whole, cut, std::filesystem::copy_options::overwrite_existing);
    std::filesystem::resize_file(cut, std::filesystem::file_size(whole) / 2);
    LoadOptions o;
    EXPECT_FALSE(detail::read_direct(cut, o));
}

// A JPEG left to OpenImageIO (here for libjpeg's warning about bytes before
// a marker) has its APP13 IPTC block checked against its segment first:
// OpenImageIO 2.4 reads the block by the size it claims (a heap over-read
// found by fuzzing). A block that fits goes on to OpenImageIO as before.
TEST(DirectRead, JpegIptcThatClaimsMoreThanItsSegmentIsRefused)
{
    const std::string whole = testutil::read_file(write_turbojpeg("d_iptc_base.jpg", 40, 30, 3, TJSAMP_444, 0));
    const auto with_app13 = [&](const std::string& name, unsigned claimed) {
        // "Photoshop 3.0\0", "8BIM", resource 0x0404, a 4-byte pad, the size, 14 bytes.
        std::string data("Photoshop 3.0", 14);
        data += "8BIM";
        data += std::string{char(0x04), char(0x04), 0, 0, 0, 0, char(claimed >> 8), char(claimed & 255)};
        data += std::string(14, 'x');
        const size_t length = data.size() + 2;
        std::string file = whole.substr(0, 2) + std::string{char(0xff), char(0xed), char(length >> 8), char(length & 255)} +
                           data + whole.substr(2);
        const size_t dqt = file.find("\xff\xdb");
        file.insert(dqt, 5, '\0');  // libjpeg warns: 5 extraneous bytes before marker 0xdb
        const std::string path = testutil::scratch(name);
        std::ofstream(path, std::ios::binary) << file;
        return path;
    };
    const std::string lying = with_app13("d_iptc_lying.jpg", 98);
    LoadOptions o;
    try {
        (void)detail::read_direct(lying, o);
        ADD_FAILURE() << "the lying IPTC block went on";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), lying + ": corrupt: its IPTC metadata claims 98 bytes in an APP13 segment of 40");
    }
    EXPECT_FALSE(detail::read_direct(with_app13("d_iptc_fits.jpg", 14), o).has_value());  // OpenImageIO's, as before
}

TEST(DirectRead, OpenExrSameAsOpenImageIO)
{
    using T = OIIO::TypeDesc;
    const OiioFile oiio_written[] = {
        {"d_rgba_zip.exr", 131, 77, 4, T::HALF, "zip", 3, false, "", 0, false},
        {"d_rgb_piz.exr", 131, 77, 3, T::HALF, "piz", -1, false, "", 0, false},
        {"d_float.exr", 64, 33, 3, T::FLOAT, "zip", -1, false, "", 0, false},
        {"d_tiled.exr", 64, 33, 4, T::HALF, "zip", 3, false, "", 0, true},
    };
    for (const OiioFile& f : oiio_written)
        check_file(write_with_oiio(f), true);
    check_file(write_exr("d_y.exr", {{"Y", Imf::HALF}}), true);
    check_file(write_exr("d_ya.exr", {{"Y", Imf::HALF}, {"A", Imf::HALF}}), true);
    check_file(write_exr("d_abgr_float.exr", {{"A", Imf::FLOAT}, {"B", Imf::FLOAT}, {"G", Imf::FLOAT}, {"R", Imf::FLOAT}}),
               true);
    check_file(write_exr("d_layers.exr", {{"diffuse.R", Imf::HALF}, {"diffuse.G", Imf::HALF}, {"Z", Imf::HALF}}),
               false);
    check_file(write_exr("d_mixed.exr", {{"R", Imf::HALF}, {"G", Imf::HALF}, {"B", Imf::FLOAT}}), false);
    check_file(write_exr("d_offset.exr", {{"R", Imf::HALF}, {"G", Imf::HALF}, {"B", Imf::HALF}}, 5), false);
}

TEST(DirectRead, OpenExrColourSpaceAttribute)
{
    // mkmip's EXR outputs of sRGB inputs say so in oiio:ColorSpace; untagged
    // files are "Linear", as OIIO reads them.
    const std::vector<std::pair<std::string, Imf::PixelType>> rgb{{"R", Imf::HALF}, {"G", Imf::HALF}, {"B", Imf::HALF}};
    const std::string tagged = write_exr("d_tagged.exr", rgb, 0, "sRGB");
    const std::string plain = write_exr("d_untagged.exr", rgb);
    check_file(tagged, true);
    LoadOptions o;
    EXPECT_EQ(detail::read_exr(tagged, o)->colorspace_tag, "sRGB");
    EXPECT_EQ(detail::read_exr(plain, o)->colorspace_tag, "Linear");
    EXPECT_EQ(detail::read_exr_string_attribute(tagged, "oiio:ColorSpace"), std::string("sRGB"));
    EXPECT_EQ(detail::read_exr_string_attribute(plain, "oiio:ColorSpace"), std::string());
    EXPECT_EQ(detail::read_exr_string_attribute(testutil::scratch("no_such.exr"), "x"), std::nullopt);
}

TEST(DirectRead, DamagedFilesAreStillErrors)
{
    using T = OIIO::TypeDesc;
    const OiioFile files[] = {
        {"d_trunc.tif", 256, 256, 3, T::UINT8, "none", -1, false, "", 8, false},
        {"d_trunc.png", 256, 256, 3, T::UINT8, "", -1, false, "", 0, false},
        {"d_trunc.exr", 256, 256, 3, T::HALF, "zip", -1, false, "", 0, false},
    };
    for (const OiioFile& f : files) {
        const std::string path = write_with_oiio(f);
        std::filesystem::resize_file(path, std::filesystem::file_size(path) / 2);
        LoadOptions o;
        o.threads = 2;
        // A TIFF's strips are the direct reader's to judge (DamagedStripFailsTheWholeRead),
        // and so is a file libpng or OpenEXR cannot decode: OIIO, through the
        // same libraries, would only fail again (after printing libpng's
        // complaint, or repeating a damaged header's allocations).
        EXPECT_THROW(detail::read_direct(path, o), Error) << f.name;
        try {
            read_image(path, o);
            ADD_FAILURE() << f.name << " read without an error";
        } catch (const Error& e) {
            const std::string what = e.what();
            EXPECT_EQ(what.rfind(path + ": ", 0), 0u) << what;
            EXPECT_EQ(what.find('\n'), std::string::npos) << what;
        }
    }
}

TEST(DirectRead, PngInTheBackgroundGivesTheSameImage)
{
    // Rows decoded on their own thread: waiting for all of them gives what the
    // synchronous read gives; a file cut short fails when its missing rows are
    // waited for (not before), in one line naming it; a LoadedImage dropped
    // while its rows are still arriving stops the decoding.
    using T = OIIO::TypeDesc;
    const std::string path = write_with_oiio({"d_background.png", 640, 480, 3, T::UINT8, "", -1, false, "", 0, false});
    LoadOptions o;
    const LoadedImage sync = read_image(path, o);
    o.background = true;
    LoadedImage bg = read_image(path, o);
    ASSERT_TRUE(bg.arrival);
    bg.arrival->wait(10);
    finish_loading(bg);
    EXPECT_FALSE(bg.arrival);
    expect_same_image(bg, sync, "background");
    EXPECT_EQ(content_digest(bg, 2).hex(), content_digest(sync, 2).hex());

    const std::string cut = testutil::scratch("d_background_cut.png");
    std::filesystem::copy_file(path, cut, std::filesystem::copy_options::overwrite_existing);
    std::filesystem::resize_file(cut, std::filesystem::file_size(cut) / 2);
    LoadedImage partial = read_image(cut, o);
    ASSERT_TRUE(partial.arrival);
    try {
        finish_loading(partial);
        ADD_FAILURE() << "a cut file read without an error";
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind(cut + ": cannot read pixels", 0), 0u) << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
    for (int k = 0; k < 20; ++k) {
        LoadedImage dropped = read_image(path, o);  // destroyed at once, mid-decode
        EXPECT_TRUE(dropped.arrival);
    }
}

TEST(DirectRead, PngWriterRoundTripsThroughOpenImageIO)
{
    // Codes written by mipkit's PNG writer come back from OIIO's reader as they
    // were, with straight alpha where it belongs and the file marked sRGB; what
    // the writer leaves to OIIO (a linear tag, alpha not last) it declines.
    for (const auto& [channels, type] : std::vector<std::pair<int, PixelType>>{
             {1, PixelType::UInt8}, {2, PixelType::UInt16}, {3, PixelType::UInt16}, {4, PixelType::UInt8}}) {
        detail::PlainImageSpec spec;
        spec.width = 23;
        spec.height = 9;
        spec.channels = channels;
        spec.data_type = type;
        spec.alpha_channel = channels == 2 || channels == 4 ? channels - 1 : -1;
        spec.colorspace_tag = "sRGB";
        const size_t bytes = info(type).bytes;
        std::vector<unsigned char> codes(size_t(spec.width * spec.height * channels) * bytes);
        for (size_t i = 0; i < codes.size(); ++i)
            codes[i] = (unsigned char)((i * 37 + i / 7) & 0xff);
        const std::string path = testutil::scratch("w_" + std::to_string(channels) + ".png");
        ASSERT_EQ(detail::write_png_image(path, spec, codes.data()), std::string()) << channels;
        LoadOptions o;
        const LoadedImage back = detail::oiio_backend().read_image(path, o);
        EXPECT_EQ(back.channels, channels);
        EXPECT_EQ(back.stored_type, type);
        EXPECT_EQ(back.alpha_channel, spec.alpha_channel);
        EXPECT_FALSE(back.alpha_associated);
        EXPECT_EQ(back.colorspace_tag, "sRGB");
        EXPECT_TRUE(std::equal(codes.begin(), codes.end(), back.stored.begin(), back.stored.end())) << channels;
    }
    detail::PlainImageSpec linear;
    linear.width = linear.height = 4;
    linear.channels = 3;
    linear.colorspace_tag = "Linear";
    std::vector<unsigned char> px(48);
    EXPECT_EQ(detail::write_png_image(testutil::scratch("w_linear.png"), linear, px.data()), std::nullopt);
    linear.channels = 4;
    linear.colorspace_tag = "sRGB";
    linear.alpha_channel = 0;
    std::vector<unsigned char> px4(64);
    EXPECT_EQ(detail::write_png_image(testutil::scratch("w_alpha0.png"), linear, px4.data()), std::nullopt);
}

TEST(DirectRead, LazyTiffRowsAreTheStoredRows)
{
    // LoadOptions::lazy: no rows at load; each decoded band, asked for in any
    // order from several threads at once, is what the whole read stores; a
    // file cut short fails when a missing strip is asked for, in one line.
    // Float files (OIIO writes half as float too) are read at once.
    using T = OIIO::TypeDesc;
    const OiioFile files[] = {
        {"d_lazy_rgb8.tif", 301, 203, 3, T::UINT8, "zip", -1, false, "", 16, false},
        {"d_lazy_grey16.tif", 200, 131, 1, T::UINT16, "lzw", -1, false, "", 7, false},
        {"d_lazy_rgba16.tif", 40, 30, 4, T::UINT16, "none", 3, false, "", 4, false},
        {"d_lazy_float.tif", 40, 30, 3, T::FLOAT, "zip", -1, false, "", 4, false},
        {"d_lazy_one_strip.tif", 64, 9, 3, T::UINT8, "zip", -1, false, "", 64, false},
    };
    const ColorConfig colors = ColorConfig::load("");
    for (const OiioFile& f : files) {
        const std::string path = write_with_oiio(f);
        LoadOptions o;
        const LoadedImage whole = read_image(path, o);
        o.lazy = true;
        LoadedImage lazy = read_image(path, o);
        const bool is_float = f.type == T::FLOAT;
        ASSERT_EQ(bool(lazy.lazy), !is_float) << f.name;
        EXPECT_TRUE(lazy.stored.empty()) << f.name;  // float files are in `pixels`
        const ColorSpace space = choose_colorspace(whole, colors, "");
        const RowDecoder a(whole, colors, space, false, false), b(lazy, colors, space, false, false);
        // Bands of 1..5 rows, backwards on one thread and forwards on another.
        std::vector<std::thread> pool;
        std::atomic<int> mismatches{0};
        for (int direction : {-1, 1})
            pool.emplace_back([&, direction] {
                for (int64_t i = 0; i < whole.height;) {
                    const int64_t rows = std::min<int64_t>(1 + i % 5, whole.height - i);
                    const int64_t y0 = direction > 0 ? i : whole.height - i - rows;
                    Image x(whole.width, rows, whole.channels), y(whole.width, rows, whole.channels);
                    a.decode(y0, x.view(), 1);
                    b.decode(y0, y.view(), 1);
                    if (std::memcmp(x.data(), y.data(), x.size() * sizeof(float)) != 0)
                        ++mismatches;
                    i += rows;
                }
            });
        for (std::thread& t : pool)
            t.join();
        EXPECT_EQ(mismatches, 0) << f.name;
        finish_loading(lazy);
        EXPECT_FALSE(lazy.lazy);
        expect_same_image(lazy, whole, f.name);
    }

    // A file cut short is refused before any row is read: its strip table
    // names bytes past the end.
    const std::string cut_path = write_with_oiio({"d_lazy_cut.tif", 256, 256, 3, T::UINT8, "none", -1, false, "", 8, false});
    const uint64_t cut_size = std::filesystem::file_size(cut_path) / 2;
    std::filesystem::resize_file(cut_path, cut_size);
    LoadOptions o;
    o.lazy = true;
    try {
        (void)read_image(cut_path, o);
        ADD_FAILURE() << "a cut strip TIFF loaded";
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind(cut_path + ": truncated: the file has " + std::to_string(cut_size) + " bytes, strip or tile ", 0),
                  0u) << what;
    }
    // A strip whose zip data is garbled (the file whole) fails when it is asked for.
    const std::string path = write_with_oiio({"d_lazy_bad.tif", 256, 256, 3, T::UINT8, "zip", -1, false, "", 8, false});
    {
        TIFF* tif = TIFFOpen(path.c_str(), "r");
        ASSERT_TRUE(tif);
        uint64_t* offsets = nullptr;
        ASSERT_TRUE(TIFFGetField(tif, TIFFTAG_STRIPOFFSETS, &offsets));
        const uint64_t last = offsets[TIFFNumberOfStrips(tif) - 1];
        TIFFClose(tif);
        std::fstream f(path, std::ios::binary | std::ios::in | std::ios::out);
        f.seekp(std::streamoff(last + 2));
        const std::string junk(16, char(0xa5));
        f.write(junk.data(), std::streamsize(junk.size()));
    }
    const LoadedImage cut = read_image(path, o);  // the tables are whole
    ASSERT_TRUE(cut.lazy);
    const ColorConfig none = ColorConfig::load("");
    const RowDecoder d(cut, none, choose_colorspace(cut, none, ""), false, false);
    Image first(256, 8, 3);
    d.decode(0, first.view(), 1);  // the first strips are there
    Image last(256, 8, 3);
    try {
        d.decode(248, last.view(), 1);
        ADD_FAILURE() << "a missing strip decoded";
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind(path + ": strip 31 (rows 248-255) does not decode", 0), 0u) << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
}

// Read whole, a strip that does not decode fails the read, naming the first
// such strip, whatever the threads; it is not handed to OIIO's reader, which
// goes on with what it decoded (zeroed deflate data in the middle of a file).
TEST(DirectRead, DamagedStripFailsTheWholeRead)
{
    using T = OIIO::TypeDesc;
    const std::string path = write_with_oiio({"d_damaged.tif", 256, 256, 3, T::UINT8, "zip", -1, false, "", 8, false});
    const LoadedImage whole = read_image(path, [] {
        LoadOptions o;
        return o;
    }());
    ASSERT_FALSE(whole.stored.empty());
    {
        std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(std::streamoff(std::filesystem::file_size(path) / 2));
        const std::string zeros(4000, '\0');
        f.write(zeros.data(), std::streamsize(zeros.size()));
    }
    std::string first;
    for (int threads : {1, 2, 3}) {
        LoadOptions o;
        o.threads = threads;
        try {
            read_image(path, o);
            ADD_FAILURE() << "a damaged strip decoded, threads " << threads;
        } catch (const Error& e) {
            const std::string what = e.what();
            EXPECT_EQ(what.rfind(path + ": strip ", 0), 0u) << what;
            EXPECT_NE(what.find(") does not decode"), std::string::npos) << what;
            EXPECT_EQ(what.find('\n'), std::string::npos) << what;
            if (first.empty())
                first = what;
            EXPECT_EQ(what, first) << "threads " << threads;
        }
    }
}

// ReadOptions::max_bytes fails a file larger than that at float, in one line
// naming it, its size and how to raise the cap, whichever reader has it (TIFF,
// PNG, OpenEXR, and a BMP through the OIIO module), and lets a file at the cap
// through.
TEST(DirectRead, MemoryCapFailsLargerFilesBeforeReadingThem)
{
    using T = OIIO::TypeDesc;
    const OiioFile files[] = {
        {"m.tif", 40, 30, 3, T::UINT8, "zip", -1, false, "", 0, false},
        {"m.png", 40, 30, 3, T::UINT8, "", -1, false, "", 0, false},
        {"m.exr", 40, 30, 3, T::HALF, "zip", -1, false, "", 0, false},
        {"m.bmp", 40, 30, 3, T::UINT8, "", -1, false, "", 0, false},
    };
    for (const OiioFile& f : files) {
        const std::string path = write_with_oiio(f);
        LoadOptions o;
        o.max_bytes = 40 * 30 * 3 * 4;
        EXPECT_EQ(read_image(path, o).width, 40) << f.name;
        o.max_bytes -= 1;
        try {
            read_image(path, o);
            ADD_FAILURE() << f.name << " read beyond the limit";
        } catch (const Error& e) {
            const std::string what = e.what();
            EXPECT_EQ(what, path + ": 40x30 with 3 channels is 14400 bytes at float, more than the memory cap of 14399 bytes "
                            "(raise it with --max-memory or MIPKIT_MAX_MEMORY)")
                << f.name;
        }
    }
}

// The public read_stored gives the stored values OpenImageIO reads (asked
// not to premultiply), for an 8-bit PNG with straight alpha, a 16-bit TIFF and a float OpenEXR.
TEST(DirectRead, ReadStoredIsTheFilesValues)
{
    using T = OIIO::TypeDesc;
    const OiioFile files[] = {
        {"rs_rgba8.png", 129, 77, 4, T::UINT8, "", 3, true, "", 0, false},
        {"rs_rgb16.tif", 40, 31, 3, T::UINT16, "", -1, false, "", 0, false},
        {"rs_float.exr", 23, 9, 3, T::FLOAT, "", -1, false, "", 0, false},
    };
    for (const OiioFile& f : files) {
        const std::string path = write_with_oiio(f);
        const mip::StoredImage got = mip::read_stored(path, {2, 0});
        ASSERT_EQ(got.width(), f.w);
        ASSERT_EQ(got.height(), f.h);
        ASSERT_EQ(got.channels(), f.channels);
        EXPECT_EQ(got.alpha_channel(), f.alpha);
        OIIO::ImageSpec hints;  // the stored values, not premultiplied on the way
        hints.attribute("oiio:UnassociatedAlpha", 1);
        auto in = OIIO::ImageInput::open(path, &hints);
        ASSERT_TRUE(in);
        std::vector<unsigned char> want(size_t(f.w) * f.h * f.channels * f.type.size());
        ASSERT_TRUE(in->read_image(0, 0, 0, f.channels, f.type, want.data()));
        EXPECT_EQ(mip::info(got.type()).bytes, f.type.size()) << path;
        EXPECT_EQ(std::memcmp(got.values(), want.data(), want.size()), 0) << path;
    }
    EXPECT_THROW(mip::read_stored(testutil::scratch("no_such_file.png")), mip::Error);
}
