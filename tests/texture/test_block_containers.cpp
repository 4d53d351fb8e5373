// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// mkmip's DDS files read by OpenImageIO, every level, as mipkit decodes
// them (BC7 in DX10's header); what a block format cannot hold refused with nothing written; the
// reader's refusals of broken files. (The KTX2 rules and the independent
// decoders are python/tests/test_blocks.py's.)

#include "job_util.h"
#include "mip/core/error.h"
#include "mip/jobs/make_texture.h"
#include "mip/texture/block_texture.h"
#include "test_util.h"

#include <Imath/half.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <tuple>

using namespace mip;
namespace fs = std::filesystem;

namespace {

std::string photo() { return testutil::data_dir() + "/photo_512.png"; }
std::string cutout() { return testutil::data_dir() + "/cutout_301x203.png"; }

MakeTextureOptions job(const std::string& in, const std::string& out, BlockFormat format)
{
    MakeTextureOptions o;
    o.input = in;
    o.output = out;
    o.block_format = format;
    o.colorspace = "linear";  // the UNORM formats, in the legacy FourCCs OpenImageIO reads
    o.threads = 2;
    return o;
}

// Every level of a DDS as OpenImageIO decodes it, the format's channels.
std::vector<std::vector<uint8_t>> oiio_levels(const std::string& path, int channels)
{
    std::vector<std::vector<uint8_t>> levels;
    auto in = OIIO::ImageInput::open(path);
    EXPECT_TRUE(in) << OIIO::geterror();
    if (!in)
        return levels;
    for (int m = 0; in->seek_subimage(0, m); ++m) {
        const OIIO::ImageSpec& s = in->spec();
        std::vector<uint8_t> px(size_t(s.image_pixels()) * size_t(s.nchannels));
        EXPECT_TRUE(in->read_image(0, m, 0, s.nchannels, OIIO::TypeDesc::UINT8, px.data()));
        std::vector<uint8_t>& out = levels.emplace_back();
        for (size_t i = 0; i < px.size(); i += size_t(s.nchannels))
            out.insert(out.end(), px.begin() + int64_t(i), px.begin() + int64_t(i) + channels);
    }
    return levels;
}

}  // namespace

TEST(BlockContainers, OpenImageIOReadsEveryLevelOfEveryDdsAsMipkitDecodesIt)
{
    struct Case {
        BlockFormat format;
        std::string input;
        int nchannels;
    };
    for (const Case& c : {Case{BlockFormat::BC1, photo(), 0}, Case{BlockFormat::BC3, cutout(), 0},
                          Case{BlockFormat::BC4, photo(), 1}, Case{BlockFormat::BC5, cutout(), 2},
                          Case{BlockFormat::BC7, cutout(), 0}}) {
        const std::string name(to_string(c.format));
        SCOPED_TRACE(name);
        const std::string out = jobtest::scratch("oiio_" + name + ".dds");
        MakeTextureOptions o = job(c.input, out, c.format);
        o.nchannels = c.nchannels;
        o.block_quality = 10;
        const MakeTextureResult r = make_texture(o);
        EXPECT_EQ(r.block_format, name);
        const BlockTexture t = read_block_texture(out);
        ASSERT_EQ(t.levels.size(), r.level_sizes.size());
        EXPECT_FALSE(t.srgb);
        const int n = info(c.format).channels;
        const auto theirs = oiio_levels(out, n);
        ASSERT_EQ(theirs.size(), t.levels.size());
        for (size_t l = 0; l < t.levels.size(); ++l) {
            const std::vector<uint8_t> ours = decode_level(t, l);
            ASSERT_EQ(ours.size(), theirs[l].size()) << "level " << l;
            int worst = 0;
            for (size_t i = 0; i < ours.size(); ++i)
                worst = std::max(worst, std::abs(int(ours[i]) - int(theirs[l][i])));
            // OpenImageIO rounds BC1's interpolated colours its own way.
            EXPECT_LE(worst, c.format == BlockFormat::BC1 || c.format == BlockFormat::BC3 ? 1 : 0) << "level " << l;
        }
    }
}

