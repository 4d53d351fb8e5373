// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/core/wrap.h"

#include "core/enum_table.h"
#include "mip/core/error.h"

#include <algorithm>

namespace mip {

static_assert(wrap_table.size() == 4, "one row per WrapMode");

std::string_view to_string(WrapMode mode)
{
    if (const auto* row = detail::find_row(wrap_table, &WrapInfo::mode, mode))
        return row->name;
    MIP_UNREACHABLE("WrapMode missing from wrap_table");
}

std::optional<WrapMode> parse_wrap(std::string_view name)
{
    if (const auto* row = detail::find_by_name(wrap_table, name))
        return row->mode;
    return std::nullopt;
}

std::string wrap_names(std::string_view separator)
{
    return detail::join_names(wrap_table, separator);
}

int64_t wrap_index(WrapMode mode, int64_t j, int64_t n)
{
    MIP_ASSERT(n > 0);
    if (j >= 0 && j < n)
        return j;
    switch (mode) {
    case WrapMode::Black: return -1;
    case WrapMode::Clamp: return std::clamp<int64_t>(j, 0, n - 1);
    case WrapMode::Periodic: {
        int64_t m = j % n;
        return m < 0 ? m + n : m;
    }
    case WrapMode::Mirror: {
        // Reflection has period 2n: fold into [0, 2n), then the upper half runs back.
        int64_t m = j % (2 * n);
        if (m < 0)
            m += 2 * n;
        return m < n ? m : 2 * n - 1 - m;
    }
    }
    MIP_UNREACHABLE("unhandled WrapMode");
}

}  // namespace mip
