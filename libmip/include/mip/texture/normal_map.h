// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Normal maps: RGB holds unit vectors, encoded as (n + 1)/2 in integer files and
// signed in float files. They are filtered as vectors (no colour transfer, no
// premultiplication) and every texel of every level is renormalised, since an
// average of unit vectors is shorter than one. A texel whose average vanishes
// (opposite normals) becomes (0, 0, 1), the flat normal.

#include "mip/core/image.h"

namespace mip {

// Stored values -> vectors: 2v - 1 for integer sources, as they are for float.
void decode_normals(ImageView image, bool integer_source, int threads);
// Channels 0..2 scaled to unit length.
void renormalize(ImageView image, int threads);
// Vectors -> stored values: (n + 1)/2 for integer outputs, as they are for float.
void encode_normals(ImageView image, bool integer_target, int threads);

}  // namespace mip
