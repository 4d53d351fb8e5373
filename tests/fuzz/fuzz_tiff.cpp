// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
// mipkit's TIFF reader (libtiff called directly; mipkit's strip, tile and
// channel arithmetic, lazy strip reads): the bytes as a file that starts as a
// little- or big-endian TIFF does.
#include "read_every_way.h"

#include <cstring>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    std::vector<uint8_t> bytes(data, data + size);
    if (bytes.size() < 8)
        bytes.resize(8);
    const bool big = bytes[0] == 'M';
    const uint8_t magic[4] = {uint8_t(big ? 'M' : 'I'), uint8_t(big ? 'M' : 'I'), uint8_t(big ? 0 : 42),
                              uint8_t(big ? 42 : 0)};
    std::memcpy(bytes.data(), magic, 4);
    fuzz::read_every_way("in.tif", bytes.data(), bytes.size());
    return 0;
}
