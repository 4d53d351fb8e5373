// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Batches of textures into one directory: how their outputs are named, how each
// job is reported, and how a job re-run after its process was killed cleans up.
// mkmip -o DIR/ and the Python package (make_textures, and its Dask tasks)
// share these, so they name, report and write the same files.

#include "mip/core/json.h"
#include "mip/jobs/make_texture.h"

#include <cstdint>
#include <string>
#include <vector>

namespace mip {

// One job per input, `base` with input and output set: DIR/STEM.tx, or
// DIR/STEM.exr when format is "exr" ("" or "tx": .tx). Every job is validated
// (make_texture.h: validate). Throws mip::UsageError for an unknown format, two
// inputs with the same output, or a DIR that exists and is not a directory.
// DIR need not exist yet: make_output_directory makes it.
// With relative_to (a directory every input lies under), the outputs mirror
// the source tree: SRC/a/b/x.png -> DIR/a/b/x.tx; an input outside it is a
// usage error. Each job makes its own subdirectory.
std::vector<MakeTextureOptions> batch_jobs(const std::vector<std::string>& inputs, const std::string& dir,
                                           const std::string& format, const MakeTextureOptions& base,
                                           const std::string& relative_to = "",
                                           OptionSpelling spelling = OptionSpelling::Cli);

// Creates dir and its parents if missing, as build systems expect output
// directories to appear. Throws mip::Error("DIR: cannot create the directory: ...").
void make_output_directory(const std::string& dir);

// One entry of mkmip --json's "files": {"input", "output", "levels",
// "channels", "data_type", "colorspace", "filter", "hash", "options",
// "skipped", "seconds", "clamped", "nonfinite", "replaced", "detected",
// "peak_memory_bytes"} (the process's peak resident memory so far).
Json describe(const MakeTextureResult& result);
// The entry of a job that failed: {"input", "output", "error"}.
Json describe_failure(const MakeTextureOptions& job, const std::string& error);

// The process's peak resident memory so far, in bytes.
uint64_t peak_memory_bytes();

// Removes what an earlier attempt at `output` that was killed mid-write left
// beside it (its ".NAME.mipkit-PID-N.tmp" files; never the output itself), for
// a scheduler that runs a lost job again elsewhere. Only for a caller that knows
// no other process is writing `output` now. Never throws.
void remove_abandoned_temporaries(const std::string& output);

}  // namespace mip
