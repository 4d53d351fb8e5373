// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// UDIM sets as mkmip makes them: 'tex.<UDIM>.png' names every file of its
// directory with a UDIM number (1001..9999) in place of <UDIM>, or a list of
// files each names its own (mip/texture/udim.h: udim_in_name). The set's tiles
// are read together and every tile's levels are filtered with the others'
// texels across the shared edges (build_udim_pyramids); then each is written
// as make_texture writes a texture. A tile's key (mipkit:hash) covers the
// contents of every tile whose texels reach its levels (udim_reach), whose
// numbers it records in mipkit:options (",udim=1002+1011") and whose inputs
// are among its dependencies: update mode re-makes a tile when it or one of
// those changed, and only then.

#include "mip/jobs/make_texture.h"

#include <string>
#include <string_view>
#include <vector>

namespace mip {

inline constexpr std::string_view udim_token = "<UDIM>";

bool names_udim_set(std::string_view path);

// The files a pattern with <UDIM> names, in UDIM order; throws mip::Error
// when its directory has none (or cannot be read).
std::vector<std::string> expand_udim_pattern(const std::string& pattern);

// `path` with <UDIM> replaced by the number.
std::string with_udim(std::string_view path, int udim);

// One job per tile, `base` with input and output set: the inputs' patterns
// expanded (the others taken as they are), outputs named by `output` with
// <UDIM> in it (out/tex.<UDIM>.exr), else as batch_jobs names them in the
// directory `output` (DIR/tex.1001.tx: the tiles keep the set's pattern).
// Validated as a set (validate_udim_set).
std::vector<MakeTextureOptions> udim_set_jobs(const std::vector<std::string>& inputs, const std::string& output,
                                              const std::string& format, const MakeTextureOptions& base,
                                              const std::string& relative_to = "",
                                              OptionSpelling spelling = OptionSpelling::Cli);

// Checks what a set cannot take, throwing mip::UsageError: inputs without a
// UDIM number or with the same one, and options that change a tile alone
// (detections, environments, bump slopes).
void validate_udim_set(const std::vector<MakeTextureOptions>& tiles, OptionSpelling spelling = OptionSpelling::Cli);

// Makes the set, one result per tile in order, on `threads` threads (0: all).
// A set that cannot be filtered (a tile unreadable, sizes differ) fails every
// tile with the one message; a tile that fails alone while being written
// fails alone.
BatchResult make_udim_set(const std::vector<MakeTextureOptions>& tiles, int threads = 0);

}  // namespace mip
