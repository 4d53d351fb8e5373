// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// The pyramid's step as the level-0 pass runs it: told of the source rows
// the filter has finished with, and handed work for its idle workers
// (resample/resample_run.h).

#include "mip/texture/pyramid.h"
#include "resample/resample_run.h"

namespace mip::detail {

Image next_level(const ResampleSource& level, const PyramidOptions& options, const RowsDone& done,
                 const HelpWork& help);

// The one filtering of a level through the plans (wx.in_size() x
// wy.in_size() from source), every step's: with highlight compensation when
// the options ask for it and the filter can ring (highlights.h).
Image filter_level(const ResampleSource& source, const AxisWeights& wx, const AxisWeights& wy,
                   const PyramidOptions& options, const RowsDone& done = {}, const HelpWork& help = {});

}  // namespace mip::detail
