// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// ASTC through Arm's reference encoder, libastcenc (Debian's libastcenc-dev):
// a region of 8-bit RGBA texels at a time, in the LDR profile (or LDR sRGB
// for sRGB colour), at astcenc's quality = mipkit's effort (0 to 100). Each
// thread keeps its own contexts (one per format, effort and profile), so
// regions encode in parallel; the blocks depend only on the texels and the
// settings.

#include "mip/block/block_format.h"

namespace mip::detail {

void encode_astc(BlockFormat format, const uint8_t* texels, int64_t cols, int64_t rows, int64_t row_stride,
                 int effort, uint8_t* out, bool srgb);
void decode_astc(BlockFormat format, const uint8_t* blocks, int64_t cols, int64_t rows, int64_t row_stride,
                 uint8_t* texels, bool srgb);

}  // namespace mip::detail
