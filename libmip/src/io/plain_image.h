// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// A plain (scanline) image to write, its values already encoded: what
// write_image hands to a format's writer.

#include "mip/core/pixel_type.h"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace mip::detail {

struct PlainImageSpec {
    int64_t width = 0, height = 0;
    int channels = 0;
    PixelType data_type = PixelType::UInt8;
    std::vector<std::string> channel_names;  // empty: the format's defaults
    int alpha_channel = -1;
    bool alpha_associated = false;
    std::string colorspace_tag;
    std::string compression;  // empty: the format's default
    std::string extension;    // ".png", ".tif", ... choosing the writer
    int threads = 0;          // for compressing strips (0: all hardware threads)
    // Called before rows are read (ImageWriteOptions::rows_ready): true once
    // rows [0, rows) are in the pixels, false when they never will be. Empty:
    // all are there.
    std::function<bool(int64_t rows)> rows_ready;

    bool ready(int64_t rows) const { return !rows_ready || rows_ready(rows); }
};

}  // namespace mip::detail
