// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// ReadOptions::max_values, checked by every reader once the header gives the
// size and before any pixel memory is allocated.

#include "mip/core/error.h"
#include "mip/io/image_io.h"

#include <cstdint>
#include <string>

namespace mip::detail {

inline void check_value_limit(const std::string& path, int64_t width, int64_t height, int64_t channels,
                              const ReadOptions& options)
{
    if (options.max_values > 0 && double(width) * double(height) * double(channels) > double(options.max_values))
        throw Error(path + ": " + std::to_string(width) + "x" + std::to_string(height) + " with " +
                    std::to_string(channels) + " channels is more than the " + std::to_string(options.max_values) +
                    " values allowed");
}

}  // namespace mip::detail
