// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
// The DDS reader (legacy FourCCs and DX10): header, level placement, blocks,
// decoding, texstrip's tile cache. The bytes get the "DDS " signature.
#include "read_blocks.h"

#include <cstring>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    std::vector<uint8_t> bytes(data, data + size);
    if (bytes.size() < 4)
        bytes.resize(4);
    std::memcpy(bytes.data(), "DDS ", 4);
    fuzz::read_blocks("in.dds", bytes.data(), bytes.size());
    return 0;
}
