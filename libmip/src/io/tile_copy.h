// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// One tile out of a band of tile rows, zero-padded past the level's right and
// bottom edges, so padding never holds stale memory and the same input always
// gives the same file bytes.

#include <algorithm>
#include <cstdint>
#include <cstring>

namespace mip::detail {

// band: rows x width pixels of pixel_bytes each; tile: tile_width x tile_height.
inline void copy_padded_tile(const unsigned char* band, int64_t width, int64_t rows, int64_t x0, int64_t tile_width,
                             int64_t tile_height, size_t pixel_bytes, unsigned char* tile)
{
    const size_t tile_row = size_t(tile_width) * pixel_bytes;
    const size_t copied = size_t(std::min(tile_width, width - x0)) * pixel_bytes;
    for (int64_t y = 0; y < tile_height; ++y) {
        unsigned char* dst = tile + size_t(y) * tile_row;
        if (y < rows) {
            std::memcpy(dst, band + (size_t(y) * size_t(width) + size_t(x0)) * pixel_bytes, copied);
            std::memset(dst + copied, 0, tile_row - copied);
        } else {
            std::memset(dst, 0, tile_row);
        }
    }
}

}  // namespace mip::detail
