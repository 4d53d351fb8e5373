// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// How names typed by a user are matched: filters, wraps, types and colour
// spaces case-insensitively (as OpenColorIO matches its names), and a
// misspelt name answered with the nearest one it could have meant.

#include <string>
#include <string_view>
#include <vector>

namespace mip {

// ASCII case-insensitive equality.
bool same_name(std::string_view a, std::string_view b);

// The candidate nearest to `typed` by edit distance (case-insensitive, a swap
// of neighbours counting once), when it is near enough to be a slip: at most
// a third of the longer name's letters, and at least 2. Empty when none is.
std::string nearest_name(std::string_view typed, const std::vector<std::string>& candidates);

// " (did you mean 'NAME'?)" for the nearest candidate, or "".
std::string did_you_mean(std::string_view typed, const std::vector<std::string>& candidates);

// Splits "a, b, c" (a table's joined names) into its names.
std::vector<std::string> split_names(std::string_view list);

}  // namespace mip
