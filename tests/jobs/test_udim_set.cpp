// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// UDIM sets through the job (mkmip 'tex.<UDIM>.png'): the tiles' files hold
// the levels of the one image they were cut from; OpenImageIO's
// TextureSystem resolves <UDIM> and reads every tile; update mode re-makes a
// changed tile and the tiles its texels reach, and only those.

#include "mip/core/error.h"
#include "mip/jobs/udim_set.h"
#include "mip/texture/pyramid.h"
#include "mip/texture/udim.h"
#include "job_util.h"
#include "test_util.h"

#include <OpenImageIO/texture.h>
#include <OpenImageIO/ustring.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace mip;
using namespace jobtest;

namespace {

// A whole image of cols x 1 tiles of t x t, and its tiles as files
// DIR/tex.100N.exr (float), cut from it.
std::vector<float> write_set(const std::string& dir, int cols, int t, int channels, uint32_t seed)
{
    fs::remove_all(dir);
    fs::create_directories(dir);
    const Image whole = testutil::random_image(cols * t, t, channels, seed, 0.0f, 2.0f);
    std::vector<float> px(whole.data(), whole.data() + whole.size());
    write_image(dir + "/whole.exr", cols * t, t, channels, px, OIIO::TypeDesc::FLOAT);
    for (int u = 0; u < cols; ++u) {
        std::vector<float> tile(size_t(t * t * channels));
        for (int y = 0; y < t; ++y)
            for (int x = 0; x < t * channels; ++x)
                tile[size_t(y * t * channels + x)] = px[size_t(y * cols * t * channels + u * t * channels + x)];
        write_image(dir + "/tex." + std::to_string(1001 + u) + ".exr", t, t, channels, tile, OIIO::TypeDesc::FLOAT);
    }
    return px;
}

MakeTextureOptions float_job(FilterKind filter)
{
    MakeTextureOptions job;
    job.filter = filter;
    job.data_type = PixelType::Float;
    return job;
}

}  // namespace

TEST(UdimSet, TheTilesHoldTheWholeImagesLevels)
{
    // 3 tiles of 64x64 cut from a 192x64 image: every level of every tile's
    // file equals the same region of the whole image's file within 1e-6;
    // converted one by one they differ along the shared edges.
    const std::string dir = scratch("udim_whole");
    const int cols = 3, t = 64;
    write_set(dir, cols, t, 3, 11);
    for (FilterKind filter : {FilterKind::Lanczos3, FilterKind::Mitchell}) {
        MakeTextureOptions whole = float_job(filter);
        whole.input = dir + "/whole.exr";
        whole.output = dir + "/whole_out.exr";
        make_texture(whole);
        const std::vector<Level> reference = read_levels(whole.output);
        const std::vector<MakeTextureOptions> jobs =
            udim_set_jobs({dir + "/tex.<UDIM>.exr"}, dir + "/out/tex.<UDIM>.exr", "", float_job(filter));
        ASSERT_EQ(jobs.size(), size_t(cols));
        const BatchResult set = make_udim_set(jobs, 2);
        for (int u = 0; u < cols; ++u) {
            ASSERT_EQ(set.errors[size_t(u)], "");
            const std::vector<Level> levels = read_levels(jobs[size_t(u)].output);
            ASSERT_EQ(levels.size(), level_sizes(t, t).size());
            MakeTextureOptions alone = float_job(filter);
            alone.input = jobs[size_t(u)].input;
            alone.output = dir + "/alone.exr";
            make_texture(alone);
            const std::vector<Level> apart = read_levels(alone.output);
            double seam = 0;
            for (size_t k = 0; k < levels.size(); ++k) {
                const Level& level = levels[k];
                const Level& big = reference[k];
                double worst = 0;
                for (int y = 0; y < level.h; ++y)
                    for (int x = 0; x < level.w; ++x)
                        for (int c = 0; c < 3; ++c) {
                            worst = std::max(worst, double(std::abs(level.at(x, y, c) - big.at(u * level.w + x, y, c))));
                            seam = std::max(seam, double(std::abs(apart[k].at(x, y, c) - big.at(u * level.w + x, y, c))));
                        }
                EXPECT_LT(worst, 1e-6) << to_string(filter) << " tile " << 1001 + u << " level " << k;
            }
            EXPECT_GT(seam, 1e-3) << to_string(filter) << " tile " << 1001 + u;
        }
    }
}

