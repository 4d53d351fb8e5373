// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// The direct OpenEXR reader gives exactly OpenImageIO's values (read_image with
// one thread goes through OIIO, with two through OpenEXR when the file allows),
// in OIIO's channel order, and declines the files it does not take.

#include "internal/exr_reader.h"
#include "mip/image_io.h"
#include "test_util.h"

#include <Imath/half.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <random>

using namespace mip;

namespace {

std::string write_exr(const std::string& name, int w, int h, const std::vector<std::string>& channels,
                      OIIO::TypeDesc type, const std::string& compression, int x0 = 0)
{
    const std::string path = testutil::scratch(name);
    OIIO::ImageSpec spec(w, h, int(channels.size()), type);
    spec.channelnames = channels;
    spec.x = x0;
    spec.full_x = x0;
    spec.attribute("compression", compression);
    std::vector<float> px(size_t(w) * size_t(h) * channels.size());
    std::mt19937 rng(uint32_t(w + h));
    std::uniform_real_distribution<float> u(-1.0f, 4.0f);
    for (float& v : px)
        v = u(rng);
    testutil::write_oiio_image(path, spec, px);
    return path;
}

}  // namespace

TEST(ExrReader, SameValuesAsOpenImageIO)
{
    struct Case {
        const char* name;
        std::vector<std::string> channels;
        OIIO::TypeDesc type;
        const char* compression;
        bool taken;
        int x0;
    };
    const Case cases[] = {
        {"e_rgba_zip.exr", {"R", "G", "B", "A"}, OIIO::TypeDesc::HALF, "zip", true, 0},
        {"e_rgb_piz.exr", {"R", "G", "B"}, OIIO::TypeDesc::HALF, "piz", true, 0},
        {"e_y_none.exr", {"Y"}, OIIO::TypeDesc::HALF, "none", true, 0},
        {"e_layers.exr", {"diffuse.R", "diffuse.G", "diffuse.B", "Z"}, OIIO::TypeDesc::HALF, "zips", true, 0},
        {"e_float.exr", {"R", "G", "B"}, OIIO::TypeDesc::FLOAT, "zip", true, 0},
        {"e_offset.exr", {"R", "G", "B"}, OIIO::TypeDesc::HALF, "zip", false, 5},
    };
    for (const Case& c : cases) {
        const int w = 131, h = 77;
        const std::string path = write_exr(c.name, w, h, c.channels, c.type, c.compression, c.x0);
        // OIIO's view: its channel order, its values.
        auto in = OIIO::ImageInput::open(path);
        ASSERT_TRUE(in) << c.name;
        const OIIO::ImageSpec spec = in->spec();
        std::vector<unsigned char> oiio(spec.image_bytes(true));
        ASSERT_TRUE(in->read_image(0, 0, 0, spec.nchannels, spec.format, oiio.data())) << c.name;
        std::vector<unsigned char> direct(oiio.size());
        EXPECT_EQ(detail::read_exr_pixels(path, spec.width, spec.height, spec.channelnames,
                                          spec.format == OIIO::TypeDesc::HALF, direct.data(), 2),
                  c.taken)
            << c.name;
        if (c.taken) {
            EXPECT_TRUE(direct == oiio) << c.name;
        }
        // Through libmip: the same stored values and digest for 1 and 2 threads.
        ReadOptions serial, parallel;
        serial.keep_stored = parallel.keep_stored = true;
        serial.threads = 1;
        parallel.threads = 2;
        const LoadedImage a = load_stored(path, serial);
        const LoadedImage b = load_stored(path, parallel);
        EXPECT_TRUE(a.stored == b.stored) << c.name;
        EXPECT_EQ(a.content.hex(), b.content.hex()) << c.name;
        ReadOptions f1, f2;
        f1.threads = 1;
        f2.threads = 2;
        const LoadedImage fa = read_image(path, f1), fb = read_image(path, f2);
        ASSERT_EQ(fa.pixels.size(), fb.pixels.size());
        EXPECT_TRUE(std::equal(fa.pixels.data(), fa.pixels.data() + fa.pixels.size(), fb.pixels.data())) << c.name;
    }
}
