// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// What a preparation step hands the one texture job (texture_job.cpp): level
// 0 as rows to read — the input's stored values with their decoder
// (prepare_stored.cpp), or a linear image the whole-image steps made
// (prepare_whole.cpp: detection, normal maps, alpha coverage, --nan fill) —
// and what writing it and the smaller levels needs. The job runs one pass
// over level 0, builds the smaller levels and writes the file the same way
// for both.

#include "jobs/job.h"
#include "mip/core/nonfinite.h"
#include "mip/texture/pyramid.h"

#include <functional>
#include <optional>
#include <vector>

namespace mip::detail {

struct Level0Plan {
    Image linear;                       // level 0 held as float; empty: job.file's stored values
    std::optional<RowDecoder> decoder;  // how job.file's rows become linear light
    TextureWriteOptions write;
    int channels = 0;
    // The mean of level 0 as stored; empty: summed from the filter's rows on
    // the way, the metadata given when level 0 ends (late_metadata).
    std::vector<double> mean;
    bool same_codes = false;  // level 0's bands go to the writer as stored
    bool mipmapped = true;     // the file says MIP-mapped
    bool filter_level1 = true;  // level 1 is filtered from level 0
    // Changes each decoded band of level 0 before it is stored (normal maps
    // are filtered as vectors and stored encoded).
    std::function<void(ImageView)> before_write;
    PyramidOptions pyramid;                      // levels 2 and below from level 1
    // Levels 1 and below made by the preparation (a UDIM set's, filtered with
    // the other tiles): written as they are, filter_level1 false.
    std::vector<Image> levels;
    std::function<void(ImageView)> after_build;  // each smaller level once built
    bool premultiplied = false;                  // MakeTextureResult::premultiplied
};

Level0Plan prepare_stored(Job& job);
Level0Plan prepare_whole(Job& job);

// The one check of level 0's non-finite values: counts them in the result and
// throws for --nan error.
void check_nonfinite(Job& job, const NonFiniteScan& scan);

// The one ending: level 0's pass (its tiles written as level 1 is filtered),
// the smaller levels, the file.
MakeTextureResult write_texture_job(Job& job, Level0Plan& plan);

}  // namespace mip::detail
