// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
// mipkit's own Targa, BMP, Photoshop and Radiance HDR decoders
// (io/raster_readers.h), alone: what they decline goes to OpenImageIO in the
// tools, whose PSD layer loader takes 26 s on some 600-byte files under
// AddressSanitizer's slow unwinder; the oiio target fuzzes that hand-over. The first byte picks the
// format; BMP, PSD and HDR files get their signature, a Targa (which has
// none) its extension.
#include "read_every_way.h"

#include <array>
#include <cstring>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    if (size == 0)
        return 0;
    static const std::array<const char*, 4> names = {"in.tga", "in.bmp", "in.hdr", "in.psd"};
    const int pick = data[0] % 4;
    std::vector<uint8_t> bytes(data + 1, data + size);
    if (pick == 1) {
        if (bytes.size() < 2)
            bytes.resize(2);
        bytes[0] = 'B';
        bytes[1] = 'M';
    } else if (pick == 3) {
        if (bytes.size() < 4)
            bytes.resize(4);
        std::memcpy(bytes.data(), "8BPS", 4);
    } else if (pick == 2) {
        static const char signature[] = "#?RADIANCE";
        if (bytes.size() < 10)
            bytes.resize(10);
        std::memcpy(bytes.data(), signature, 10);
    }
    fuzz::read_direct_only(names[size_t(pick)], bytes.data(), bytes.size());
    return 0;
}
