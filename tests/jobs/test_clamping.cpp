// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// What is clamped when levels are stored: colour after negative lobes, never data, half's range.

#include "mip/core/error.h"
#include "mip/jobs/make_texture.h"
#include "job_util.h"
#include "test_util.h"

#include <Imath/half.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <filesystem>

using namespace mip;
using namespace jobtest;

TEST(Clamping, NegativeLobesClampedColourDataUntouchedHalfRange)
{
    // Black/white bars: lanczos3 undershoots beside every edge.
    std::vector<float> px(32 * 8 * 3, 0.0f);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 32; ++x)
            if ((x / 3) % 2)
                for (int c = 0; c < 3; ++c)
                    px[size_t((y * 32 + x) * 3 + c)] = 1.0f;
    const std::string input = scratch("bars.exr");
    write_image(input, 32, 8, 3, px, OIIO::TypeDesc::FLOAT);
    MakeTextureOptions job;
    job.input = input;
    job.output = scratch("bars_out.exr");
    job.filter = FilterKind::Lanczos3;
    const MakeTextureResult colour = make_texture(job);
    EXPECT_GT(colour.clamped, 0u);
    float lowest = 1;
    for (const Level& l : read_levels(job.output))
        for (float v : l.px)
            lowest = std::min(lowest, v);
    EXPECT_EQ(lowest, 0.0f);
    job.colorspace = "raw";
    EXPECT_EQ(make_texture(job).clamped, 0u);
    lowest = 1;
    for (const Level& l : read_levels(job.output))
        for (float v : l.px)
            lowest = std::min(lowest, v);
    EXPECT_LT(lowest, -0.01f);

    // Half outputs clamp to the largest finite half, counted.
    std::vector<float> big(4 * 4 * 3, 1e6f);
    write_image(scratch("big.exr"), 4, 4, 3, big, OIIO::TypeDesc::FLOAT);
    MakeTextureOptions half_job;
    half_job.input = scratch("big.exr");
    half_job.output = scratch("big_out.exr");
    half_job.data_type = PixelType::Half;
    const MakeTextureResult hr = make_texture(half_job);
    EXPECT_EQ(hr.clamped, (16u + 4u + 1u) * 3u);
    for (const Level& l : read_levels(half_job.output))
        for (float v : l.px)
            EXPECT_EQ(v, 65504.0f);

    // The same into a half TIFF, whose tiles are clamped and counted by the
    // threads that compress them (16x16 tiles, so 40x24 ends in a partial
    // column and row of them): every value of every level, once.
    std::vector<float> wide(40 * 24 * 3, 1e6f);
    write_image(scratch("wide_big.exr"), 40, 24, 3, wide, OIIO::TypeDesc::FLOAT);
    for (int threads : {1, 3}) {
        MakeTextureOptions tiff_job;
        tiff_job.input = scratch("wide_big.exr");
        tiff_job.output = scratch("wide_big.tx");
        tiff_job.data_type = PixelType::Half;
        tiff_job.tile_width = tiff_job.tile_height = 16;
        tiff_job.threads = threads;
        uint64_t texels = 0;
        for (int64_t w = 40, h = 24;; w = std::max<int64_t>(1, w / 2), h = std::max<int64_t>(1, h / 2)) {
            texels += uint64_t(w * h);
            if (w == 1 && h == 1)
                break;
        }
        EXPECT_EQ(make_texture(tiff_job).clamped, texels * 3u) << threads << " threads";
        for (const Level& l : read_levels(tiff_job.output))
            for (float v : l.px)
                EXPECT_EQ(v, 65504.0f);
    }
}
