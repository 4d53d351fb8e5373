// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
// mipkit's OpenEXR reader (OpenEXR called directly; scanline and tiled files,
// every compression, mipkit's channel mapping): the bytes as a file that
// starts as an OpenEXR file does.
#include "read_every_way.h"

#include <cstring>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    static const uint8_t magic[4] = {0x76, 0x2f, 0x31, 0x01};
    std::vector<uint8_t> bytes(data, data + size);
    if (bytes.size() < 4)
        bytes.resize(4);
    std::memcpy(bytes.data(), magic, 4);
    fuzz::read_every_way("in.exr", bytes.data(), bytes.size());
    return 0;
}