TEST(UdimSet, TextureSystemResolvesTheSet)
{
    // tex.<UDIM>.tx: s in [u, u + 1) is tile 1001 + u; closest lookups at
    // level 0 give each tile's texels, and a footprint as big as a tile its
    // 1x1 level.
    const std::string dir = scratch("udim_ts");
    const int cols = 2, t = 32;
    write_set(dir, cols, t, 1, 5);
    const std::vector<MakeTextureOptions> jobs =
        udim_set_jobs({dir + "/tex.<UDIM>.exr"}, dir + "/out/", "", float_job(FilterKind::Lanczos3));
    const BatchResult set = make_udim_set(jobs);
    OIIO::TextureSystem* ts = OIIO::TextureSystem::create(false);
    const OIIO::ustring pattern(dir + "/out/tex.<UDIM>.tx");
    for (int u = 0; u < cols; ++u) {
        ASSERT_EQ(set.errors[size_t(u)], "");
        const std::vector<Level> levels = read_levels(jobs[size_t(u)].output);
        OIIO::TextureOpt opt;
        opt.interpmode = OIIO::TextureOpt::InterpClosest;
        opt.mipmode = OIIO::TextureOpt::MipModeNoMIP;
        for (auto [x, y] : std::vector<std::pair<int, int>>{{0, 0}, {31, 31}, {7, 20}}) {
            float value = -1;
            ASSERT_TRUE(ts->texture(pattern, opt, float(u) + (float(x) + 0.5f) / float(t), (float(y) + 0.5f) / float(t), 0, 0, 0, 0, 1, &value))
                << ts->geterror();
            EXPECT_EQ(value, levels[0].at(x, y, 0)) << "tile " << 1001 + u;
        }
        OIIO::TextureOpt wide;
        wide.mipmode = OIIO::TextureOpt::MipModeOneLevel;
        float coarse = -1;
        ASSERT_TRUE(ts->texture(pattern, wide, float(u) + 0.5f, 0.5f, 4.0f, 0, 0, 4.0f, 1, &coarse));
        EXPECT_NEAR(coarse, levels.back().at(0, 0, 0), 1e-6) << "tile " << 1001 + u;
    }
    OIIO::TextureSystem::destroy(ts);
}

TEST(UdimSet, UpdateRemakesAChangedTileAndTheTilesItReaches)
{
    // Ten tiles of 64x64 in a row. Change 1001: update mode re-makes the tiles
    // within udim_reach of it (box: none but itself) and finds the others up
    // to date; their dependencies name the tiles they read.
    for (FilterKind filter : {FilterKind::Lanczos3, FilterKind::Box}) {
        const std::string dir = scratch("udim_update");
        write_set(dir, 10, 64, 1, 21);
        MakeTextureOptions base = float_job(filter);
        base.update = true;
        const std::vector<MakeTextureOptions> jobs = udim_set_jobs({dir + "/tex.<UDIM>.exr"}, dir + "/out/", "", base);
        ASSERT_EQ(jobs.size(), 10u);
        BatchResult first = make_udim_set(jobs);
        PyramidOptions pyramid;
        pyramid.filter = filter;
        const int reach = udim_reach(64, 64, pyramid).columns;
        if (filter == FilterKind::Box)
            EXPECT_EQ(reach, 0);
        else
            EXPECT_GT(reach, 0);
        EXPECT_EQ(first.results[5].dependencies.size(), size_t(1 + std::min(reach, 5) + std::min(reach, 4)));
        // The same inputs: all up to date.
        for (const MakeTextureResult& r : make_udim_set(jobs).results)
            EXPECT_TRUE(r.skipped);
        std::vector<float> tile(64 * 64, 0.25f);
        write_image(dir + "/tex.1001.exr", 64, 64, 1, tile, OIIO::TypeDesc::FLOAT);
        const BatchResult again = make_udim_set(jobs);
        for (int u = 0; u < 10; ++u) {
            ASSERT_EQ(again.errors[size_t(u)], "");
            EXPECT_EQ(again.results[size_t(u)].skipped, u > reach) << to_string(filter) << " tile " << 1001 + u;
        }
    }
}

TEST(UdimSet, WhatASetCannotBe)
{
    const std::string dir = scratch("udim_bad");
    write_set(dir, 2, 16, 3, 1);
    MakeTextureOptions env;
    env.envlatl = true;
    EXPECT_THROW(udim_set_jobs({dir + "/tex.<UDIM>.exr"}, dir + "/out/", "", env), UsageError);
    EXPECT_THROW(udim_set_jobs({dir + "/whole.exr"}, dir + "/out/", "", {}), UsageError);  // no number
    EXPECT_THROW(udim_set_jobs({dir + "/tex.<UDIM>.exr", dir + "/tex.1001.exr"}, dir + "/out/", "", {}), UsageError);
    EXPECT_THROW(udim_set_jobs({dir + "/none.<UDIM>.exr"}, dir + "/out/", "", {}), Error);
    // Tiles of two sizes: every tile fails with the one message, nothing written.
    write_image(dir + "/tex.1002.exr", 8, 16, 3, std::vector<float>(8 * 16 * 3, 1.0f), OIIO::TypeDesc::FLOAT);
    const std::vector<MakeTextureOptions> jobs = udim_set_jobs({dir + "/tex.<UDIM>.exr"}, dir + "/out/", "", {});
    const BatchResult set = make_udim_set(jobs);
    ASSERT_EQ(set.errors.size(), 2u);
    EXPECT_NE(set.errors[0].find("one size"), std::string::npos) << set.errors[0];
    EXPECT_EQ(set.errors[0], set.errors[1]);
    EXPECT_FALSE(fs::exists(jobs[0].output));
}
