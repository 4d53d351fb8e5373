// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// Normal maps stay unit length in every level.

#include "mip/core/error.h"
#include "mip/jobs/make_texture.h"
#include "job_util.h"
#include "test_util.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

using namespace mip;
using namespace jobtest;

TEST(NormalMap, NormalMapsStayUnitLength)
{
    const int n = 64;
    std::mt19937 rng(8);
    std::normal_distribution<float> g;
    std::vector<unsigned char> px8(size_t(n * n * 3));
    std::vector<float> pxf(size_t(n * n * 3));
    for (int i = 0; i < n * n; ++i) {
        float v[3] = {g(rng), g(rng), std::abs(g(rng)) + 0.3f};
        const float len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        for (int c = 0; c < 3; ++c) {
            pxf[size_t(i * 3 + c)] = v[c] / len;
            px8[size_t(i * 3 + c)] = (unsigned char)std::lround((v[c] / len + 1) * 0.5f * 255);
        }
    }
    write_image(scratch("normals.png"), n, n, 3, px8, OIIO::TypeDesc::UINT8);
    write_image(scratch("normals.exr"), n, n, 3, pxf, OIIO::TypeDesc::FLOAT);
    for (auto [input, integer] : {std::pair{scratch("normals.png"), true}, std::pair{scratch("normals.exr"), false}}) {
        MakeTextureOptions job;
        job.input = input;
        job.output = scratch(integer ? "n8.tx" : "nf.exr");
        job.normal_map = true;
        job.filter = FilterKind::Lanczos3;
        make_texture(job);
        const auto levels = read_levels(job.output);
        ASSERT_EQ(levels.size(), 7u);
        double worst = 0;
        for (const Level& l : levels)
            for (int i = 0; i < l.w * l.h; ++i) {
                double len2 = 0;
                for (int c = 0; c < 3; ++c) {
                    const double v = integer ? 2.0 * l.px[size_t(i * 3 + c)] - 1.0 : l.px[size_t(i * 3 + c)];
                    len2 += v * v;
                }
                worst = std::max(worst, std::abs(std::sqrt(len2) - 1.0));
            }
        EXPECT_LT(worst, integer ? 0.01 : 1e-5) << input;
        // As colour (raw, not renormalised), averaged vectors shrink.
        MakeTextureOptions plain = job;
        plain.normal_map = false;
        plain.colorspace = "raw";
        make_texture(plain);
        const Level top = read_levels(plain.output).back();
        double len2 = 0;
        for (int c = 0; c < 3; ++c) {
            const double v = integer ? 2.0 * top.px[size_t(c)] - 1.0 : top.px[size_t(c)];
            len2 += v * v;
        }
        EXPECT_LT(std::sqrt(len2), 0.9);
    }
}
