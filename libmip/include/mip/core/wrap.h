// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Wrap modes say what an index outside [0, n) of an axis reads:
//   black    - zero (weights are not renormalised)
//   clamp    - the nearest edge pixel
//   periodic - j mod n
//   mirror   - -j-1 and 2n-j-1: reflected, the edge pixel repeated
// The names are those OpenImageIO's TextureSystem uses in the "wrapmodes" attribute.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace mip {

enum class WrapMode { Black, Clamp, Periodic, Mirror };

struct WrapInfo {
    WrapMode mode;
    std::string_view name;
    std::string_view description;
};

inline constexpr std::array<WrapInfo, 4> wrap_table{{
    {WrapMode::Black, "black", "outside reads zero"},
    {WrapMode::Clamp, "clamp", "outside reads the nearest edge pixel"},
    {WrapMode::Periodic, "periodic", "the image repeats"},
    {WrapMode::Mirror, "mirror", "the image is reflected at its edges"},
}};

std::string_view to_string(WrapMode mode);
std::optional<WrapMode> parse_wrap(std::string_view name);
// "black, clamp, periodic, mirror"
std::string wrap_names(std::string_view separator = ", ");

// The index in [0, n) that index j reads, or -1 for black outside the image.
int64_t wrap_index(WrapMode mode, int64_t j, int64_t n);

}  // namespace mip
