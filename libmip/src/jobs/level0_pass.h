// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// The one pass over level 0 of a texture job: level 1 is filtered from the
// source's rows by the resampler's workers, and level 0's tile bands are
// handed to the writer as the filter finishes with them (or all at once when
// there is no level 1), each band from the stored values when they are what
// the file takes, else decoded and encoded again. The writer compresses tiles
// on the pool meanwhile, and a filter worker ahead of the writing compresses
// waiting tiles instead of reading further.

#include "jobs/level0_source.h"
#include "texture/row_sums.h"
#include "mip/texture/pyramid.h"
#include "texture/texture_file.h"

#include <functional>
#include <optional>

namespace mip::detail {

class Level0Pass {
public:
    // same_codes: bands go to the writer as stored. sum_rows: the filter's rows
    // are summed for the average colour (RowSums), which needs a level 1.
    // progress(fraction) hears of the bands written; before_write (when set)
    // changes each decoded band before it is stored (normal maps are stored
    // encoded, and filtered as vectors).
    Level0Pass(Level0Source& source, TextureFile& texture, bool same_codes, bool sum_rows,
               std::function<void(double)> progress, std::function<void(ImageView)> before_write = {});

    // Begins level 0, writes every band of it and, given a pyramid, filters
    // level 1 from it (returned; empty without one): the bands go to the
    // writer as the filter moves down, and its threads compress their tiles
    // meanwhile; without a level 1 they go at once, decoded and encoded on
    // `threads` threads. Level 0 is left for the caller to end (a container
    // with late_metadata takes its metadata until then).
    Image run(const std::optional<PyramidOptions>& level1, int threads);
    // The average of level 0 in linear light, when its rows were summed.
    std::vector<double> mean() const;

private:
    Image filter(const PyramidOptions& pyramid);
    void write_through(int64_t row, int threads);

    Level0Source& m_source;
    TextureFile& m_texture;
    bool m_same_codes;
    std::optional<RowSums> m_sums;
    std::function<void(double)> m_progress;
    std::function<void(ImageView)> m_before_write;
    Image m_band;            // decoded rows of a band, when not same_codes
    int64_t m_written = 0;   // level-0 rows handed to the writer
};

}  // namespace mip::detail
