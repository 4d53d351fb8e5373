// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
// mipkit's PNG reader (libpng called directly, mipkit's row arithmetic and
// background decoding): the bytes as a file that starts as a PNG does.
#include "read_every_way.h"

#include <cstring>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    static const uint8_t signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    std::vector<uint8_t> bytes(data, data + size);
    if (bytes.size() < 8)
        bytes.resize(8);
    std::memcpy(bytes.data(), signature, 8);
    fuzz::read_every_way("in.png", bytes.data(), bytes.size(), false);
    return 0;
}
