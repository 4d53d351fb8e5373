// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// mkmip in asset builds: non-finite values, clamping, alpha bleeding and
// coverage, normal maps, detection, recorded hashes and update decisions,
// dependency files, batches, tiny inputs.

#include "mip/texture/alpha_coverage.h"
#include "mip/core/error.h"
#include "mip/core/hash.h"
#include "mip/jobs/make_texture.h"
#include "mip/core/nonfinite.h"
#include "test_util.h"

#include <Imath/half.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

using namespace mip;
namespace fs = std::filesystem;

namespace {

std::string scratch(const std::string& name)
{
    fs::create_directories(testutil::scratch_dir() + "/pipeline");
    return testutil::scratch_dir() + "/pipeline/" + name;
}

template <class T>
void write_image(const std::string& path, int w, int h, int channels, const std::vector<T>& px, OIIO::TypeDesc type,
                 int alpha = -1)
{
    auto out = OIIO::ImageOutput::create(path);
    ASSERT_TRUE(out) << path;
    OIIO::ImageSpec spec(w, h, channels, type);
    spec.alpha_channel = alpha;
    if (channels == 4 && alpha < 0)
        spec.channelnames = {"R", "G", "B", "Z"};
    ASSERT_TRUE(out->open(path, spec));
    ASSERT_TRUE(out->write_image(type, px.data()));
    out->close();
}

struct Level {
    int w, h, c;
    std::vector<float> px;
    float at(int x, int y, int ch) const { return px[size_t((y * w + x) * c + ch)]; }
};

std::vector<Level> read_levels(const std::string& path)
{
    std::vector<Level> levels;
    auto in = OIIO::ImageInput::open(path);
    EXPECT_TRUE(in) << path;
    if (!in)
        return levels;
    for (int l = 0; in->seek_subimage(0, l); ++l) {
        const OIIO::ImageSpec& s = in->spec();
        Level level{s.width, s.height, s.nchannels, std::vector<float>(size_t(s.image_pixels()) * size_t(s.nchannels))};
        in->read_image(0, l, 0, s.nchannels, OIIO::TypeDesc::FLOAT, level.px.data());
        levels.push_back(std::move(level));
    }
    return levels;
}

std::string attribute(const std::string& path, const std::string& key)
{
    auto in = OIIO::ImageInput::open(path);
    return in ? in->spec().get_string_attribute(key) : "";
}

}  // namespace

TEST(Pipeline, NonFiniteScanAndReplace)
{
    Image img(3, 3, 1);
    for (size_t i = 0; i < 9; ++i)
        img.data()[i] = float(i);
    img.at(1, 1, 0) = std::numeric_limits<float>::quiet_NaN();
    img.at(2, 2, 0) = std::numeric_limits<float>::infinity();
    const NonFiniteScan scan = scan_nonfinite(img.view(), 2);
    EXPECT_EQ(scan.count, 2u);
    EXPECT_EQ(scan.first_x, 1);
    EXPECT_EQ(scan.first_y, 1);
    Image fill = img;
    EXPECT_EQ(replace_nonfinite(fill.view(), NanPolicy::Fill, 2), 2u);
    // Centre: finite neighbours 0 1 2 3 5 6 7 (8 is Inf) -> mean 24/7.
    EXPECT_FLOAT_EQ(fill.at(1, 1, 0), 24.0f / 7.0f);
    // Corner (2,2): neighbours (1,1) NaN, (2,1)=5, (1,2)=7 -> 6.
    EXPECT_FLOAT_EQ(fill.at(2, 2, 0), 6.0f);
    Image black = img;
    EXPECT_EQ(replace_nonfinite(black.view(), NanPolicy::Black, 1), 2u);
    EXPECT_EQ(black.at(1, 1, 0), 0.0f);
}

