// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "io/exr_header_check.h"

#include "io/error_text.h"
#include "mip/core/error.h"

#include <cstdint>
#include <cstring>
#include <fstream>

namespace mip::detail {

namespace {

// A null-terminated name of at most 255 characters; false at the end of the
// file or when none ends in time.
bool read_name(std::ifstream& in, std::string& name)
{
    name.clear();
    for (char c; in.get(c);) {
        if (c == '\0')
            return true;
        if (name.size() == 255)
            return false;
        name += c;
    }
    return false;
}

}  // namespace

void check_exr_headers(const std::string& path)
{
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in)
        return;  // the reader says why
    const int64_t size = int64_t(in.tellg());
    in.seekg(0);
    unsigned char start[8];
    if (!in.read(reinterpret_cast<char*>(start), 8) || start[0] != 0x76 || start[1] != 0x2f || start[2] != 0x31 ||
        start[3] != 0x01)
        return;
    const bool multipart = start[5] & 0x10;
    const auto bad = [&](const std::string& why) { return Error(path + ": corrupt OpenEXR header: " + why); };
    std::string name, type, shown;
    for (int header = 0;; ++header) {
        for (int attributes = 0;; ++attributes) {
            if (!read_name(in, name))
                throw bad("an attribute name runs past the end of the file");
            if (name.empty())
                break;
            shown = printable(name);
            if (!read_name(in, type))
                throw bad("attribute '" + shown + "' has no type");
            unsigned char b[4];
            if (!in.read(reinterpret_cast<char*>(b), 4))
                throw bad("attribute '" + shown + "' has no size");
            const int64_t length = int64_t(int32_t(uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 |
                                                   uint32_t(b[3]) << 24));
            const int64_t at = int64_t(in.tellg());
            if (length < 0 || length > size - at)
                throw bad("attribute '" + shown + "' claims " + std::to_string(length) + " bytes, past the end of the file");
            in.seekg(length, std::ios::cur);
        }
        // A multi-part file's headers end with an empty one.
        if (!multipart || in.peek() == 0 || !in)
            return;
    }
}

}  // namespace mip::detail
