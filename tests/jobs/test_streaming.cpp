// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// Tiny and skinny inputs, and level 0 streamed from its stored values: the same bytes as in memory.

#include "mip/core/error.h"
#include "jobs/job_tuning.h"
#include "mip/jobs/make_texture.h"
#include "mip/core/nonfinite.h"
#include "job_util.h"
#include "test_util.h"

#include <Imath/half.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <limits>
#include <optional>
#include <random>

using namespace mip;
using namespace jobtest;

TEST(Streaming, TinyAndSkinnyInputs)
{
    write_image(scratch("one.exr"), 1, 1, 3, std::vector<float>{0.1f, 0.2f, 0.3f}, OIIO::TypeDesc::FLOAT);
    MakeTextureOptions job;
    job.input = scratch("one.exr");
    job.output = scratch("one.tx");
    EXPECT_EQ(make_texture(job).level_sizes.size(), 1u);
    std::vector<float> strip(1 * 37 * 3, 0.5f);
    write_image(scratch("strip.exr"), 1, 37, 3, strip, OIIO::TypeDesc::FLOAT);
    job.input = scratch("strip.exr");
    job.output = scratch("strip.exr.tx");
    const auto sizes = make_texture(job).level_sizes;
    ASSERT_EQ(sizes.size(), 6u);  // 37 18 9 4 2 1
    EXPECT_EQ(sizes.back(), std::make_pair(int64_t(1), int64_t(1)));
}

namespace {

// The job in memory and streamed from its stored values (JobTuning::stream_above_bytes
// -1 and 0): the same file, levels, clamp and replacement counts and hash.
void expect_streamed_same(MakeTextureOptions job, const std::string& ext, const std::string& what)
{
    // Named after the test: ctest runs the tests of this file at once.
    const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    job.output = scratch(test + "_mem" + ext);
    const MakeTextureResult mem = detail::make_texture(job, {-1});
    const std::string in_memory = job.output;
    job.output = scratch(test + "_str" + ext);
    const MakeTextureResult str = detail::make_texture(job, {0});
    ASSERT_EQ(testutil::read_file(in_memory), testutil::read_file(job.output)) << what;
    EXPECT_EQ(mem.level_sizes, str.level_sizes) << what;
    EXPECT_EQ(mem.clamped, str.clamped) << what;
    EXPECT_EQ(mem.replaced, str.replaced) << what;
    EXPECT_EQ(mem.hash, str.hash) << what;
}

}  // namespace

TEST(Streaming, StreamingLevelZeroWritesTheSameBytes)
{
    // A half RGBA EXR with HDR values and straight-alpha PNGs of odd sizes.
    const int w = 97, h = 61;
    std::vector<float> px(size_t(w * h * 4));
    std::mt19937 rng(12);
    std::uniform_real_distribution<float> u(0.0f, 3.0f);
    for (size_t i = 0; i < px.size(); ++i)
        px[i] = (i % 4 == 3) ? std::min(1.0f, u(rng) / 2) : u(rng);
    px[777] = std::numeric_limits<float>::quiet_NaN();
    const std::string hdr = scratch("stream.exr");
    write_image(hdr, w, h, 4, px, OIIO::TypeDesc::HALF, 3);
    const std::vector<std::string> inputs{testutil::data_dir() + "/photo_500.png",
                                          testutil::data_dir() + "/cutout_301x203.png", hdr};
    int compared = 0;
    for (const std::string& input : inputs)
        for (FilterKind f : {FilterKind::Box, FilterKind::Lanczos3, FilterKind::Kaiser})
            for (WrapMode wrap : {WrapMode::Periodic, WrapMode::Black, WrapMode::Mirror})
                for (const char* ext : {".tx", ".exr"}) {
                    MakeTextureOptions job;
                    job.input = input;
                    job.filter = f;
                    job.wrap_s = wrap;
                    job.wrap_t = WrapMode::Clamp;
                    job.nan = NanPolicy::Black;
                    job.tile_width = 32;
                    job.tile_height = 16;
                    expect_streamed_same(job, ext,
                                         input + " " + std::string(to_string(f)) + " " +
                                             std::string(to_string(wrap)) + " " + ext);
                    ++compared;
                }
    EXPECT_EQ(compared, 54);
    // Streaming fails on NaN like the in-memory path, naming the same position.
    MakeTextureOptions strict;
    strict.input = hdr;
    strict.output = scratch("strict.exr");
    std::string streamed, in_memory;
    try {
        detail::make_texture(strict, {0});
    } catch (const Error& e) {
        streamed = e.what();
    }
    try {
        detail::make_texture(strict, {-1});
    } catch (const Error& e) {
        in_memory = e.what();
    }
    EXPECT_FALSE(streamed.empty());
    EXPECT_EQ(streamed, in_memory);
    EXPECT_FALSE(fs::exists(strict.output));
}