TEST(Pipeline, NanPolicies)
{
    std::vector<float> px(16 * 8 * 3, 0.5f);
    px[size_t((3 * 16 + 5) * 3 + 1)] = std::numeric_limits<float>::quiet_NaN();
    px[size_t((6 * 16 + 2) * 3 + 0)] = -std::numeric_limits<float>::infinity();
    const std::string input = scratch("nan.exr");
    write_image(input, 16, 8, 3, px, OIIO::TypeDesc::FLOAT);
    MakeTextureOptions job;
    job.input = input;
    job.output = scratch("nan_out.exr");
    fs::remove(job.output);
    try {
        make_texture(job);
        ADD_FAILURE() << "NaN accepted";
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("2 non-finite values"), std::string::npos) << what;
        EXPECT_NE(what.find("x=5 y=3 channel 1"), std::string::npos) << what;
    }
    EXPECT_FALSE(fs::exists(job.output));
    job.nan = NanPolicy::Fill;
    const MakeTextureResult r = make_texture(job);
    EXPECT_EQ(r.replaced, 2u);
    for (const Level& l : read_levels(job.output))
        for (float v : l.px) {
            ASSERT_TRUE(std::isfinite(v));
            EXPECT_NEAR(v, 0.5f, 1e-6f);  // filled from 0.5 neighbours
        }
    job.nan = NanPolicy::Black;
    EXPECT_EQ(make_texture(job).replaced, 2u);
    EXPECT_EQ(read_levels(job.output)[0].at(5, 3, 1), 0.0f);
}

TEST(Pipeline, NegativeLobesClampedColourDataUntouchedHalfRange)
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

TEST(Pipeline, ColourUnderZeroAlphaNeverBleeds)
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

TEST(Pipeline, AlphaCoverageIsPreservedPerLevel)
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

TEST(Pipeline, NormalMapsStayUnitLength)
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

TEST(Pipeline, Detection)
{
    // Constant RGBA, opaque: one small level, alpha dropped, one channel.
    std::vector<unsigned char> px(size_t(200 * 100 * 4));
    for (size_t i = 0; i < px.size(); i += 4) {
        px[i] = px[i + 1] = px[i + 2] = 90;
        px[i + 3] = 255;
    }
    write_image(scratch("flat.png"), 200, 100, 4, px, OIIO::TypeDesc::UINT8, 3);
    MakeTextureOptions job;
    job.input = scratch("flat.png");
    job.output = scratch("flat.tx");
    job.constant_detect = job.opaque_detect = job.monochrome_detect = true;
    const MakeTextureResult r = make_texture(job);
    EXPECT_EQ(r.detected, (std::vector<std::string>{"opaque", "monochrome", "constant"}));
    const auto levels = read_levels(job.output);
    ASSERT_EQ(levels.size(), 1u);
    EXPECT_EQ(levels[0].w, 64);
    EXPECT_EQ(levels[0].h, 64);
    EXPECT_EQ(levels[0].c, 1);
    EXPECT_NEAR(levels[0].px[0] * 255, 90.0f, 1e-3);
    EXPECT_NE(attribute(job.output, "oiio:ConstantColor").find("0.352941"), std::string::npos)
        << attribute(job.output, "oiio:ConstantColor");
    // Not constant, not opaque, colourful: nothing detected, all kept.
    job.input = testutil::data_dir() + "/cutout_301x203.png";
    const MakeTextureResult none = make_texture(job);
    EXPECT_TRUE(none.detected.empty());
    EXPECT_EQ(read_levels(job.output)[0].c, 4);
}

