// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
// The path that hands every other format to the OpenImageIO module: its
// loading, error handling and hand-over of the pixels (not OIIO's decoders,
// which OpenImageIO fuzzes). The first byte picks the file's extension, so
// OIIO picks its reader by name as it does for a user's file; bytes that would
// start as a PNG, TIFF or OpenEXR file are changed so the module gets them.
#include "read_every_way.h"

#include <array>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    static const std::array<const char*, 8> names = {"in.jpg", "in.bmp", "in.hdr", "in.tga",
                                                     "in.pnm", "in.gif", "in.dds", "in.psd"};
    if (size == 0)
        return 0;
    std::vector<uint8_t> bytes(data + 1, data + size);
    if (bytes.size() >= 4 && ((bytes[0] == 0x89 && bytes[1] == 'P') || (bytes[0] == 'I' && bytes[1] == 'I') ||
                              (bytes[0] == 'M' && bytes[1] == 'M') || (bytes[0] == 0x76 && bytes[1] == 0x2f)))
        bytes[0] ^= 0x40;
    const std::string name = names[data[0] % names.size()];
    // OIIO's GIF reader decodes the first frame into a canvas of the size the
    // header claims while opening, before mipkit sees the size (1.45 GB for a
    // 297-byte file): OIIO's decoder, skipped here above 2^24 pixels.
    if (name == "in.gif" && bytes.size() >= 10 &&
        double(bytes[6] | bytes[7] << 8) * double(bytes[8] | bytes[9] << 8) > double(1 << 24))
        return 0;
    fuzz::read_every_way(name, bytes.data(), bytes.size());
    return 0;
}