TEST(BlockContainers, WhatTheFormatCannotHoldIsRefusedAndNothingIsWritten)
{
    const std::string out = jobtest::scratch("refused.dds");
    fs::remove(out);
    const auto refused = [&](BlockFormat format, const std::string& input, const char* says) {
        try {
            make_texture(job(input, out, format));
            ADD_FAILURE() << "no error for " << to_string(format);
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
        }
    };
    refused(BlockFormat::BC1, cutout(), "bc1 keeps no alpha");
    refused(BlockFormat::BC4, photo(), "bc4 stores one channel; this texture has 3");
    refused(BlockFormat::BC5, photo(), "bc5 stores two channels");
    EXPECT_FALSE(fs::exists(out));
    for (const auto& entry : fs::directory_iterator(fs::path(out).parent_path()))
        EXPECT_EQ(entry.path().filename().string().find(".refused.dds"), std::string::npos) << entry.path();
    // An existing file is left as it was.
    { std::ofstream(out) << "keep"; }
    refused(BlockFormat::BC4, photo(), "one channel");
    std::ifstream in(out);
    std::string kept;
    in >> kept;
    EXPECT_EQ(kept, "keep");
    fs::remove(out);
}

TEST(BlockContainers, OptionsThatDoNotApplyAreUsageErrors)
{
    MakeTextureOptions o = job(photo(), jobtest::scratch("x.tx"), BlockFormat::BC1);
    EXPECT_THROW(validate(o), UsageError);  // a block format for a TIFF
    o = job(photo(), jobtest::scratch("x.dds"), BlockFormat::BC1);
    o.data_type = PixelType::Half;
    EXPECT_THROW(validate(o), UsageError);
    o.data_type.reset();
    o.update = true;
    EXPECT_THROW(validate(o), UsageError);  // DDS keeps no hash
    o.update = false;
    o.compression = "zstd";
    EXPECT_THROW(validate(o), UsageError);  // KTX2's, not DDS's
    o.output = jobtest::scratch("x.ktx2");
    EXPECT_NO_THROW(validate(o));
    o.tile_width = 30;
    EXPECT_THROW(validate(o), UsageError);  // whole blocks
}

TEST(BlockContainers, UpdateSkipsAKtx2ThatRecordsTheSameHash)
{
    const std::string out = jobtest::scratch("update.ktx2");
    fs::remove(out);
    MakeTextureOptions o = job(photo(), out, BlockFormat::BC1);
    o.update = true;
    EXPECT_FALSE(make_texture(o).skipped);
    EXPECT_TRUE(make_texture(o).skipped);
    o.block_quality = 10;  // the effort is in the hash
    EXPECT_FALSE(make_texture(o).skipped);
}