TEST(Streaming, StreamingReleasesRowsWithoutChangingBytes)
{
    // Wide enough that level 1 is filtered in several bands, so the stored rows
    // are released as the pass moves down; periodic and mirror wraps make the
    // first rows needed again at the bottom. 8-bit and half inputs; an odd height.
    const int w = 4096, h = 1203;
    std::vector<uint8_t> codes(size_t(w) * size_t(h));
    std::vector<Imath::half> halves(codes.size());
    std::mt19937 rng(5);
    std::uniform_int_distribution<int> u(0, 255);
    for (size_t i = 0; i < codes.size(); ++i) {
        codes[i] = uint8_t(u(rng));
        halves[i] = Imath::half(float(codes[i]) / 64.0f);
    }
    write_image(scratch("wide8.png"), w, h, 1, codes, OIIO::TypeDesc::UINT8);
    write_image(scratch("wide16.exr"), w, h, 1, halves, OIIO::TypeDesc::HALF);
    // A strip TIFF is read lazily by the streamed pass, a tile band at a time,
    // and hashed as its tiles are written: the same bytes and the same key
    // (mipkit:hash) for tile heights across strips, on any number of threads.
    write_image(scratch("wide8.tif"), w, h, 1, codes, OIIO::TypeDesc::UINT8);
    int64_t case_number = 0;
    for (const char* input : {"wide8.png", "wide16.exr", "wide8.tif"})
        for (FilterKind filter : {FilterKind::Lanczos3, FilterKind::Box})
        for (WrapMode wrap : {WrapMode::Periodic, WrapMode::Mirror, WrapMode::Clamp}) {
            MakeTextureOptions job;
            job.input = scratch(input);
            job.filter = filter;
            job.wrap_s = job.wrap_t = wrap;
            job.tile_height = std::array<int, 3>{64, 16, 96}[size_t(case_number % 3)];
            job.output = scratch("wide_mem.tx");
            const MakeTextureResult mem = detail::make_texture(job, {-1});
            job.output = scratch("wide_str.tx");
            job.threads = int(1 + case_number++ % 3);
            const MakeTextureResult str = detail::make_texture(job, {0});
            ASSERT_TRUE(testutil::read_file(scratch("wide_mem.tx")) == testutil::read_file(scratch("wide_str.tx")))
                << input << " " << to_string(filter) << " " << to_string(wrap);
            EXPECT_EQ(mem.hash, str.hash) << input;
        }
    // A lat-long map reads rows across its poles, each source row twice near
    // them: the rows are released only when both readings are done. Highlight
    // compensation reads them compressed, alone and with a lat-long map. Each
    // kind from another of the three inputs (the rows' release is the same for
    // every input: the loop above covers the inputs).
    for (int kind = 0; kind < 3; ++kind) {
        const char* input = std::array<const char*, 3>{"wide8.png", "wide16.exr", "wide8.tif"}[size_t(kind)];
        const FilterKind filter = kind == 1 ? FilterKind::Box : FilterKind::Lanczos3;
        MakeTextureOptions job;
        job.input = scratch(input);
        job.filter = filter;
        job.envlatl = kind < 2;
        job.hicomp = kind != 1;
        job.output = scratch("wide_mem.tx");
        detail::make_texture(job, {-1});
        job.output = scratch("wide_str.tx");
        job.threads = int(1 + case_number++ % 3);
        detail::make_texture(job, {0});
        ASSERT_TRUE(testutil::read_file(scratch("wide_mem.tx")) == testutil::read_file(scratch("wide_str.tx")))
            << input << " kind " << kind;
    }
    // What the TIFF's lazy pass recorded is what an update finds up to date.
    MakeTextureOptions again;
    again.input = scratch("wide8.tif");
    again.output = scratch("wide_str.tx");
    detail::make_texture(again, {0});
    again.update = true;
    EXPECT_TRUE(detail::make_texture(again, {0}).skipped);
}

// Every kind of level-0 source the streamed pass takes, against the in-memory
// path: a 16-bit strip TIFF (read lazily, a band at a time), an 8-bit PNG
// (decoding on its own thread) stored as it is or re-encoded into another
// type, straight alpha premultiplied, raw data, and no mipmap; TIFF and
// OpenEXR outputs, 1 and 3 threads.
TEST(Streaming, EveryLevel0SourceWritesTheSameBytes)
{
    const int w = 83, h = 45;
    std::vector<uint16_t> px16(size_t(w * h * 3));
    for (size_t i = 0; i < px16.size(); ++i)
        px16[i] = uint16_t((i * 2654435761u) >> 16);
    const std::string tif16 = scratch("stream16.tif");
    write_image(tif16, w, h, 3, px16, OIIO::TypeDesc::UINT16);
    const std::string png = testutil::data_dir() + "/photo_500.png";
    const std::string cutout = testutil::data_dir() + "/cutout_301x203.png";
    struct Case {
        std::string input;
        std::optional<PixelType> type;
        std::string colorspace;
        bool mipmap;
    };
    const std::vector<Case> cases{
        {tif16, std::nullopt, "", true},          {tif16, PixelType::UInt8, "", true},
        {tif16, std::nullopt, "raw", true},       {tif16, std::nullopt, "", false},
        {png, PixelType::UInt16, "", true},       {png, PixelType::Half, "linear", true},
        {png, std::nullopt, "", false},           {cutout, std::nullopt, "", true},
        {cutout, PixelType::UInt16, "raw", true},
    };
    int compared = 0;
    for (const Case& c : cases)
        for (const char* ext : {".tx", ".exr"})
            for (int threads : {1, 3}) {
                if (std::string(ext) == ".exr" && c.type && info(*c.type).is_integer)
                    continue;  // OpenEXR stores no integers
                MakeTextureOptions job;
                job.input = c.input;
                job.data_type = c.type;
                job.colorspace = c.colorspace;
                job.mipmap = c.mipmap;
                job.filter = FilterKind::Lanczos3;
                job.tile_width = 16;
                job.tile_height = 32;
                job.threads = threads;
                expect_streamed_same(job, ext,
                                     c.input + " " + c.colorspace + (c.mipmap ? "" : " nomipmap") + ext + " t" +
                                         std::to_string(threads));
                ++compared;
            }
    EXPECT_EQ(compared, 30);
}
