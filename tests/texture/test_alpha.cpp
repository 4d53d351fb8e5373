// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// Alpha in the pyramid: no colour bleeds from under zero alpha, coverage preserved per level.

#include "mip/texture/alpha_coverage.h"
#include "mip/core/error.h"
#include "mip/jobs/make_texture.h"
#include "job_util.h"
#include "test_util.h"

#include <Imath/half.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

using namespace mip;
using namespace jobtest;

TEST(Alpha, ColourUnderZeroAlphaNeverBleeds)
{
    // Left half: bright red at alpha 0. Right half: green at alpha 1.
    const int w = 32, h = 16;
    std::vector<unsigned char> px(size_t(w * h * 4), 0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            unsigned char* p = &px[size_t((y * w + x) * 4)];
            if (x < w / 2) {
                p[0] = 255;
                p[3] = 0;
            } else {
                p[1] = 200;
                p[3] = 255;
            }
        }
    const std::string input = scratch("bleed.png");
    write_image(input, w, h, 4, px, OIIO::TypeDesc::UINT8, 3);
    for (FilterKind f : {FilterKind::Box, FilterKind::Lanczos3, FilterKind::Gaussian}) {
        MakeTextureOptions job;
        job.input = input;
        job.output = scratch("bleed.tx");
        job.filter = f;
        make_texture(job);
        for (const Level& l : read_levels(job.output))
            for (int y = 0; y < l.h; ++y)
                for (int x = 0; x < l.w; ++x)
                    ASSERT_EQ(l.at(x, y, 0), 0.0f) << to_string(f) << " red bled at " << x << "," << y;
    }
}

TEST(Alpha, AlphaCoverageIsPreservedPerLevel)
{
    // Foliage-like: sparse opaque blobs on transparent, with soft edges.
    const int n = 128;
    std::vector<unsigned char> px(size_t(n * n * 4), 0);
    std::mt19937 rng(4);
    std::uniform_int_distribution<int> pos(0, n - 1);
    for (int blob = 0; blob < 60; ++blob) {
        const int cx = pos(rng), cy = pos(rng);
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                const double d = std::hypot(x - cx, y - cy);
                const double a = std::clamp(3.0 - d, 0.0, 1.0);
                unsigned char* p = &px[size_t((y * n + x) * 4)];
                p[1] = 180;
                p[3] = std::max<unsigned char>(p[3], (unsigned char)std::lround(a * 255));
            }
    }
    const std::string input = scratch("leaves.png");
    write_image(input, n, n, 4, px, OIIO::TypeDesc::UINT8, 3);
    auto coverages = [&](bool preserve) {
        MakeTextureOptions job;
        job.input = input;
        job.output = scratch("leaves.exr");
        job.data_type = PixelType::Float;
        if (preserve)
            job.alpha_coverage = 0.5f;
        make_texture(job);
        std::vector<std::pair<double, int>> out;
        for (const Level& l : read_levels(job.output)) {
            int hits = 0;
            for (int i = 0; i < l.w * l.h; ++i)
                hits += l.px[size_t(i * 4 + 3)] >= 0.5f;
            out.emplace_back(double(hits) / (l.w * l.h), l.w * l.h);
        }
        return out;
    };
    const auto kept = coverages(true);
    const double c0 = kept[0].first;
    for (size_t l = 1; l < kept.size(); ++l) {
        const double tolerance = std::max(0.02, 1.0 / kept[l].second);
        EXPECT_NEAR(kept[l].first, c0, tolerance + 1e-12) << "level " << l;
    }
    // Without it the density is lost at a distance (what the option is for).
    const auto lost = coverages(false);
    EXPECT_LT(lost[4].first, c0 - 0.05);
}
