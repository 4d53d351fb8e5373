// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// Batches: output names, the checks before any work, an abandoned attempt's
// temporaries; values in memory decoded as the same values in a file are.

#include "mip/color/color.h"
#include "mip/core/error.h"
#include "mip/io/image_io.h"
#include "mip/jobs/batch.h"
#include "job_util.h"
#include "test_util.h"

#include <OpenImageIO/imageio.h>
#include <OpenImageIO/strutil.h>
#include <gtest/gtest.h>

#include <Imath/half.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <vector>

using namespace mip;
using namespace jobtest;

namespace {

void touch(const fs::path& p, const char* text = "x")
{
    std::ofstream(p) << text;
}

std::set<std::string> names_in(const fs::path& dir)
{
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir))
        names.insert(e.path().filename().string());
    return names;
}

// The values as given, alpha as they have it (OIIO's PNG writer would
// otherwise divide colour by alpha first).
void write_as_is(const std::string& path, int w, int h, int channels, const void* values, OIIO::TypeDesc type,
                 int alpha)
{
    auto out = OIIO::ImageOutput::create(path);
    ASSERT_TRUE(out) << path;
    OIIO::ImageSpec spec(w, h, channels, type);
    spec.alpha_channel = alpha;
    if (OIIO::Strutil::ends_with(path, ".png"))
        spec.attribute("oiio:UnassociatedAlpha", 1);
    ASSERT_TRUE(out->open(path, spec));
    ASSERT_TRUE(out->write_image(type, values));
    out->close();
}

}  // namespace

TEST(Batch, OutputsAreDirStemWithTheFormatsExtension)
{
    const std::string dir = scratch("batch_names/not/yet");
    fs::remove_all(scratch("batch_names"));
    const std::vector<std::string> inputs{"/a/wall.png", "b/floor.tif", "sky.exr"};
    const auto tx = batch_jobs(inputs, dir, "", {});
    ASSERT_EQ(tx.size(), 3u);
    EXPECT_EQ(tx[0].output, dir + "/wall.tx");
    EXPECT_EQ(tx[1].output, dir + "/floor.tx");
    EXPECT_EQ(tx[2].output, dir + "/sky.tx");
    EXPECT_EQ(tx[1].input, "b/floor.tif");
    EXPECT_EQ(batch_jobs(inputs, dir, "exr", {})[2].output, dir + "/sky.exr");
    EXPECT_FALSE(fs::exists(dir));  // naming makes nothing
    make_output_directory(dir);
    EXPECT_TRUE(fs::is_directory(dir));
    make_output_directory(dir);  // already there: fine
}

TEST(Batch, RelativeToMirrorsTheSourceTree)
{
    const std::string dir = "out";
    const std::vector<std::string> inputs{"src/a/b/x.png", "src/./a/x.png", "src/c/../x.tif", "src/deep/3840x2160.png",
                                          "src/other/3840x2160.png"};
    const auto jobs = batch_jobs(inputs, dir, "exr", {}, "src/");
    ASSERT_EQ(jobs.size(), 5u);
    EXPECT_EQ(jobs[0].output, "out/a/b/x.exr");
    EXPECT_EQ(jobs[1].output, "out/a/x.exr");
    EXPECT_EQ(jobs[2].output, "out/x.exr");
    EXPECT_EQ(jobs[3].output, "out/deep/3840x2160.exr");  // base names alike, paths apart
    EXPECT_EQ(jobs[4].output, "out/other/3840x2160.exr");
    EXPECT_EQ(batch_jobs({"/abs/src/y.png"}, dir, "", {}, "/abs/src")[0].output, "out/y.tx");
    EXPECT_THROW(batch_jobs({"elsewhere/x.png"}, dir, "", {}, "src"), UsageError);
    EXPECT_THROW(batch_jobs({"src/../x.png"}, dir, "", {}, "src"), UsageError);
    EXPECT_THROW(batch_jobs({"src/a/x.png", "src/a/x.tif"}, dir, "", {}, "src"), UsageError);  // both a/x.tx
}

TEST(Batch, EveryJobIsCheckedFirst)
{
    const std::string dir = scratch("batch_checks");
    fs::create_directories(dir);
    EXPECT_THROW(batch_jobs({"a/x.png", "b/x.tif"}, dir, "", {}), UsageError);  // both x.tx
    EXPECT_THROW(batch_jobs({"a.png"}, dir, "jpg", {}), UsageError);
    EXPECT_THROW(batch_jobs({"a.png"}, "", "", {}), UsageError);
    MakeTextureOptions bad;
    bad.tile_width = 3;  // not a multiple of 16
    EXPECT_THROW(batch_jobs({"a.png"}, dir, "", bad), UsageError);
    touch(dir + "/file");
    try {
        batch_jobs({"a.png"}, dir + "/file", "", {});
        FAIL() << "a file as the directory";
    } catch (const UsageError& e) {
        EXPECT_NE(std::string(e.what()).find("not a directory"), std::string::npos) << e.what();
    }
    EXPECT_THROW(make_output_directory(dir + "/file/sub"), Error);
}