TEST(BlockContainers, BrokenFilesAreRefusedInOneLine)
{
    const std::string good = jobtest::scratch("good.ktx2");
    MakeTextureOptions o = job(photo(), good, BlockFormat::BC4);
    o.nchannels = 1;
    make_texture(o);
    std::ifstream in(good, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto message = [](const std::string& path) {
        try {
            read_block_texture(path);
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    const std::string cut = jobtest::scratch("cut.ktx2");
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() - 100);
    // KTX2 stores the smallest level first: the cut is in level 0.
    EXPECT_EQ(message(cut), cut + ": truncated: the file has " + std::to_string(bytes.size() - 100) +
                                " bytes, level 0's blocks end at byte " + std::to_string(bytes.size()));
    std::string other = bytes;
    other[12] = char(37);  // VK_FORMAT_R8G8B8A8_UNORM
    const std::string unknown = jobtest::scratch("rgba8.ktx2");
    std::ofstream(unknown, std::ios::binary) << other;
    EXPECT_EQ(message(unknown), unknown + ": VkFormat 37 is not a block format mipkit reads");
    EXPECT_EQ(message(photo()), photo() + ": neither DDS nor KTX2");
}

// A level is placed and checked from the header before it is read: a zstd
// frame header that claims another size, or a level 0 over the memory cap
// (at float, as for images), is refused with nothing allocated; the header
// alone (what mipmem reads) is read past the cap.
TEST(BlockContainers, LevelsAreCheckedBeforeTheyAreRead)
{
    const std::string good = jobtest::scratch("zstd.ktx2");
    MakeTextureOptions o = job(photo(), good, BlockFormat::BC7);
    o.compression = "zstd";
    make_texture(o);
    const BlockTexture header = read_block_header(good);
    ASSERT_TRUE(header.zstd);
    ASSERT_GT(header.levels.size(), 1u);
    for (const StoredBlockLevel& level : header.levels) {
        EXPECT_TRUE(level.blocks.empty());
        EXPECT_EQ(level.bytes, uint64_t((level.width + 3) / 4 * ((level.height + 3) / 4) * 16));
        EXPECT_GT(level.length, 0u);
    }
    const auto message = [](const std::function<void()>& read) {
        try {
            read();
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    // 4x4 texels at float is 256 bytes: level 0 is over a cap of 255.
    const StoredBlockLevel& level0 = header.levels[0];
    const std::string capped = message([&] { read_block_texture(good, 255); });
    EXPECT_EQ(capped.rfind(good + ": " + std::to_string(level0.width) + "x" + std::to_string(level0.height) +
                               " with 4 channels is ", 0), 0u) << capped;
    EXPECT_NE(capped.find("more than the memory cap of 255 bytes"), std::string::npos) << capped;
    // The frame header's content size one too many (RFC 8878 3.1.1.1: after
    // the magic and the descriptor, the window byte unless single-segment,
    // then a 1-, 2-, 4- or 8-byte size; 2 bytes store size - 256).
    std::string bytes = testutil::read_file(good);
    const uint8_t descriptor = uint8_t(bytes[level0.offset + 4]);
    ASSERT_EQ(descriptor & 3, 0) << "no dictionary";
    const bool single = descriptor & 0x20;
    const int fcs_bytes = std::array<int, 4>{single ? 1 : 0, 2, 4, 8}[descriptor >> 6];
    ASSERT_GE(fcs_bytes, 2);
    const size_t at = level0.offset + 5 + (single ? 0 : 1);
    uint64_t size = 0;
    for (int i = 0; i < fcs_bytes; ++i)
        size |= uint64_t(uint8_t(bytes[at + size_t(i)])) << (8 * i);
    ASSERT_EQ(size + (fcs_bytes == 2 ? 256 : 0), level0.bytes);
    ++size;
    for (int i = 0; i < fcs_bytes; ++i)
        bytes[at + size_t(i)] = char(size >> (8 * i));
    const std::string forged = jobtest::scratch("forged.ktx2");
    std::ofstream(forged, std::ios::binary) << bytes;
    EXPECT_EQ(message([&] { read_block_header(forged); }),
              forged + ": level 0's zstd frame holds " + std::to_string(level0.bytes + 1) + " bytes, not " +
                  std::to_string(level0.bytes));
}

// An HDR input (half RGB, values from 2^-4 to 2^8 across it) goes to bc6h by
// default, and OpenImageIO's DX10 reader decodes every level to the same
// half values as mipkit, bit for bit (BC6H's decoding is exact).
TEST(BlockContainers, HdrGoesToBc6hWhichOpenImageIOReadsBitForBit)
{
    const std::string in = jobtest::scratch("hdr_in.exr"), out = jobtest::scratch("hdr.dds");
    {
        const int w = 96, h = 72;
        std::vector<float> px(size_t(w * h * 3));
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                for (int c = 0; c < 3; ++c)
                    px[size_t((y * w + x) * 3 + c)] =
                        std::exp2(-4.0f + 12.0f * float(x) / w) * (0.2f + 0.8f * float((x * 7 + y * 3 * (c + 1)) % 17) / 16);
        auto o = OIIO::ImageOutput::create(in);
        ASSERT_TRUE(o);
        ASSERT_TRUE(o->open(in, OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::HALF)));
        ASSERT_TRUE(o->write_image(OIIO::TypeDesc::FLOAT, px.data()));
        ASSERT_TRUE(o->close());
    }
    MakeTextureOptions o;
    o.input = in;
    o.output = out;
    const MakeTextureResult r = make_texture(o);
    EXPECT_EQ(r.block_format, "bc6h");
    EXPECT_EQ(r.data_type, PixelType::Half);
    const BlockTexture t = read_block_texture(out);
    ASSERT_EQ(t.format, BlockFormat::BC6H);
    auto reader = OIIO::ImageInput::open(out);
    ASSERT_TRUE(reader) << OIIO::geterror();
    size_t levels = 0;
    for (int m = 0; reader->seek_subimage(0, m); ++m, ++levels) {
        const OIIO::ImageSpec& s = reader->spec();
        ASSERT_EQ(s.nchannels, 3);
        std::vector<uint16_t> theirs(size_t(s.image_pixels()) * 3);
        ASSERT_TRUE(reader->read_image(0, m, 0, 3, OIIO::TypeDesc::HALF, theirs.data()));
        const std::vector<uint8_t> ours = decode_level(t, size_t(m));
        ASSERT_EQ(ours.size(), theirs.size() * 2) << "level " << m;
        EXPECT_EQ(std::memcmp(ours.data(), theirs.data(), ours.size()), 0) << "level " << m;
    }
    EXPECT_EQ(levels, t.levels.size());
    EXPECT_EQ(levels, r.level_sizes.size());
}

// An HDR RGBA input whose alpha is 1 throughout: bc3 by default (bc6h holds
// no alpha), its colour clamped to uint8; found opaque (--opaque-detect) or
// cut to three channels (--nchannels 3), it is HDR RGB and goes to bc6h,
// its values above 1 kept.
TEST(BlockContainers, HdrRgbaFoundOpaqueGoesToBc6h)
{
    const std::string in = jobtest::scratch("hdr_rgba_in.exr");
    const int w = 64, h = 48;
    {
        std::vector<float> px(size_t(w * h * 4));
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                for (int c = 0; c < 4; ++c)
                    px[size_t((y * w + x) * 4 + c)] = c == 3 ? 1.0f : std::exp2(-2.0f + 8.0f * float(x + c) / w);
        auto o = OIIO::ImageOutput::create(in);
        ASSERT_TRUE(o);
        ASSERT_TRUE(o->open(in, OIIO::ImageSpec(w, h, 4, OIIO::TypeDesc::HALF)));
        ASSERT_TRUE(o->write_image(OIIO::TypeDesc::FLOAT, px.data()));
        ASSERT_TRUE(o->close());
    }
    const auto run = [&](const std::string& name, bool opaque_detect, int nchannels) {
        MakeTextureOptions o;
        o.input = in;
        o.output = jobtest::scratch(name);
        o.opaque_detect = opaque_detect;
        if (nchannels)
            o.nchannels = nchannels;
        return make_texture(o);
    };
    const MakeTextureResult kept = run("hdr_rgba.ktx2", false, 0);
    EXPECT_EQ(kept.block_format, "bc3");
    EXPECT_EQ(kept.data_type, PixelType::UInt8);
    for (const auto& [name, opaque, nchannels] : {std::tuple{"hdr_opaque.ktx2", true, 0}, {"hdr_rgb.ktx2", false, 3}}) {
        const MakeTextureResult r = run(name, opaque, nchannels);
        EXPECT_EQ(r.block_format, "bc6h") << name;
        EXPECT_EQ(r.data_type, PixelType::Half) << name;
        const BlockTexture t = read_block_texture(jobtest::scratch(name));
        ASSERT_EQ(t.format, BlockFormat::BC6H) << name;
        const std::vector<uint8_t> level0 = decode_level(t, 0);
        float largest = 0;
        for (size_t i = 0; i + 1 < level0.size(); i += 2) {
            uint16_t bits;
            std::memcpy(&bits, &level0[i], 2);
            Imath::half v;
            v.setBits(bits);
            largest = std::max(largest, float(v));
        }
        EXPECT_GT(largest, 40.0f) << name;  // 2^6 at the right edge, not 1
    }
}
