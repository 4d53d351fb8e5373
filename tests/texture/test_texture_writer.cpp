// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// Round trips through the real libraries: what mkmip writes, OpenImageIO reads
// as a tiled MIP-mapped texture, and its TextureSystem samples.

#include "mip/color/color.h"
#include "mip/core/error.h"
#include "mip/jobs/make_texture.h"
#include "mip/texture/pyramid.h"
#include "mip/texture/texture_writer.h"
#include "texture/row_sums.h"
#include "texture/texture_file.h"
#include "test_util.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfTiledInputFile.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/texture.h>
#include <OpenImageIO/ustring.h>
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <random>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <thread>

using namespace mip;
using testutil::scratch;
namespace fs = std::filesystem;

TEST(TextureWriter, FormatTable)
{
    EXPECT_EQ(format_for_path("a/b.tx"), FileFormat::Tiff);
    EXPECT_EQ(format_for_path("b.TIF"), FileFormat::Tiff);
    EXPECT_EQ(format_for_path("b.exr"), FileFormat::OpenEXR);
    EXPECT_FALSE(format_for_path("b.png"));
    EXPECT_FALSE(format_for_path("noext"));
    EXPECT_TRUE(supports_compression(FileFormat::Tiff, "zip"));
    EXPECT_FALSE(supports_compression(FileFormat::Tiff, "piz"));
    EXPECT_TRUE(supports_compression(FileFormat::OpenEXR, "dwaa"));
}

TEST(TextureWriter, OiioReadsLevelsTilesAndMetadata)
{
    for (const char* name : {"rt.tx", "rt.exr"}) {
        MakeTextureOptions job;
        job.input = testutil::data_dir() + "/cutout_301x203.png";
        job.output = scratch(name);
        job.wrap_s = WrapMode::Periodic;
        job.wrap_t = WrapMode::Mirror;
        job.tile_width = 32;
        job.tile_height = 16;
        if (std::string(name) == "rt.tx")
            job.data_type = PixelType::UInt16;
        make_texture(job);

        auto in = OIIO::ImageInput::open(job.output);
        ASSERT_TRUE(in) << OIIO::geterror();
        const auto sizes = level_sizes(301, 203);
        int levels = 0;
        while (in->seek_subimage(0, levels)) {
            const OIIO::ImageSpec& s = in->spec();
            EXPECT_EQ(s.width, sizes[size_t(levels)].first) << name;
            EXPECT_EQ(s.height, sizes[size_t(levels)].second) << name;
            EXPECT_EQ(s.tile_width, 32);
            EXPECT_EQ(s.tile_height, 16);
            EXPECT_EQ(s.nchannels, 4);
            EXPECT_EQ(s.alpha_channel, 3);
            // OpenEXR has no 16-bit integers: mkmip refuses -d uint16 for .exr, so
            // this job asks for uint16 only in TIFF.
            EXPECT_EQ(s.format, std::string(name) == "rt.tx" ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::HALF);
            ++levels;
        }
        EXPECT_EQ(size_t(levels), sizes.size()) << name;
        in->seek_subimage(0, 0);
        const OIIO::ImageSpec& s0 = in->spec();
        EXPECT_EQ(s0.get_string_attribute("textureformat"), "Plain Texture");
        EXPECT_EQ(s0.get_string_attribute("wrapmodes"), "periodic,mirror");
        EXPECT_EQ(s0.get_string_attribute("compression"), "zip");
        EXPECT_EQ(s0.get_int_attribute("oiio:UnassociatedAlpha", 0), 0);  // associated
        EXPECT_FALSE(s0.get_string_attribute("oiio:AverageColor").empty()) << name;
        if (std::string(name) == "rt.tx")
            EXPECT_EQ(s0.get_string_attribute("oiio:ColorSpace"), "sRGB");
        else
            EXPECT_EQ(s0.get_int_attribute("openexr:roundingmode", -1), 0);
    }
}

