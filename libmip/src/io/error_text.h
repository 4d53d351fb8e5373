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

}  // namespace mip::detail
