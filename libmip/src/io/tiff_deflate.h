// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// TIFF's zip (Adobe deflate) blocks as mipkit makes them, for tiles
// (tiff_writer) and strips (tiff_image_writer) alike: the horizontal predictor
// for integer samples, then a zlib stream from libdeflate at one level, on the
// calling thread with a compressor of its own, so blocks compress on every
// core and the bytes depend only on the block.

#include "mip/core/buffer.h"
#include "mip/core/pixel_type.h"

#include <cstdint>

namespace mip::detail {

// Block of `rows` rows of `width` pixels of `channels` samples of `type`,
// interleaved with no row padding, into `out` (resized to the stream). False
// when libdeflate gave no bytes.
// A zlib stream of `bytes` bytes from libdeflate at mipkit's level, into out
// (resized to the stream): OpenEXR's zip chunks use it too. False when
// libdeflate gave no bytes.
bool zlib_block(const unsigned char* data, size_t bytes, ByteBuffer& out);

bool deflate_block(const unsigned char* pixels, int64_t width, int64_t rows, int channels, PixelType type,
                   ByteBuffer& out);

}  // namespace mip::detail
