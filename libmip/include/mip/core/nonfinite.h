// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// NaN and infinity in float inputs: found, reported with the first position, or
// replaced (by zero, or by the mean of the finite values among the 8 neighbours
// of the same channel, zero when there are none).

#include "mip/core/image.h"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace mip {

enum class NanPolicy { Error, Black, Fill };

struct NanPolicyInfo {
    NanPolicy policy;
    std::string_view name;
    std::string_view description;
};

inline constexpr std::array<NanPolicyInfo, 3> nan_policy_table{{
    {NanPolicy::Error, "error", "fail the conversion, with the count and the first position"},
    {NanPolicy::Black, "black", "replace each with 0"},
    {NanPolicy::Fill, "fill", "replace each with the mean of its finite neighbours"},
}};

std::optional<NanPolicy> parse_nan_policy(std::string_view name);
std::string nan_policy_names(std::string_view separator = ", ");

struct NonFiniteScan {
    uint64_t count = 0;
    int64_t first_x = -1, first_y = -1;  // in row order
    int first_channel = -1;
};

NonFiniteScan scan_nonfinite(ConstImageView image, int threads);

// Replaces every non-finite value as the policy says (Error: does nothing) and
// returns how many were replaced. Fill reads the original neighbours, so the
// result does not depend on the order of replacement.
uint64_t replace_nonfinite(ImageView image, NanPolicy policy, int threads);

}  // namespace mip
