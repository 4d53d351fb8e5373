// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Small helpers shared by the tests.

#include "mip/core/image.h"
#include "mip/texture/pyramid.h"
#include "reference.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

namespace testutil {

// Pyramid options by position, as the tests spell them (PyramidOptions has a
// callback member that brace initialisation would leave unnamed).
inline mip::PyramidOptions pyramid_options(mip::FilterKind filter, mip::WrapMode wrap_s = mip::WrapMode::Clamp,
                                           mip::WrapMode wrap_t = mip::WrapMode::Clamp, int threads = 0)
{
    mip::PyramidOptions o;
    o.filter = filter;
    o.wrap_s = wrap_s;
    o.wrap_t = wrap_t;
    o.threads = threads;
    return o;
}

inline mip::Image random_image(int64_t w, int64_t h, int channels, uint32_t seed, float lo = 0.0f,
                               float hi = 1.0f)
{
    mip::Image img(w, h, channels);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> dist(lo, hi);
    for (size_t i = 0; i < img.size(); ++i)
        img.data()[i] = dist(rng);
    return img;
}

inline ref::Image to_ref(const mip::Image& img)
{
    ref::Image out{img.width(), img.height(), img.channels(), {}};
    out.px.assign(img.data(), img.data() + img.size());
    return out;
}

// Where the data/ folder of the source tree is (set by CMake).
inline std::string data_dir() { return MIP_TEST_DATA_DIR; }
inline std::string scratch_dir() { return MIP_TEST_SCRATCH_DIR; }

// A whole file's bytes.
inline std::string read_file(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A path in the scratch directory (created on first use).
inline std::string scratch(const std::string& name)
{
    std::filesystem::create_directories(scratch_dir());
    return scratch_dir() + "/" + name;
}

// Writes float pixels (spec.nchannels interleaved) through OIIO as the spec says.
inline void write_oiio_image(const std::string& path, const OIIO::ImageSpec& spec, const std::vector<float>& px)
{
    auto out = OIIO::ImageOutput::create(path);
    ASSERT_TRUE(out && out->open(path, spec)) << path;
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px.data())) << path;
    out->close();
}

}  // namespace testutil
