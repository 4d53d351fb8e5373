// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// The mkmip job, as a library call: read (image_io) -> decode to linear and
// premultiply (color) -> pyramid (resample) -> encode and write tiles
// (texture_writer).

#include "mip/filter.h"
#include "mip/pixel_type.h"
#include "mip/wrap.h"

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace mip {

struct MakeTextureOptions {
    std::string input;
    std::string output;
    FilterKind filter = FilterKind::Box;
    WrapMode wrap_s = WrapMode::Clamp;
    WrapMode wrap_t = WrapMode::Clamp;
    int tile_width = 64;
    int tile_height = 64;
    std::optional<PixelType> data_type;  // default: the input's
    std::string compression = "zip";
    std::string colorspace;   // of the input; empty: its tag, else by data type
    std::string colorconfig;  // OCIO config file; empty: $OCIO, else built-in
    bool mipmap = true;
    int threads = 0;
    bool silence_codec_messages = false;  // see ReadOptions
};

struct MakeTextureResult {
    std::vector<std::pair<int64_t, int64_t>> level_sizes;
    int channels = 0;
    PixelType data_type = PixelType::UInt8;
    std::string colorspace;  // the name used
    bool premultiplied = false;  // mkmip multiplied colour by alpha
};

// Checks every option that does not need the input (format, compression, tile
// size, colour space, filter), throwing mip::UsageError, before any work is done.
void validate(const MakeTextureOptions& options);

// Throws mip::UsageError for bad options, mip::Error for bad files.
MakeTextureResult make_texture(const MakeTextureOptions& options);

}  // namespace mip
