// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Stored pixel data types of textures. Pixels inside libmip are always float;
// these name what a file holds. Integer types are normalised: code k of an
// N-bit type stands for k / (2^N - 1).

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace mip {

enum class PixelType { UInt8, UInt16, Half, Float };

struct PixelTypeInfo {
    PixelType type;
    std::string_view name;
    size_t bytes;
    bool is_integer;
};

inline constexpr std::array<PixelTypeInfo, 4> pixel_type_table{{
    {PixelType::UInt8, "uint8", 1, true},
    {PixelType::UInt16, "uint16", 2, true},
    {PixelType::Half, "half", 2, false},
    {PixelType::Float, "float", 4, false},
}};

const PixelTypeInfo& info(PixelType type);
std::string_view to_string(PixelType type);
std::optional<PixelType> parse_pixel_type(std::string_view name);
std::string pixel_type_names(std::string_view separator = ", ");

}  // namespace mip
