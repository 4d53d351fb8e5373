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

// A null-terminated name of at most `most` characters (31, or 255 in a file
// flagged as having long names: OpenEXR reads a longer one as a name and the
// start of what follows); false at the end of the file or when none ends in
// time.
bool read_name(std::ifstream& in, std::string& name, size_t most)
{
    name.clear();
    for (char c; in.get(c);) {
        if (c == '\0')
            return true;
        if (name.size() == most)
            return false;
        name += c;
    }
    return false;
}

uint32_t le32(const std::string& bytes, size_t at)
{
    const auto b = [&](size_t i) { return uint32_t(static_cast<unsigned char>(bytes[at + i])); };
    return b(0) | b(1) << 8 | b(2) << 16 | b(3) << 24;
}

// The counts inside a value that OpenEXR allocates by: a preview's width x
// height RGBA pixels, a string vector's string lengths. Both must fit the
// value's size.
// The sizes of the attribute types OpenEXR reads by their layout rather than
// by the size the file gives: a size that differs would put OpenEXR's reading
// somewhere else in the header than this check's.
int64_t fixed_size(const std::string& type)
{
    static const std::pair<const char*, int64_t> sizes[] = {
        {"box2i", 16},         {"box2f", 16},     {"compression", 1}, {"lineOrder", 1}, {"int", 4},
        {"float", 4},          {"double", 8},     {"v2i", 8},         {"v2f", 8},       {"v2d", 16},
        {"v3i", 12},           {"v3f", 12},       {"v3d", 24},        {"m33f", 36},     {"m33d", 72},
        {"m44f", 64},          {"m44d", 128},     {"chromaticities", 32}, {"keycode", 28}, {"timecode", 8},
        {"tiledesc", 9},       {"envmap", 1},     {"rational", 8},    {"deepImageState", 1},
    };
    for (const auto& [name, bytes] : sizes)
        if (type == name)
            return bytes;
    return -1;
}

// A channel list is read entry by entry up to an empty name, whatever its
// size says: each entry must be a name (OpenEXR takes up to 255 characters
// there, long names flagged or not) and its 16 bytes, and the empty name the
// value's last byte.
bool channel_list_fits(const std::string& value)
{
    const size_t most = 255;
    for (size_t at = 0; at < value.size();) {
        const size_t end = value.find('\0', at);
        if (end == std::string::npos || end - at > most)
            return false;
        if (end == at)
            return end + 1 == value.size();
        at = end + 1 + 16;
    }
    return false;
}

template <class Bad>
void check_value(const std::string& value, const std::string& type, const std::string& shown, const Bad& bad)
{
    if (type == "chlist") {
        if (!channel_list_fits(value))
            throw bad("channel list '" + shown + "' does not fill its " + std::to_string(value.size()) + " bytes");
        return;
    }
    if (type == "preview") {
        if (value.size() < 8 || double(le32(value, 0)) * double(le32(value, 4)) * 4.0 != double(value.size() - 8))
            throw bad("preview '" + shown + "' claims other pixels than it holds");
        return;
    }
    for (size_t at = 0; at < value.size();) {
        if (value.size() - at < 4)
            throw bad("string vector '" + shown + "' ends inside a length");
        const int64_t n = int64_t(int32_t(le32(value, at)));
        at += 4;
        if (n < 0 || uint64_t(n) > value.size() - at)
            throw bad("string vector '" + shown + "' claims a string of " + std::to_string(n) + " bytes");
        at += size_t(n);
    }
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
    const size_t most = start[5] & 0x04 ? 255 : 31;
    const auto bad = [&](const std::string& why) { return Error(path + ": corrupt OpenEXR header: " + why); };
    std::string name, type, shown;
    for (int header = 0;; ++header) {
        for (int attributes = 0;; ++attributes) {
            if (!read_name(in, name, most))
                throw bad("an attribute name is not " + std::to_string(most) + " characters or fewer");
            if (name.empty())
                break;
            shown = printable(name);
            if (!read_name(in, type, most))
                throw bad("attribute '" + shown + "' has no type");
            unsigned char b[4];
            if (!in.read(reinterpret_cast<char*>(b), 4))
                throw bad("attribute '" + shown + "' has no size");
            const int64_t length = int64_t(int32_t(uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 |
                                                   uint32_t(b[3]) << 24));
            const int64_t at = int64_t(in.tellg());
            if (length < 0 || length > size - at)
                throw bad("attribute '" + shown + "' claims " + std::to_string(length) + " bytes, past the end of the file");
            const int64_t fixed = fixed_size(type);
            if (fixed >= 0 && length != fixed)
                throw bad("attribute '" + shown + "' of type " + printable(type) + " is " + std::to_string(length) +
                          " bytes, not " + std::to_string(fixed));
            if (type == "preview" || type == "stringvector" || type == "chlist") {
                std::string value(size_t(length), '\0');
                if (!in.read(value.data(), length))
                    throw bad("attribute '" + shown + "' runs past the end of the file");
                check_value(value, type, shown, bad);
            } else {
                in.seekg(length, std::ios::cur);
            }
        }
        // A multi-part file's headers end with an empty one.
        if (!multipart || in.peek() == 0 || !in)
            return;
    }
}

}  // namespace mip::detail