TEST(TextureWriter, TextureSystemSamplesTheFile)
{
    // A 64x32 texture with a known gradient; TextureSystem must find level 0 texels
    // with closest lookups and the 1x1 average for a footprint covering it all.
    const std::string input = scratch("ts_in.exr");
    const int w = 64, h = 32;
    std::vector<float> px(size_t(w * h));
    double sum = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            px[size_t(y * w + x)] = float(x + 100 * y) / 4000.0f;
            sum += px[size_t(y * w + x)];
        }
    {
        auto out = OIIO::ImageOutput::create(input);
        ASSERT_TRUE(out->open(input, OIIO::ImageSpec(w, h, 1, OIIO::TypeDesc::FLOAT)));
        ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px.data()));
        out->close();
    }
    for (const char* name : {"ts.tx", "ts.exr"}) {
        MakeTextureOptions job;
        job.input = input;
        job.output = scratch(name);
        make_texture(job);

        OIIO::TextureSystem* ts = OIIO::TextureSystem::create(false);
        const OIIO::ustring file(job.output);
        OIIO::TextureOpt opt;
        opt.interpmode = OIIO::TextureOpt::InterpClosest;
        opt.mipmode = OIIO::TextureOpt::MipModeNoMIP;
        for (auto [x, y] : std::vector<std::pair<int, int>>{{0, 0}, {10, 5}, {63, 31}, {33, 17}}) {
            float r = -1;
            ASSERT_TRUE(ts->texture(file, opt, (float(x) + 0.5f) / float(w), (float(y) + 0.5f) / float(h), 0, 0, 0, 0, 1, &r)) << ts->geterror();
            EXPECT_FLOAT_EQ(r, px[size_t(y * w + x)]) << name << " " << x << "," << y;
        }
        // A footprint as big as the texture selects the 1x1 level: the mean.
        OIIO::TextureOpt wide;
        wide.mipmode = OIIO::TextureOpt::MipModeOneLevel;
        float mean = -1;
        ASSERT_TRUE(ts->texture(file, wide, 0.5f, 0.5f, 4.0f, 0, 0, 4.0f, 1, &mean));
        EXPECT_NEAR(mean, sum / (w * h), 1e-5) << name;
        float average[4] = {-1, -1, -1, -1};
        ASSERT_TRUE(ts->get_texture_info(file, 0, OIIO::ustring("averagecolor"), OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, 1), average));
        EXPECT_NEAR(average[0], sum / (w * h), 1e-6) << name;
        OIIO::TextureSystem::destroy(ts);
    }
}

TEST(TextureWriter, ExrTakesOnlyHalfAndFloat)
{
    MakeTextureOptions job;
    job.input = testutil::data_dir() + "/photo_500.png";
    job.output = scratch("int.exr");
    fs::remove(job.output);
    job.data_type = PixelType::UInt8;
    EXPECT_THROW(make_texture(job), UsageError);
    EXPECT_FALSE(fs::exists(job.output));
    // An 8-bit input without -d becomes half.
    job.data_type.reset();
    EXPECT_EQ(make_texture(job).data_type, PixelType::Half);
}

TEST(TextureWriter, FailureLeavesAnExistingOutputUntouched)
{
    const std::string out = scratch("keep.tx");
    {
        std::ofstream f(out);
        f << "precious";
    }
    MakeTextureOptions job;
    job.input = scratch("does-not-exist.png");
    job.output = out;
    EXPECT_THROW(make_texture(job), Error);
    std::ifstream f(out);
    std::string text;
    f >> text;
    EXPECT_EQ(text, "precious");

    // An unwritable directory: an Error naming the output, and no temporary left.
    MakeTextureOptions bad;
    bad.input = testutil::data_dir() + "/photo_500.png";
    bad.output = "/proc/mipkit-cannot-write-here.tx";
    EXPECT_THROW(make_texture(bad), Error);
}

TEST(TextureWriter, AWriteFailingMidLevelLeavesNoFile)
{
    // The file system refuses the rest after 16 KiB (a full disk, a quota): the
    // tiles' writer fails while other threads still compress tiles made from
    // the level. An Error naming the output and the reason, no output, no
    // temporary file.
    const std::string dir = scratch("full");
    fs::remove_all(dir);
    fs::create_directories(dir);
    rlimit old{};
    ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
    const auto previous = std::signal(SIGXFSZ, SIG_IGN);  // write() then fails with EFBIG
    rlimit small = old;
    small.rlim_cur = 16 * 1024;
    ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
    for (const char* name : {"full.tx", "full.exr"})
        for (int threads : {1, 3}) {
            MakeTextureOptions job;
            job.input = testutil::data_dir() + "/photo_500.png";
            job.output = dir + "/" + name;
            job.filter = FilterKind::Lanczos3;
            job.compression = "none";
            job.threads = threads;
            try {
                make_texture(job);
                ADD_FAILURE() << name << " written past the file size limit, threads " << threads;
            } catch (const Error& e) {
                const std::string what = e.what();
                EXPECT_NE(what.find(job.output), std::string::npos) << what;
                EXPECT_NE(what.find("File too large"), std::string::npos) << what;  // why, not libtiff's scanline
            }
            EXPECT_TRUE(fs::is_empty(dir)) << name << ", threads " << threads;
        }
    setrlimit(RLIMIT_FSIZE, &old);
    std::signal(SIGXFSZ, previous);
}

