// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// What a texture job derives from its options: the canonical options string
// and cache key it records, the writer's and the pyramid's options, and the
// one-line error for non-finite input.

#include "mip/color/color.h"
#include "mip/core/error.h"
#include "mip/core/hash.h"
#include "mip/core/nonfinite.h"
#include "mip/jobs/make_texture.h"
#include "mip/texture/pyramid.h"
#include "mip/texture/texture_writer.h"

#include <string>
#include <string_view>
#include <vector>

namespace mip::detail {

// The file's mipkit:options and mipkit:hash from the input's content digest
// (the OCIO config's content too when an OCIO colour space is used).
// set_tiles (",udim=..." or empty) is recorded with the options; set_contents
// goes into the key only.
void set_key(MakeTextureResult& result, const MakeTextureOptions& options, const ColorConfig& colors,
             const ColorSpace& space, PixelType type, const Digest& content, const std::string& set_tiles = "",
             const std::string& set_contents = "");

// The writer's options, its metadata from result (hash, options) and the
// input's digest.
TextureWriteOptions write_options(const MakeTextureOptions& options, const ColorSpace& space, PixelType type,
                                  PixelType input_type, int alpha, bool premultiplied,
                                  const std::vector<std::string>& names, const MakeTextureResult& result,
                                  const std::string& input_hash);

PyramidOptions pyramid_options(const MakeTextureOptions& options, int alpha_channel);

// "1,0.5,0.25": oiio:ConstantColor's text.
std::string values_string(const std::vector<float>& values);

Error nonfinite_error(const std::string& input, const NonFiniteScan& scan);

// Tells options.progress, if set.
void report(const MakeTextureOptions& options, double fraction, std::string_view phase);

}  // namespace mip::detail
