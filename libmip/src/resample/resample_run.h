// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// The resampler as libmip's own passes run it (the level-0 pass of a texture
// job): told of the source rows it has finished with, so the caller releases
// them, and handed work to do while it would wait (tiles to compress).

#include "mip/resample/resample.h"

#include <cstdint>
#include <functional>

namespace mip::detail {

// Told the source rows [begin, end) that no later output row reads (each
// source row exactly once, wrapped rows included), so a caller holding the
// source can release them as it goes.
using RowsDone = std::function<void(int64_t begin, int64_t end)>;

// Work a caller can hand to a resampler's workers: does a piece of it on the
// calling thread and returns true, or returns false when there is none.
using HelpWork = std::function<bool()>;

// How a resample runs. done (when given) is told of the source rows every
// output row reading them has finished with: in order, each row once, from one
// worker at a time (so done need not be thread-safe). A worker that has got a
// few parts ahead of done() calls help (when given) before it starts another
// part, or waits, so the rows done() has not yet been told of stay a few
// parts' worth; a worker with no part left calls help until it returns false,
// so the caller's work is done when resample returns.
struct ResampleRun {
    int threads = 0;  // 0: all hardware threads
    RowsDone done = {};
    HelpWork help = {};
};

void resample(const ResampleSource& source, const ResampleSink& sink, const AxisWeights& wx,
              const AxisWeights& wy, const ResampleRun& run);

}  // namespace mip::detail