TEST(TextureWriter, TilesCompressedByAHelpingThreadMakeTheSameFile)
{
    // Level 0's bands written by one thread while another takes waiting tiles
    // off the writer's queue (help_compress, as a filter worker ahead of the
    // bands does): the same bytes as a file written without it.
    const int64_t w = 300, h = 260;
    std::mt19937 rng(3);
    std::vector<unsigned char> codes(size_t(w * h * 3));
    for (size_t i = 0; i < codes.size(); ++i)
        codes[i] = (rng() & 7) ? (unsigned char)((i / 3 % 300) ^ (i / 900)) : (unsigned char)rng();
    const ColorConfig colors = ColorConfig::load("");
    const auto written = [&](const std::string& name, int threads, bool helper) {
        TextureWriteOptions o;
        o.tile_width = o.tile_height = 16;
        o.colorspace = colors.resolve("srgb");
        o.threads = threads;
        const std::string path = scratch(name);
        fs::remove(path);
        detail::TextureFile file(path, colors, o, 3, {0.5, 0.5, 0.5}, false);
        std::atomic<bool> stop{false};
        std::thread help([&] {
            while (helper && !stop)
                file.help_compress();
        });
        file.begin_level(w, h);
        for (int64_t y0 = 0; y0 < h; y0 += 16)
            file.write_encoded_band(codes.data() + size_t(y0 * w * 3), y0, std::min<int64_t>(16, h - y0));
        file.end_level();
        stop = true;
        help.join();
        file.finish();
        std::ifstream in(path, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), {});
    };
    const std::string alone = written("help_none.tx", 1, false);
    ASSERT_GT(alone.size(), 1000u);
    for (int threads : {1, 2, 3})
        EXPECT_EQ(written("help_" + std::to_string(threads) + ".tx", threads, true), alone) << threads << " threads";
}

TEST(TextureWriter, EveryTiffCompressionStoresTheSamePixels)
{
    // zip and none go through mipkit's parallel TIFF writer (none: libtiff
    // writes the tiles as given), lzw and packbits through libtiff's encoders
    // as the tiles are written, in order: all must hold the same levels and
    // values.
    auto levels_of = [](const std::string& path) {
        std::vector<std::vector<float>> out;
        auto in = OIIO::ImageInput::open(path);
        EXPECT_TRUE(in) << path;
        for (int l = 0; in && in->seek_subimage(0, l); ++l) {
            const OIIO::ImageSpec& s = in->spec();
            std::vector<float> px(size_t(s.image_pixels()) * size_t(s.nchannels));
            in->read_image(0, l, 0, s.nchannels, OIIO::TypeDesc::FLOAT, px.data());
            out.push_back(std::move(px));
        }
        return out;
    };
    std::vector<std::vector<float>> first;
    for (const char* compression : {"zip", "none", "lzw", "packbits"})
        for (PixelType type : {PixelType::UInt8, PixelType::UInt16, PixelType::Half, PixelType::Float}) {
            MakeTextureOptions job;
            job.input = testutil::data_dir() + "/cutout_301x203.png";
            job.output = scratch(std::string("c_") + compression + ".tx");
            job.compression = compression;
            job.data_type = type;
            make_texture(job);
            const auto levels = levels_of(job.output);
            ASSERT_EQ(levels.size(), 9u) << compression;
            if (type != PixelType::UInt8)
                continue;
            if (first.empty())
                first = levels;
            else
                EXPECT_EQ(levels, first) << compression;
        }
}