TEST(Batch, AnAbandonedAttemptsTemporariesAreRemovedAndNothingElse)
{
    const fs::path dir = scratch("batch_temps");
    fs::remove_all(dir);
    fs::create_directories(dir);
    touch(dir / "a.tx", "finished");
    touch(dir / ".a.tx.mipkit-123-0.tmp");
    touch(dir / ".a.tx.mipkit-99999-7.tmp");
    touch(dir / ".ab.tx.mipkit-123-0.tmp");  // another output's
    touch(dir / ".a.tx.mipkit-.tmpx");       // not a temporary's name
    touch(dir / "a.tx.mipkit-1-0.tmp");      // nor this
    remove_abandoned_temporaries((dir / "a.tx").string());
    EXPECT_EQ(names_in(dir), (std::set<std::string>{"a.tx", ".ab.tx.mipkit-123-0.tmp", ".a.tx.mipkit-.tmpx",
                                                     "a.tx.mipkit-1-0.tmp"}));
    std::ifstream kept(dir / "a.tx");
    std::string text;
    kept >> text;
    EXPECT_EQ(text, "finished");
    remove_abandoned_temporaries((dir / "missing" / "a.tx").string());  // never throws
}

TEST(Batch, AFailedJobsEntryNamesItsFiles)
{
    MakeTextureOptions job;
    job.input = "in.png";
    job.output = "out/in.tx";
    const Json j = describe_failure(job, "in.png: no such file");
    EXPECT_EQ(j.dump(), R"({"input":"in.png","output":"out/in.tx","error":"in.png: no such file"})");
    EXPECT_GT(peak_memory_bytes(), 1u << 20);
}

// The same values decoded from memory and from a file (written and read back
// through other code: OpenImageIO writes it, libmip's reader reads it).
TEST(PixelsInMemory, DecodeAsTheSameFileDoes)
{
    const ColorConfig colors;
    const int w = 37, h = 11;
    std::mt19937 rng(7);
    struct Case {
        PixelType type;
        OIIO::TypeDesc desc;
        int channels;
        const char* colorspace;
    };
    // PNG stores straight alpha, OpenEXR premultiplied: as arrays are read.
    for (const Case& c : {Case{PixelType::UInt8, OIIO::TypeDesc::UINT8, 4, "srgb"},
                          Case{PixelType::UInt16, OIIO::TypeDesc::UINT16, 3, "srgb"},
                          Case{PixelType::UInt8, OIIO::TypeDesc::UINT8, 2, "linear"},
                          Case{PixelType::Half, OIIO::TypeDesc::HALF, 4, "linear"},
                          Case{PixelType::Float, OIIO::TypeDesc::FLOAT, 1, "srgb"}}) {
        const size_t n = size_t(w) * h * c.channels;
        std::vector<unsigned char> bytes(n * info(c.type).bytes);
        for (size_t i = 0; i < n; ++i) {
            const uint32_t r = uint32_t(rng());
            if (c.type == PixelType::UInt8)
                bytes[i] = uint8_t(r);
            else if (c.type == PixelType::UInt16)
                reinterpret_cast<uint16_t*>(bytes.data())[i] = uint16_t(r);
            else if (c.type == PixelType::Half)
                reinterpret_cast<half*>(bytes.data())[i] = half(float(r % 4096) / 1024.0f);
            else
                reinterpret_cast<float*>(bytes.data())[i] = float(r % 4096) / 1024.0f;
        }
        const int alpha = c.channels == 4 ? 3 : c.channels == 2 ? 1 : -1;
        const bool associated = c.type == PixelType::Half || c.type == PixelType::Float;
        const std::string path = scratch("memory_" + std::to_string(int(c.type)) + "_" +
                                         std::to_string(c.channels) + (associated ? ".exr" : ".png"));
        write_as_is(path, w, h, c.channels, bytes.data(), c.desc, alpha);
        const LinearImage from_file = load_linear(path, colors, c.colorspace, ReadOptions{});
        ASSERT_EQ(from_file.alpha_channel, alpha) << path;
        if (alpha >= 0) {
            ASSERT_EQ(from_file.was_associated, associated) << path;
        }
        const PixelsInMemory pixels{bytes.data(), c.type, w, h, c.channels, alpha, associated};
        const LinearImage from_memory = decode_linear(pixels, colors, c.colorspace, 2);
        EXPECT_EQ(from_memory.space.name, from_file.space.name);
        EXPECT_EQ(from_memory.premultiplied, from_file.premultiplied);
        ASSERT_EQ(from_memory.pixels.size(), from_file.pixels.size());
        for (size_t i = 0; i < from_file.pixels.size(); ++i)
            ASSERT_EQ(from_memory.pixels.data()[i], from_file.pixels.data()[i]) << path << " value " << i;
    }
    const unsigned char one = 0;
    EXPECT_THROW(decode_linear(PixelsInMemory{&one, PixelType::UInt8, 0, 1, 1}, colors, "", 1), UsageError);
    EXPECT_THROW(decode_linear(PixelsInMemory{&one, PixelType::UInt8, 1, 1, 1, 1}, colors, "", 1), UsageError);
    EXPECT_THROW(decode_linear(PixelsInMemory{&one, PixelType::UInt8, 1, 1, 1}, colors, "nonesuch", 1), UsageError);
}
