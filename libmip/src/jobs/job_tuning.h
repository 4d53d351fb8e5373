// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// What tests (and only tests) change about how a texture job runs, never
// what it writes: make_texture is detail::make_texture with the defaults.

#include "mip/jobs/make_texture.h"

#include <cstdint>

namespace mip::detail {

struct JobTuning {
    // Inputs whose float copy would exceed this many bytes stream level 0 from
    // its stored values instead (0: always, -1: never). Detection, normal maps,
    // alpha coverage and --nan fill need the whole float image and never
    // stream. 64 MiB (a 2048^2 RGBA level 0): above it, streaming halves peak
    // memory in the same time; small textures keep the in-memory path, a few
    // percent faster for PNG (bench/README.md). Either way the same bytes.
    int64_t stream_above_bytes = int64_t(64) << 20;
};

MakeTextureResult make_texture(const MakeTextureOptions& options, const JobTuning& tuning);

}  // namespace mip::detail