// The digest of bytes fed in pieces is the whole buffer's, whatever the pieces
// (lengths either side of the 1 MiB chunks, empty pieces, one byte at a time
// across a chunk boundary), and depends on every byte and the length.
TEST(Pipeline, DigestStreamMatchesTheWholeBuffer)
{
    std::mt19937 rng(11);
    constexpr size_t mib = size_t(1) << 20;
    for (size_t bytes : {size_t(0), size_t(1), mib - 1, mib, mib + 1, 3 * mib + mib / 2}) {
        std::vector<unsigned char> data(bytes);
        for (unsigned char& b : data)
            b = static_cast<unsigned char>(rng());
        const Digest whole = digest(data.data(), data.size(), 2);
        DigestStream stream;
        for (size_t at = 0; at < bytes;) {
            size_t n = std::min<size_t>(bytes - at, rng() % 300000);
            if (at + 8 > mib && at < mib + 8)
                n = std::min<size_t>(n, 1);  // byte by byte over the first boundary
            stream.add(data.data() + at, n);
            at += n;
        }
        EXPECT_EQ(stream.finish(), whole) << bytes << " bytes";
        if (bytes > 0) {
            DigestStream changed;
            data[bytes / 2] ^= 1;
            changed.add(data.data(), data.size());
            EXPECT_NE(changed.finish(), whole) << bytes << " bytes";
        }
    }
    DigestStream empty, zero;
    const unsigned char nul = 0;
    zero.add(&nul, 1);
    EXPECT_NE(empty.finish(), zero.finish());
}

TEST(Pipeline, HashesAndUpdateDecisions)
{
    const std::string input = scratch("u.png");
    fs::copy_file(testutil::data_dir() + "/photo_500.png", input, fs::copy_options::overwrite_existing);
    MakeTextureOptions job;
    job.input = input;
    job.output = scratch("u.tx");
    job.update = true;
    fs::remove(job.output);
    const MakeTextureResult first = make_texture(job);
    EXPECT_FALSE(first.skipped);
    EXPECT_EQ(first.hash.size(), 32u);
    EXPECT_NE(first.options.find("filter=box"), std::string::npos);
    const auto written = fs::last_write_time(job.output);
    // Same input and options: skipped, the output not touched.
    const MakeTextureResult again = make_texture(job);
    EXPECT_TRUE(again.skipped);
    EXPECT_EQ(again.hash, first.hash);
    EXPECT_EQ(fs::last_write_time(job.output), written);
    // A newer input time alone changes nothing.
    fs::last_write_time(input, fs::file_time_type::clock::now());
    EXPECT_TRUE(make_texture(job).skipped);
    // An option that changes the file: rebuilt.
    job.filter = FilterKind::Lanczos3;
    EXPECT_FALSE(make_texture(job).skipped);
    EXPECT_TRUE(make_texture(job).skipped);
    // One pixel changed under the same time stamp: rebuilt.
    {
        auto in = OIIO::ImageInput::open(input);
        std::vector<unsigned char> px(500 * 500 * 3);
        in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, px.data());
        in->close();
        px[12345] ^= 1;
        const auto stamp = fs::last_write_time(input);
        write_image(input, 500, 500, 3, px, OIIO::TypeDesc::UINT8);
        fs::last_write_time(input, stamp);
    }
    const MakeTextureResult changed = make_texture(job);
    EXPECT_FALSE(changed.skipped);
    EXPECT_NE(changed.hash, first.hash);
    EXPECT_EQ(attribute(job.output, "mipkit:hash"), "");  // TIFF keeps it in the description...
    EXPECT_EQ(read_recorded(job.output, "mipkit:hash"), changed.hash);  // ...where it is found
    // OpenEXR keeps the same keys as attributes.
    job.output = scratch("u.exr");
    const MakeTextureResult exr = make_texture(job);
    EXPECT_EQ(attribute(job.output, "mipkit:hash"), exr.hash);
    EXPECT_EQ(attribute(job.output, "mipkit:options"), exr.options);
}

