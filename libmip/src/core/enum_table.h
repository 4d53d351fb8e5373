// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Look-ups shared by every enum table ({kind-field, name, ...} rows): the table is
// the one place a kind's name lives, so parsing, printing and listing all read it.

#include "mip/core/names.h"

#include <optional>
#include <string>
#include <string_view>

namespace mip::detail {

template <class Table, class Key>
const auto* find_row(const Table& table, Key Table::value_type::*field, Key key)
{
    for (const auto& row : table)
        if (row.*field == key)
            return &row;
    return static_cast<const typename Table::value_type*>(nullptr);
}

// Names match case-insensitively: --filter Lanczos3 is lanczos3.
template <class Table>
const auto* find_by_name(const Table& table, std::string_view name)
{
    for (const auto& row : table)
        if (same_name(row.name, name))
            return &row;
    return static_cast<const typename Table::value_type*>(nullptr);
}

template <class Table>
std::string join_names(const Table& table, std::string_view separator)
{
    std::string out;
    for (const auto& row : table) {
        if (!out.empty())
            out += separator;
        out += row.name;
    }
    return out;
}

}  // namespace mip::detail
