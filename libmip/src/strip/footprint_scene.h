// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// texstrip's scene from a footprints file (mip/strip/footprints.h): every
// method sampled at the file's footprints, against the texture's mean over
// each footprint's parallelogram (sampled for a file; exact for the
// procedural checkerboard, mip/strip/checker.h). The thirds are by footprint size: the
// measured pixels ranked by level of detail (the file's derivatives in texels
// of level 0, by the run's lod formula; ties by position), "near" the
// smallest third, "far" the largest.

#include "mip/color/color.h"
#include "mip/strip/strip.h"

namespace mip::detail {

void footprint_scene(const StripOptions& o, const ColorConfig& colors, StripResult& result);

}  // namespace mip::detail
