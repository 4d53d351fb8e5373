// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

#include "mip/core/image.h"
#include "texture/channel_sums.h"

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

namespace mip::detail {

// ChannelSums of a whole image whose rows arrive in any order, some more than
// once (the windows of a filter reading them), from several threads at once:
// each row is summed by the first call that brings it and the rows are added in
// order at the end, so total() is exactly ChannelSums::add over the whole image.
class RowSums {
public:
    RowSums(int64_t width, int64_t height, int channels);
    // Rows [y0, y0 + rows.height); rows already claimed by an earlier call are
    // skipped. Thread-safe.
    void add(int64_t y0, ConstImageView rows, int threads = 1);
    // The first row in [begin, end) not summed yet, or end.
    int64_t first_missing(int64_t begin, int64_t end) const;
    ChannelSums total() const;  // every row must have been added

private:
    int64_t m_width, m_height;
    int m_channels;
    std::vector<double> m_per_row;
    std::unique_ptr<std::atomic<bool>[]> m_seen;  // claimed by a call to add
};

}  // namespace mip::detail
