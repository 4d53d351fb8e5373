// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// Highlight compensation (mkmip --hicomp): OpenImageIO's range curve, and the
// ring a negative-lobe filter leaves around an HDR highlight with and without
// it (printed for the man page).

#include "mip/texture/highlights.h"
#include "mip/texture/pyramid.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

using namespace mip;

TEST(Highlights, TheCurveIsOpenImageIOsRangecompress)
{
    // Against ImageBufAlgo::rangecompress and rangeexpand (float), and each
    // the other's inverse (double).
    const std::vector<float> xs{0.0f, 0.05f, -0.1f, 0.18f, 0.2f, 1.0f, -3.5f, 10.0f, 1e4f, 6.5e4f, 1e20f};
    OIIO::ImageBuf buf(OIIO::ImageSpec(int(xs.size()), 1, 1, OIIO::TypeDesc::FLOAT));
    for (int i = 0; i < int(xs.size()); ++i)
        buf.setpixel(i, 0, &xs[size_t(i)]);
    const OIIO::ImageBuf compressed = OIIO::ImageBufAlgo::rangecompress(buf);
    const OIIO::ImageBuf expanded = OIIO::ImageBufAlgo::rangeexpand(compressed);
    for (int i = 0; i < int(xs.size()); ++i) {
        const double x = xs[size_t(i)];
        float theirs = 0, back = 0;
        compressed.getpixel(i, 0, &theirs);
        expanded.getpixel(i, 0, &back);
        EXPECT_NEAR(range_compress(x), theirs, 1e-6 * std::max(1.0, std::abs(double(theirs)))) << x;
        // (Just above the knee the float coefficients' curve starts 3e-8
        // below it, where expanding is the identity.)
        if (std::abs(x) < 0.18 || std::abs(x) > 0.1801) {
            EXPECT_NEAR(range_expand(range_compress(x)), x, 1e-9 * std::max(1.0, std::abs(x))) << x;
        }
        EXPECT_NEAR(range_expand(theirs), back, 1e-5 * std::max(1.0, std::abs(double(back)))) << x;
    }
    // Continuous at the knee, and monotone.
    EXPECT_NEAR(range_compress(0.18 + 1e-12), 0.18, 1e-7);
    EXPECT_LT(range_compress(100.0), range_compress(101.0));
}

namespace {

// A sky of 1 with a 4x4 sun of 10^4 near the middle; RGB and an alpha of 0.5.
Image sun_image(int n)
{
    Image image(n, n, 4);
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            const bool sun = x >= n / 2 - 2 && x < n / 2 + 2 && y >= n / 2 - 2 && y < n / 2 + 2;
            for (int c = 0; c < 3; ++c)
                image.at(x, y, c) = sun ? 1e4f : 1.0f;
            image.at(x, y, 3) = 0.5f;
        }
    return image;
}

struct Ring {
    double below = 0;  // the most the sky falls below 1, as a fraction of it
    double above = 0;  // the most it rises above, beyond the sun's own texels
};

// Over the texels of a level at least one of its texels from the sun.
Ring ring_of(const Image& level, int n)
{
    Ring r;
    const double scale = double(level.width()) / n, centre = n / 2.0 * scale;
    for (int64_t y = 0; y < level.height(); ++y)
        for (int64_t x = 0; x < level.width(); ++x) {
            const double dx = std::abs(double(x) + 0.5 - centre) - 2 * scale;
            const double dy = std::abs(double(y) + 0.5 - centre) - 2 * scale;
            if (std::max(dx, dy) < 1)
                continue;
            const double v = level.at(x, y, 0);
            r.below = std::max(r.below, 1 - v);
            r.above = std::max(r.above, v - 1);
        }
    return r;
}

}  // namespace

TEST(Highlights, HicompRemovesTheRingAroundASun)
{
    const int n = 256;
    for (FilterKind filter : {FilterKind::Lanczos3, FilterKind::CatmullRom, FilterKind::Mitchell}) {
        PyramidOptions plain;
        plain.filter = filter;
        plain.alpha_channel = 3;
        PyramidOptions hicomp = plain;
        hicomp.highlight_compensation = true;
        const std::vector<Image> a = build_pyramid(sun_image(n), plain), b = build_pyramid(sun_image(n), hicomp);
        ASSERT_EQ(a.size(), b.size());
        const double mean = 1 + 16 * (1e4 - 1) / (n * n);
        for (size_t l = 1; l + 3 < a.size(); ++l) {
            const Ring ra = ring_of(a[l], n), rb = ring_of(b[l], n);
            std::printf("%s level %zu (%lldx%lld): sky below 1 by %.3g, above by %.3g; with --hicomp %.3g, %.3g\n",
                        std::string(to_string(filter)).c_str(), l, (long long)a[l].width(), (long long)a[l].height(),
                        ra.below, ra.above, rb.below, rb.above);
            // The plain filter rings to far below black; compressed, it rings
            // by a fraction of the sky.
            EXPECT_GT(std::max(ra.below, ra.above), 1.0) << to_string(filter) << " level " << l;
            EXPECT_LT(std::max(rb.below, rb.above), std::max(ra.below, ra.above) / 20) << to_string(filter) << " " << l;
            // Alpha is not compressed: a constant stays itself.
            EXPECT_NEAR(b[l].at(0, 0, 3), 0.5f, 1e-6);
        }
        // The price: the sun's energy. Without, the 1x1 level keeps the mean
        // (within the filter's ringing); with, far less.
        std::printf("%s 1x1: mean %.4g; plain %.4g, --hicomp %.4g\n", std::string(to_string(filter)).c_str(), mean,
                    double(a.back().at(0, 0, 0)), double(b.back().at(0, 0, 0)));
        EXPECT_LT(b.back().at(0, 0, 0), 0.9 * mean);
    }
}

TEST(Highlights, AConstantImageStaysItself)
{
    // Weights sum to one, so compressing and expanding a constant gives it back.
    Image image(37, 20, 3);
    for (int64_t i = 0; i < int64_t(image.size()); ++i)
        image.data()[i] = 7.25f;
    PyramidOptions options;
    options.filter = FilterKind::Lanczos3;
    options.highlight_compensation = true;
    for (const Image& level : build_pyramid(std::move(image), options))
        for (int64_t i = 0; i < int64_t(level.size()); ++i)
            ASSERT_NEAR(level.data()[i], 7.25f, 1e-5);
}
