// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// OpenImageIO's error texts can run to several lines; mipkit's errors are one.

#include <string>

namespace mip::detail {

// The first line of an error text, or "unknown error" when there is none.
inline std::string first_line(std::string text)
{
    const size_t nl = text.find('\n');
    if (nl != std::string::npos)
        text.resize(nl);
    return text.empty() ? "unknown error" : text;
}

// Text from a file (a name in a header) as it may appear in an error: its
// printable ASCII, every other byte as \xNN, at most `most` bytes of it.
inline std::string printable(const std::string& text, size_t most = 40)
{
    static const char hex[] = "0123456789abcdef";
    std::string out;
    for (size_t i = 0; i < text.size() && i < most; ++i) {
        const auto c = static_cast<unsigned char>(text[i]);
        if (c >= 0x20 && c < 0x7f && c != '\\') {
            out += char(c);
        } else {
            out += "\\x";
            out += hex[c >> 4];
            out += hex[c & 15];
        }
    }
    return text.size() > most ? out + "..." : out;
}

}  // namespace mip::detail
