// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// bench/block/encode_image FORMAT EFFORT IN.rgba WIDTH HEIGHT OUT.blocks:
// mipkit's encoder (mip::encode_blocks, one thread) on a raw RGBA image of
// whole blocks (for bc6h, raw RGB half floats); prints the encoding's
// seconds. Built and run by bench/bc_vs_peers.sh and bench/bc6h_vs_ispc.sh,
// which time the peers the same way in Python.
#include "mip/block/block_format.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <vector>

int main(int argc, char** argv)
{
    if (argc != 7) {
        std::fprintf(stderr, "usage: encode_image FORMAT EFFORT IN.rgba WIDTH HEIGHT OUT.blocks\n");
        return 2;
    }
    const auto format = mip::parse_block_format(argv[1]);
    const int effort = std::atoi(argv[2]);
    const int64_t w = std::atoll(argv[4]), h = std::atoll(argv[5]);
    if (!format || !mip::info(*format).encoded || w % 4 || h % 4)
        return 2;
    const int n = mip::info(*format).channels;
    std::vector<uint8_t> texels(size_t(w * h * n * mip::info(*format).value_bytes));
    if (mip::info(*format).value_bytes == 2) {  // the file is the texels
        std::ifstream(argv[3], std::ios::binary)
            .read(reinterpret_cast<char*>(texels.data()), std::streamsize(texels.size()));
    } else {
        std::vector<uint8_t> rgba(size_t(w * h * 4));
        std::ifstream(argv[3], std::ios::binary)
            .read(reinterpret_cast<char*>(rgba.data()), std::streamsize(rgba.size()));
        for (size_t i = 0; i < size_t(w * h); ++i)
            for (int c = 0; c < n; ++c)
                texels[i * size_t(n) + size_t(c)] = rgba[i * 4 + size_t(c)];
    }
    std::vector<uint8_t> blocks(size_t(mip::block_level_bytes(*format, w, h)));
    const auto start = std::chrono::steady_clock::now();
    mip::encode_blocks(*format, texels.data(), w, h, w * n, effort, blocks.data());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::ofstream(argv[6], std::ios::binary).write(reinterpret_cast<const char*>(blocks.data()),
                                                   std::streamsize(blocks.size()));
    std::printf("%.6f\n", seconds);
    return 0;
}
