// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Highlight compensation (maketx --hicomp): a level is filtered from its
// colour compressed to a log scale and expanded after, so a filter's negative
// lobes around a highlight many times brighter than what surrounds it ring by
// a fraction of the compressed step instead of the highlight's own value. The
// curve is OpenImageIO's rangecompress (Sony Pictures Imageworks' formula):
// identity for |x| <= 0.18, else sign(x) (a + b ln(c |x| + 1)) with
// a = -0.54576885700225830078, b = 0.18351669609546661377,
// c = 284.3577880859375 (continuous at 0.18); range_expand is its inverse.
// Alpha is neither compressed nor expanded. The price: a filtered level is
// no longer the mean of the one above, and a highlight loses energy in the
// coarse levels (man page: the figures).

#include "mip/core/image.h"
#include "mip/resample/resample.h"

namespace mip {

double range_compress(double x);
double range_expand(double y);

// The source with its colour channels (all but alpha_channel, -1 for none)
// compressed; every value read from `source`.
ResampleSource range_compressed(const ResampleSource& source, int alpha_channel);

// A level filtered from compressed values made linear again: colour expanded
// and clamped to >= 0, alpha clamped to [0, 1], as maketx does.
void range_expand_and_clamp(ImageView level, int alpha_channel, int threads);

}  // namespace mip
