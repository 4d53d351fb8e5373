// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/core/pixel_type.h"

#include "core/enum_table.h"
#include "mip/core/error.h"

namespace mip {

static_assert(pixel_type_table.size() == 4, "one row per PixelType");

const PixelTypeInfo& info(PixelType type)
{
    if (const auto* row = detail::find_row(pixel_type_table, &PixelTypeInfo::type, type))
        return *row;
    MIP_UNREACHABLE("PixelType missing from pixel_type_table");
}

std::string_view to_string(PixelType type) { return info(type).name; }

std::optional<PixelType> parse_pixel_type(std::string_view name)
{
    if (const auto* row = detail::find_by_name(pixel_type_table, name))
        return row->type;
    return std::nullopt;
}

std::string pixel_type_names(std::string_view separator)
{
    return detail::join_names(pixel_type_table, separator);
}

}  // namespace mip
