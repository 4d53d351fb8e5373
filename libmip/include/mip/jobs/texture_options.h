// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// mkmip's options (mip/jobs/option_table.h), each declared once: mkmip's
// command line and --help, the Python keywords, signatures and docstrings
// (make_texture, make_textures, pyramid), validate() and the file's recorded
// mipkit:options are all built from this table, so they cannot disagree.

#include "mip/jobs/make_texture.h"
#include "mip/jobs/option_table.h"

#include <string>
#include <string_view>
#include <vector>

namespace mip {

using TextureOption = OptionRow<MakeTextureOptions>;

const std::vector<TextureOption>& texture_option_table();

// The row of a Python keyword, or null.
const TextureOption* find_texture_option(std::string_view python);

// The canonical mipkit:options string of a job (no spaces: TIFF keeps it in
// its ImageDescription), from every row that records.
std::string recorded_options(const MakeTextureOptions& options, std::string_view colorspace, PixelType type);

}  // namespace mip
