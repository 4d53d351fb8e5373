// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// The parallel libtiff strip reader gives exactly the bytes OpenImageIO's reader
// gives (read_image with one thread goes through OIIO, with two through the
// strip reader when the layout allows), for the layouts it takes, and layouts it
// does not take still read correctly.

#include "internal/tiff_strips.h"
#include "mip/error.h"
#include "mip/image_io.h"
#include "test_util.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <random>

using namespace mip;

namespace {

// A w x h TIFF with `channels` samples of `type`, random content with some
// smooth areas (so predictors matter), written by OIIO with these attributes.
std::string write_tiff(const std::string& name, int w, int h, int channels, OIIO::TypeDesc type,
                       const std::string& compression, int rows_per_strip, bool alpha)
{
    const std::string path = testutil::scratch(name);
    OIIO::ImageSpec spec(w, h, channels, type);
    spec.attribute("compression", compression);
    if (rows_per_strip > 0)
        spec.attribute("tiff:RowsPerStrip", rows_per_strip);
    if (alpha)
        spec.alpha_channel = channels - 1;
    std::vector<float> px(size_t(w) * size_t(h) * size_t(channels));
    std::mt19937 rng(uint32_t(w * 7 + channels));
    std::uniform_real_distribution<float> noise(0.0f, 1.0f);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < channels; ++c)
                px[(size_t(y) * size_t(w) + size_t(x)) * size_t(channels) + size_t(c)] =
                    x < w / 2 ? float(x + y + c) / float(w + h + channels) : noise(rng);
    testutil::write_oiio_image(path, spec, px);
    return path;
}

}  // namespace

TEST(TiffStrips, SameBytesAsOpenImageIO)
{
    struct Case {
        const char* name;
        int w, h, channels;
        OIIO::TypeDesc type;
        const char* compression;
        int rows_per_strip;
        bool alpha;
    };
    const Case cases[] = {
        {"s_zip_rgb8.tif", 301, 203, 3, OIIO::TypeDesc::UINT8, "zip", 0, false},
        {"s_zip_rgba8.tif", 129, 77, 4, OIIO::TypeDesc::UINT8, "zip", 16, true},
        {"s_lzw_grey16.tif", 200, 131, 1, OIIO::TypeDesc::UINT16, "lzw", 7, false},
        {"s_none_rgb16.tif", 64, 65, 3, OIIO::TypeDesc::UINT16, "none", 0, false},
        {"s_packbits_ga8.tif", 90, 33, 2, OIIO::TypeDesc::UINT8, "packbits", 1, true},
        {"s_zip_1xN.tif", 1, 97, 3, OIIO::TypeDesc::UINT8, "zip", 5, false},
        {"s_zip_float.tif", 40, 30, 3, OIIO::TypeDesc::FLOAT, "zip", 0, false},  // not taken: float
    };
    for (const Case& c : cases) {
        const std::string path = write_tiff(c.name, c.w, c.h, c.channels, c.type, c.compression, c.rows_per_strip,
                                            c.alpha);
        ReadOptions serial, parallel;
        serial.keep_stored = parallel.keep_stored = true;
        serial.threads = 1;
        parallel.threads = 2;
        const LoadedImage a = load_stored(path, serial);
        const LoadedImage b = load_stored(path, parallel);
        ASSERT_EQ(a.stored.size(), b.stored.size()) << c.name;
        EXPECT_TRUE(a.stored == b.stored) << c.name;
        EXPECT_EQ(a.content.hex(), b.content.hex()) << c.name;
        // The strip reader itself takes every integer case and decodes OIIO's bytes.
        const bool integer = c.type != OIIO::TypeDesc::FLOAT;
        std::vector<unsigned char> direct(size_t(c.w) * size_t(c.h) * size_t(c.channels) * c.type.size());
        EXPECT_EQ(detail::read_tiff_strips(path, c.w, c.h, c.channels, int(c.type.size()), direct.data(), 2), integer)
            << c.name;
        if (integer) {
            EXPECT_TRUE(direct == a.stored) << c.name;
        }
    }
}

TEST(TiffStrips, TruncatedFileIsStillAnError)
{
    const std::string path = write_tiff("s_truncated.tif", 256, 256, 3, OIIO::TypeDesc::UINT8, "none", 8, false);
    std::filesystem::resize_file(path, std::filesystem::file_size(path) / 2);
    ReadOptions o;
    o.keep_stored = true;
    o.threads = 2;
    EXPECT_THROW(load_stored(path, o), Error);
}
