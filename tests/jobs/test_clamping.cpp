// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// What is clamped when levels are stored: colour after negative lobes, never data, half's range.

#include "mip/core/error.h"
#include "jobs/job_tuning.h"
#include "mip/jobs/make_texture.h"
#include "job_util.h"
#include "test_util.h"

#include <Imath/half.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cstring>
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

TEST(Clamping, FloatOutputsKeepLevel0AndFloorCoarserLevelsAtTheInputsMinimum)
{
    // Scene-linear values with negatives and highlights, as a graded plate has.
    const int w = 67, h = 45;
    std::vector<float> px(size_t(w * h * 3));
    uint32_t state = 12345;
    float low = 0;
    for (float& v : px) {
        state = state * 1664525u + 1013904223u;
        const float u = float(state >> 8) / float(1 << 24);
        v = u < 0.1f ? -0.02f * u : (u > 0.95f ? 40.0f * u : u);
        low = std::min(low, v);
    }
    ASSERT_LT(low, -0.0015f);
    const std::string input = scratch("plate.exr");
    write_image(input, w, h, 3, px, OIIO::TypeDesc::FLOAT);
    for (const char* out : {"plate_out.exr", "plate_out.tx"})
        for (int64_t stream : {int64_t(-1), int64_t(0)}) {  // held in memory, and streamed
            MakeTextureOptions job;
            job.input = input;
            job.output = scratch(out);
            job.filter = FilterKind::Lanczos3;
            detail::make_texture(job, {stream});
            const std::vector<Level> levels = read_levels(job.output);
            ASSERT_GT(levels.size(), 3u);
            ASSERT_EQ(levels[0].px.size(), px.size());
            EXPECT_EQ(std::memcmp(levels[0].px.data(), px.data(), px.size() * sizeof(float)), 0)
                << out << ": level 0 is not the input, bit for bit";
            float coarse_low = 0;
            for (size_t i = 1; i < levels.size(); ++i)
                for (float v : levels[i].px)
                    coarse_low = std::min(coarse_low, v);
            EXPECT_GE(coarse_low, low) << out;
            EXPECT_EQ(coarse_low, low) << out << ": lanczos3 rings below the input's minimum, clamped there";
        }
    // Half outputs too: level 0 is the input rounded to half, negatives kept.
    MakeTextureOptions half_job;
    half_job.input = input;
    half_job.output = scratch("plate_half.exr");
    half_job.data_type = PixelType::Half;
    make_texture(half_job);
    const std::vector<Level> halves = read_levels(half_job.output);
    for (size_t i = 0; i < px.size(); ++i)
        ASSERT_EQ(halves[0].px[i], float(Imath::half(px[i]))) << i;
    // Integer outputs clamp as before.
    MakeTextureOptions int_job = half_job;
    int_job.output = scratch("plate_u16.tx");
    int_job.data_type = PixelType::UInt16;
    int_job.filter = FilterKind::Lanczos3;
    EXPECT_GT(make_texture(int_job).clamped, 0u);
}