TEST(Pipeline, DepfileAndBatch)
{
    const std::string dir = scratch("batch");
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::vector<MakeTextureOptions> jobs;
    for (const char* name : {"photo_500.png", "missing.png", "cutout_301x203.png"}) {
        MakeTextureOptions job;
        job.input = std::string(name) == "missing.png" ? dir + "/missing.png" : testutil::data_dir() + "/" + name;
        job.output = dir + "/" + fs::path(name).stem().string() + ".tx";
        jobs.push_back(job);
    }
    const BatchResult batch = make_textures(jobs, 2);
    EXPECT_TRUE(batch.errors[0].empty());
    EXPECT_NE(batch.errors[1].find("no such file"), std::string::npos);
    EXPECT_TRUE(batch.errors[2].empty());
    EXPECT_TRUE(fs::exists(dir + "/photo_500.tx"));
    EXPECT_FALSE(fs::exists(dir + "/missing.tx"));
    EXPECT_TRUE(fs::exists(dir + "/cutout_301x203.tx"));
    // A batch writes what single jobs write.
    MakeTextureOptions single = jobs[0];
    single.output = dir + "/single.tx";
    single.threads = 1;
    make_texture(single);
    std::ifstream a(single.output, std::ios::binary), b(jobs[0].output, std::ios::binary);
    std::stringstream sa, sb;
    sa << a.rdbuf();
    sb << b.rdbuf();
    EXPECT_EQ(sa.str(), sb.str());

    write_depfile(dir + "/deps.d", {{dir + "/a b.tx", {dir + "/a b.png", "/etc/ocio#1.ocio"}}, {"x.tx", {"x.png"}}});
    std::ifstream d(dir + "/deps.d");
    std::stringstream text;
    text << d.rdbuf();
    EXPECT_EQ(text.str(), dir + "/a\\ b.tx: " + dir + "/a\\ b.png /etc/ocio\\#1.ocio\nx.tx: x.png\n");
}

TEST(Pipeline, TinyAndSkinnyInputs)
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

std::string file_bytes(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

}  // namespace

TEST(Pipeline, StreamingLevelZeroWritesTheSameBytes)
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
                    job.output = scratch(std::string("mem") + ext);
                    job.stream_above_bytes = -1;
                    const MakeTextureResult mem = make_texture(job);
                    job.output = scratch(std::string("str") + ext);
                    job.stream_above_bytes = 0;
                    const MakeTextureResult str = make_texture(job);
                    ASSERT_EQ(file_bytes(scratch(std::string("mem") + ext)), file_bytes(job.output))
                        << input << " " << to_string(f) << " " << to_string(wrap) << " " << ext;
                    EXPECT_EQ(mem.level_sizes, str.level_sizes);
                    EXPECT_EQ(mem.clamped, str.clamped);
                    EXPECT_EQ(mem.replaced, str.replaced);
                    ++compared;
                }
    EXPECT_EQ(compared, 54);
    // Streaming fails on NaN like the in-memory path, naming the same position.
    MakeTextureOptions strict;
    strict.input = hdr;
    strict.output = scratch("strict.exr");
    strict.stream_above_bytes = 0;
    std::string streamed, in_memory;
    try {
        make_texture(strict);
    } catch (const Error& e) {
        streamed = e.what();
    }
    strict.stream_above_bytes = -1;
    try {
        make_texture(strict);
    } catch (const Error& e) {
        in_memory = e.what();
    }
    EXPECT_FALSE(streamed.empty());
    EXPECT_EQ(streamed, in_memory);
    EXPECT_FALSE(fs::exists(strict.output));
}

TEST(Pipeline, StreamingReleasesRowsWithoutChangingBytes)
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
            job.stream_above_bytes = -1;
            const MakeTextureResult mem = make_texture(job);
            job.output = scratch("wide_str.tx");
            job.stream_above_bytes = 0;
            job.threads = int(1 + case_number++ % 3);
            const MakeTextureResult str = make_texture(job);
            ASSERT_TRUE(file_bytes(scratch("wide_mem.tx")) == file_bytes(scratch("wide_str.tx")))
                << input << " " << to_string(filter) << " " << to_string(wrap);
            EXPECT_EQ(mem.hash, str.hash) << input;
        }
    // What the TIFF's lazy pass recorded is what an update finds up to date.
    MakeTextureOptions again;
    again.input = scratch("wide8.tif");
    again.output = scratch("wide_str.tx");
    again.stream_above_bytes = 0;
    make_texture(again);
    again.update = true;
    EXPECT_TRUE(make_texture(again).skipped);
}
