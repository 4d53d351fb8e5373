// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Helpers of the job tests (tests/jobs, tests/texture): images written
// through OpenImageIO, textures read back level by level.

#include "test_util.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace jobtest {

namespace fs = std::filesystem;

inline std::string scratch(const std::string& name)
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

inline std::vector<Level> read_levels(const std::string& path)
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

inline std::string attribute(const std::string& path, const std::string& key)
{
    auto in = OIIO::ImageInput::open(path);
    return in ? in->spec().get_string_attribute(key) : "";
}

}  // namespace jobtest