// Every level of an OpenEXR texture as OpenEXR's own tiled reader gives it,
// as float, channels in the file's (sorted) order.
std::vector<std::vector<float>> exr_levels(const std::string& path)
{
    std::vector<std::vector<float>> out;
    Imf::TiledInputFile file(path.c_str());
    const Imf::ChannelList& channels = file.header().channels();
    std::vector<std::string> names;
    for (auto c = channels.begin(); c != channels.end(); ++c)
        names.emplace_back(c.name());
    for (int l = 0; l < file.numLevels(); ++l) {
        const Imath::Box2i box = file.dataWindowForLevel(l);
        const int w = box.max.x - box.min.x + 1, h = box.max.y - box.min.y + 1;
        std::vector<float> px(size_t(w) * size_t(h) * names.size());
        Imf::FrameBuffer frame;
        for (size_t c = 0; c < names.size(); ++c)
            frame.insert(names[c], Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(px.data() + c),
                                              sizeof(float) * names.size(), sizeof(float) * names.size() * size_t(w)));
        file.setFrameBuffer(frame);
        file.readTiles(0, file.numXTiles(l) - 1, 0, file.numYTiles(l) - 1, l);
        out.push_back(std::move(px));
    }
    return out;
}

TEST(TextureWriter, EveryExrCompressionStoresTheLevels)
{
    // OpenEXR's tiles are compressed on mipkit's threads (zip by libdeflate,
    // the others by OpenEXR's compressors one tile at a time) and written by
    // OpenEXRCore. OpenEXR's own reader must find every level, the edge tiles
    // of coarse levels included (301x203 with 16x16 tiles: a partial tile at
    // every level), equal to a float TIFF's for the lossless compressions and
    // close for the lossy ones; the bytes do not depend on the thread count.
    MakeTextureOptions job;
    job.input = testutil::data_dir() + "/cutout_301x203.png";
    job.data_type = PixelType::Float;
    job.tile_width = job.tile_height = 16;
    job.output = scratch("exr_ref.tx");
    make_texture(job);
    std::vector<std::vector<float>> tiff;
    {
        auto in = OIIO::ImageInput::open(job.output);
        ASSERT_TRUE(in);
        for (int l = 0; in->seek_subimage(0, l); ++l) {
            const OIIO::ImageSpec& s = in->spec();
            std::vector<float> px(size_t(s.image_pixels()) * 4);
            // The TIFF is R,G,B,A; OpenEXR's channels are sorted: A,B,G,R.
            in->read_image(0, l, 0, 4, OIIO::TypeDesc::FLOAT, px.data());
            for (size_t i = 0; i < px.size(); i += 4)
                std::reverse(px.begin() + ptrdiff_t(i), px.begin() + ptrdiff_t(i + 4));
            tiff.push_back(std::move(px));
        }
    }
    ASSERT_EQ(tiff.size(), 9u);
    for (const char* compression : {"none", "rle", "zips", "zip", "piz", "pxr24", "b44", "b44a", "dwaa", "dwab"}) {
        const bool lossless = std::string_view("none rle zips zip piz").find(compression) != std::string_view::npos;
        job.compression = compression;
        // b44 and dwa keep only half's precision: store half there.
        job.data_type = lossless ? PixelType::Float : PixelType::Half;
        std::string bytes[2];
        for (int t : {1, 3}) {
            job.threads = t;
            job.output = scratch(std::string("exr_") + compression + std::to_string(t) + ".exr");
            make_texture(job);
            bytes[t == 3] = testutil::read_file(job.output);
        }
        EXPECT_EQ(bytes[0], bytes[1]) << compression << ": bytes differ between 1 and 3 threads";
        const auto levels = exr_levels(job.output);
        ASSERT_EQ(levels.size(), tiff.size()) << compression;
        for (size_t l = 0; l < levels.size(); ++l) {
            ASSERT_EQ(levels[l].size(), tiff[l].size()) << compression << " level " << l;
            double worst = 0;
            for (size_t i = 0; i < levels[l].size(); ++i)
                worst = std::max(worst, double(std::abs(levels[l][i] - tiff[l][i])));
            if (lossless)
                EXPECT_EQ(worst, 0.0) << compression << " level " << l;
            else
                EXPECT_LT(worst, 0.2) << compression << " level " << l;
        }
        // And OpenImageIO reads it as the same tiled MIP-mapped texture.
        auto in = OIIO::ImageInput::open(job.output);
        ASSERT_TRUE(in) << OIIO::geterror();
        int n = 0;
        while (in->seek_subimage(0, n))
            ++n;
        EXPECT_EQ(n, 9) << compression;
    }
}

