// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// Recorded hashes, update decisions, dependency files and batches.

#include "mip/core/error.h"
#include "mip/jobs/make_texture.h"
#include "job_util.h"
#include "test_util.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace mip;
using namespace jobtest;

TEST(Update, HashesAndUpdateDecisions)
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

// An output cut after its header (a copy interrupted) still records its
// key in the header, but is made again: the key of a file that does not
// hold what it declares is not read.
TEST(Update, AnOutputCutShortIsMadeAgain)
{
    const std::string input = scratch("u_cut.png");
    fs::copy_file(testutil::data_dir() + "/photo_500.png", input, fs::copy_options::overwrite_existing);
    for (const char* name : {"u_cut.tx", "u_cut.exr", "u_cut.ktx2"}) {
        SCOPED_TRACE(name);
        MakeTextureOptions job;
        job.input = input;
        job.output = scratch(name);
        job.update = true;
        fs::remove(job.output);
        const MakeTextureResult first = make_texture(job);
        ASSERT_EQ(read_recorded(job.output, "mipkit:hash"), first.hash);
        // KTX2 stores level 0 last, TIFF and OpenEXR (mkmip's) first: cut a
        // tenth at the end and a byte at the end, both past the header.
        const uint64_t size = fs::file_size(job.output);
        for (const uint64_t cut : {size - size / 10, size - 1}) {
            fs::resize_file(job.output, cut);
            EXPECT_EQ(read_recorded(job.output, "mipkit:hash"), "") << "cut to " << cut;
            EXPECT_FALSE(make_texture(job).skipped) << "cut to " << cut;
            EXPECT_EQ(fs::file_size(job.output), size);
            EXPECT_TRUE(make_texture(job).skipped);
        }
    }
}

TEST(Update, DepfileAndBatch)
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
