// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Channel names for files whose caller gave none: Y for grey, R, G, B for
// colour, A for the alpha channel, channelN past the fourth.

#include <string>
#include <vector>

namespace mip::detail {

inline std::vector<std::string> default_channel_names(int channels, int alpha_channel)
{
    static const char* rgba[] = {"R", "G", "B", "A"};
    std::vector<std::string> names;
    for (int c = 0; c < channels; ++c) {
        if (c == alpha_channel)
            names.emplace_back("A");
        else if (channels <= 2 && c == 0)
            names.emplace_back("Y");
        else if (c < 4)
            names.emplace_back(rgba[c]);
        else
            names.emplace_back("channel" + std::to_string(c));
    }
    return names;
}

}  // namespace mip::detail
