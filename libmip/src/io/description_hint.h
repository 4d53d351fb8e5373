// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// KEY=VALUE words in a TIFF ImageDescription, where mkmip records mipkit:* and
// OIIO looks for its oiio:* hints.

#include <sstream>
#include <string>

namespace mip::detail {

// The VALUE of the first word KEY=VALUE, or "".
inline std::string description_hint(const std::string& description, const std::string& key)
{
    std::istringstream words(description);
    std::string word;
    const std::string prefix = key + "=";
    while (words >> word)
        if (word.rfind(prefix, 0) == 0)
            return word.substr(prefix.size());
    return "";
}

}  // namespace mip::detail
