// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// One number through a printf format, for the strip's labels, table and chart.

#include <cstdio>
#include <string>

namespace mip::detail {

inline std::string format_number(const char* fmt, double v)
{
    char buf[64];
    std::snprintf(buf, sizeof buf, fmt, v);
    return buf;
}

}  // namespace mip::detail
