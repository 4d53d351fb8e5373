// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Tests that need a texture of given float levels write it as the jobs do,
// through TextureFile, one whole level at a time.

#include "texture/channel_sums.h"
#include "texture/texture_file.h"

#include <string>
#include <vector>

namespace testutil {

inline mip::TextureWriteStats write_texture(const std::string& path, const std::vector<mip::Image>& levels,
                                            const mip::ColorConfig& colors,
                                            const mip::TextureWriteOptions& options)
{
    mip::detail::TextureFile file(path, colors, options, levels.at(0).channels(),
                                  mip::mean_linear(levels[0].view()), levels.size() > 1);
    for (const mip::Image& level : levels)
        file.write_level(level.view());
    return file.finish();
}

}  // namespace testutil
