// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Alpha-tested cut-outs (fences, foliage) lose density in distant MIP levels:
// averaging lowers alpha below the test threshold. Each level's alpha is scaled
// so the fraction of texels with alpha >= threshold matches level 0's (to within
// one texel), premultiplied colour scaled with it so the straight colour stays.

#include "mip/core/image.h"

#include <cstdint>

namespace mip {

// Fraction of texels whose alpha is >= threshold.
double alpha_coverage(ConstImageView image, int alpha_channel, float threshold);

// Scales alpha (clamped to 1) and the premultiplied colour channels so that
// round(target * texels) texels reach the threshold. Returns the scale used.
double preserve_alpha_coverage(ImageView image, int alpha_channel, float threshold, double target);

}  // namespace mip
