// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
// mipkit's JPEG reader (libjpeg-turbo's TurboJPEG called directly, and what it
// declines to OpenImageIO): the bytes as a file that starts as a JPEG does.
#include "read_every_way.h"

#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    std::vector<uint8_t> bytes(data, data + size);
    if (bytes.size() < 3)
        bytes.resize(3);
    bytes[0] = 0xff;
    bytes[1] = 0xd8;
    bytes[2] = 0xff;
    fuzz::read_every_way("in.jpg", bytes.data(), bytes.size(), false);
    return 0;
}