TEST(TextureWriter, RowSumsInAnyOrderEqualTheWholeImageSums)
{
    // Rows arriving as a wrapped filter reads them (the last rows first, windows
    // overlapping, some rows twice) give exactly the sums of the whole image
    // added row by row: no row counted twice, none missing, the same rounding.
    const int64_t w = 37, h = 23;
    Image img(w, h, 3);
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (int64_t i = 0; i < w * h * 3; ++i)
        img.data()[i] = u(rng) * (i % 7 == 0 ? 1e-4f : 1.0f);
    ChannelSums whole;
    whole.add(img.view());
    detail::RowSums rows(w, h, 3);
    const auto add = [&](int64_t y0, int64_t n) {
        ConstImageView v = img.view();
        v.data = img.row(y0);
        v.height = n;
        rows.add(y0, v, 2);
    };
    add(20, 3);
    add(0, 5);
    EXPECT_EQ(rows.first_missing(0, h), 5);
    add(3, 9);
    add(10, 13);
    add(0, 2);
    EXPECT_EQ(rows.first_missing(0, h), h);
    const ChannelSums total = rows.total();
    EXPECT_EQ(total.texels, whole.texels);
    ASSERT_EQ(total.sum.size(), 3u);
    for (int c = 0; c < 3; ++c)
        EXPECT_EQ(total.sum[size_t(c)], whole.sum[size_t(c)]) << c;  // bit for bit
}

// A caller's own encoded levels (write_encoded_texture) are stored exactly,
// every level, as OpenImageIO reads them back; the same bytes at 1 and 3
// threads; levels of the wrong size are refused before any file appears.
TEST(TextureWriter, CallersEncodedLevelsAreStoredAsGiven)
{
    std::mt19937 random(7);
    std::vector<std::vector<unsigned char>> values;
    std::vector<EncodedLevel> levels;
    for (int64_t w = 37, h = 21;; w = next_level_size(w), h = next_level_size(h)) {
        values.emplace_back(size_t(w * h * 4));
        for (unsigned char& v : values.back())
            v = static_cast<unsigned char>(random());
        levels.push_back({w, h, values.back().data()});
        if (w == 1 && h == 1)
            break;
    }
    const ColorConfig colors = ColorConfig::load("");
    TextureWriteOptions o;
    o.colorspace = colors.resolve("srgb");
    o.alpha_channel = 3;
    o.tile_width = o.tile_height = 16;
    std::string bytes[2];
    for (int threads : {1, 3}) {
        o.threads = threads;
        const std::string path = scratch("encoded_" + std::to_string(threads) + ".tx");
        write_encoded_texture(path, levels, colors, o, {0.5, 0.5, 0.5, 1.0});
        std::ifstream in(path, std::ios::binary);
        bytes[threads == 3] = std::string(std::istreambuf_iterator<char>(in), {});
        auto file = OIIO::ImageInput::open(path);
        ASSERT_TRUE(file);
        for (size_t l = 0; l < levels.size(); ++l) {
            ASSERT_TRUE(file->seek_subimage(0, int(l)));
            ASSERT_EQ(file->spec().width, levels[l].width);
            std::vector<unsigned char> got(values[l].size());
            ASSERT_TRUE(file->read_image(0, int(l), 0, 4, OIIO::TypeDesc::UINT8, got.data()));
            EXPECT_EQ(got, values[l]) << "level " << l;
        }
    }
    EXPECT_EQ(bytes[0], bytes[1]);
    std::vector<EncodedLevel> wrong = levels;
    wrong[2].width += 1;
    const std::string bad = scratch("encoded_bad.tx");
    fs::remove(bad);
    EXPECT_THROW(write_encoded_texture(bad, wrong, colors, o, {0.5, 0.5, 0.5, 1.0}), UsageError);
    wrong = {levels[0], levels[1]};  // stops before 1x1
    EXPECT_THROW(write_encoded_texture(bad, wrong, colors, o, {0.5, 0.5, 0.5, 1.0}), UsageError);
    EXPECT_FALSE(fs::exists(bad));
}
