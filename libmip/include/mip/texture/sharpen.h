// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Sharpening of the smaller levels (maketx --sharpen): an unsharp mask,
// level + amount x (level - blur(level)), the blur the 3x3 kernel maketx
// uses (OpenImageIO's gaussian of width 3 sampled at the texels:
// [w 1 w]/(1 + 2w) on each axis, w = exp(-8/9)), edges read as the wrap
// modes say; colour only (alpha_channel, -1 for none, is left as it is).

#include "mip/core/image.h"
#include "mip/core/wrap.h"

namespace mip {

void sharpen_level(ImageView level, double amount, WrapMode wrap_s, WrapMode wrap_t, int alpha_channel, int threads);

}  // namespace mip
