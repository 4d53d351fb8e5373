// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
// The KTX2 reader: header, level index, key/value data, zstd frames and their
// declared sizes, blocks, decoding, texstrip's tile cache. The bytes get
// KTX2's 12-byte identifier.
#include "read_blocks.h"

#include <cstring>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    static const uint8_t identifier[12] = {0xAB, 'K', 'T', 'X', ' ', '2', '0', 0xBB, '\r', '\n', 0x1A, '\n'};
    std::vector<uint8_t> bytes(data, data + size);
    if (bytes.size() < 12)
        bytes.resize(12);
    std::memcpy(bytes.data(), identifier, 12);
    fuzz::read_blocks("in.ktx2", bytes.data(), bytes.size());
    return 0;
}
