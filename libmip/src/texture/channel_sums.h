// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Sums of every channel over rows, in double, row by row: the same totals
// whether the rows come all at once or in bands (in any order: RowSums).

#include "mip/core/image.h"

#include <cstdint>
#include <vector>

namespace mip {

struct ChannelSums {
    std::vector<double> sum;
    uint64_t texels = 0;
    void add(ConstImageView rows, int threads = 1);
    std::vector<double> mean() const;
};

// The mean of every channel.
std::vector<double> mean_linear(ConstImageView image);

}  // namespace mip
