// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// Reading leaves the process's streams alone: codecs report through their own
// handlers, per call. Another thread logging to stderr while images are read
// (directly, through the OpenImageIO module, damaged ones too) and textures
// made must find every one of its lines there, and nothing else (a library
// that pointed file descriptor 2 at /dev/null while it read, as mipkit once
// did, loses them).

#include "mip/core/error.h"
#include "io/loaded_image.h"
#include "mip/jobs/make_texture.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

using namespace mip;

TEST(Stderr, AnotherThreadsLinesSurviveEveryRead)
{
    const std::string log = testutil::scratch("stderr_log.txt");
    const std::string bad = testutil::scratch("stderr_bad.png");
    {
        // A PNG signature and a damaged header: libpng complains.
        std::ofstream out(bad, std::ios::binary);
        out << "\x89PNG\r\n\x1a\n" << std::string(40, '\x7f');
    }
    const std::string garbage = testutil::scratch("stderr_garbage.ppm");
    {
        std::ofstream out(garbage, std::ios::binary);
        out << "P6\n12 x 34\n255\n" << std::string(64, 'x');  // a bad header, through the OIIO module
    }
    std::fflush(stderr);
    const int saved = dup(STDERR_FILENO);
    const int file = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ASSERT_GE(saved, 0);
    ASSERT_GE(file, 0);
    ASSERT_GE(dup2(file, STDERR_FILENO), 0);
    close(file);

    constexpr int lines = 300;
    std::atomic<bool> reading{true};
    std::thread logger([&] {
        for (int k = 0; k < lines; ++k) {
            const std::string line = "logger line " + std::to_string(k) + "\n";
            EXPECT_EQ(write(STDERR_FILENO, line.data(), line.size()), ssize_t(line.size()));
            std::this_thread::sleep_for(std::chrono::microseconds(reading ? 500 : 0));
        }
    });
    int reads = 0, errors = 0;
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(150);
    while (std::chrono::steady_clock::now() < until) {
        (void)read_image(testutil::data_dir() + "/photo_500.png");
        (void)read_image(testutil::data_dir() + "/cutout_301x203.png");
        for (const std::string& path : {bad, garbage}) {
            try {
                (void)read_image(path);
            } catch (const Error&) {
                ++errors;
            }
            try {
                (void)read_texture_header(path);
            } catch (const Error&) {
                ++errors;
            }
        }
        MakeTextureOptions job;
        job.input = bad;
        job.output = testutil::scratch("stderr_out.tx");
        try {
            make_texture(job);
        } catch (const Error&) {
            ++errors;
        }
        ++reads;
    }
    reading = false;
    logger.join();
    std::fflush(stderr);
    dup2(saved, STDERR_FILENO);
    close(saved);

    EXPECT_GT(reads, 0);
    EXPECT_EQ(errors, reads * 5);
    std::ifstream in(log);
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    for (int k = 0; k < lines; ++k)
        EXPECT_NE(text.find("logger line " + std::to_string(k) + "\n"), std::string::npos) << "line " << k << " lost";
    // And no codec wrote there: their complaints are in the errors thrown.
    std::istringstream each(text);
    for (std::string line; std::getline(each, line);)
        EXPECT_EQ(line.rfind("logger line ", 0), 0u) << "not the logger's: " << line;
}
