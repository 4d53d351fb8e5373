// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "fuzz_util.h"

#include "mip/color/color.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace fuzz {

namespace {

struct Scratch {
    std::string path;
    Scratch()
    {
        const std::string base = std::filesystem::is_directory("/dev/shm") ? "/dev/shm" : "/tmp";
        path = base + "/mipkit-fuzz-" + std::to_string(getpid());
        std::filesystem::create_directories(path);
    }
    ~Scratch()
    {
        std::error_code ignored;
        std::filesystem::remove_all(path, ignored);
    }
};

}  // namespace

const std::string& scratch_dir()
{
    static const Scratch scratch;
    return scratch.path;
}

std::string put(const std::string& name, const uint8_t* data, size_t size)
{
    const std::string path = scratch_dir() + "/" + name;
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
    out.close();
    if (!out)
        fail("cannot write " + path);
    return path;
}

const mip::ColorConfig& colors()
{
    static const mip::ColorConfig config = mip::ColorConfig::load("");
    return config;
}

void fail(const std::string& what)
{
    std::fprintf(stderr, "fuzz: %s\n", what.c_str());
    std::fflush(stderr);
    std::abort();
}

bool message_keeps_contract(const std::string& name, const std::string& what)
{
    return what.rfind(name + ": ", 0) == 0 && what.size() > name.size() + 2 &&
           what.find('\n') == std::string::npos && what.find('\r') == std::string::npos;
}

float Bytes::value()
{
    switch (byte() % 16) {
    case 0: return std::numeric_limits<float>::quiet_NaN();
    case 1: return std::numeric_limits<float>::infinity();
    case 2: return -std::numeric_limits<float>::infinity();
    case 3: return std::numeric_limits<float>::denorm_min() * float(1 + byte());
    case 4: return 65504.0f;
    case 5: return -65504.0f;
    case 6: return 1e30f;
    case 7: return any_float();
    default: return float(byte()) / 255.0f * (byte() & 0x80 ? 4.0f : 1.0f);
    }
}

}  // namespace fuzz
