// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// What an image turns out to be, for maketx-style size savings: constant (every
// texel the same), opaque (alpha 1 everywhere), monochrome (R = G = B everywhere).
// Comparisons are exact, on the values as decoded.

#include "mip/core/image.h"

#include <vector>

namespace mip {

// True when every texel equals the first; its values are then in *value.
bool is_constant(ConstImageView image, std::vector<float>* value);
bool is_opaque(ConstImageView image, int alpha_channel);
// Needs three colour channels 0..2 that are not the alpha channel.
bool is_monochrome(ConstImageView image, int alpha_channel);

// A copy with only the listed channels, in that order.
Image keep_channels(ConstImageView image, const std::vector<int>& channels);

}  // namespace mip
