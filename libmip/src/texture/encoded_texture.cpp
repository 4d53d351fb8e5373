// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// write_encoded_texture: a caller's own encoded levels through TextureFile,
// the writer the jobs use, a band of tile rows at a time.

#include "mip/texture/texture_writer.h"

#include "mip/core/error.h"
#include "mip/texture/pyramid.h"
#include "texture/texture_file.h"

#include <algorithm>

namespace mip {

namespace {

void check_sizes(const std::string& path, const std::vector<EncodedLevel>& levels)
{
    if (levels.empty())
        throw UsageError(path + ": no levels to write");
    for (size_t l = 0; l < levels.size(); ++l) {
        const EncodedLevel& level = levels[l];
        if (level.width <= 0 || level.height <= 0 || !level.values)
            throw UsageError(path + ": level " + std::to_string(l) + " holds no values");
        if (l == 0)
            continue;
        const int64_t w = next_level_size(levels[l - 1].width), h = next_level_size(levels[l - 1].height);
        if (level.width != w || level.height != h)
            throw UsageError(path + ": level " + std::to_string(l) + " is " + std::to_string(level.width) + "x" +
                             std::to_string(level.height) + ", not " + std::to_string(w) + "x" + std::to_string(h));
    }
    const EncodedLevel& last = levels.back();
    if (levels.size() > 1 && (last.width != 1 || last.height != 1))
        throw UsageError(path + ": the levels end at " + std::to_string(last.width) + "x" +
                         std::to_string(last.height) + ", not 1x1");
}

}  // namespace

TextureWriteStats write_encoded_texture(const std::string& path, const std::vector<EncodedLevel>& levels,
                                        const ColorConfig& colors, const TextureWriteOptions& options,
                                        const std::vector<double>& level0_mean_linear)
{
    check_output(path, options.compression, options.tile_width, options.tile_height);
    check_sizes(path, levels);
    const int channels = int(level0_mean_linear.size());
    if (channels <= 0)
        throw UsageError(path + ": level 0's mean names no channels");
    detail::TextureFile file(path, colors, options, channels, level0_mean_linear, levels.size() > 1);
    const size_t texel_bytes = size_t(channels) * info(options.data_type).bytes;
    for (const EncodedLevel& level : levels) {
        file.begin_level(level.width, level.height);
        const size_t row_bytes = size_t(level.width) * texel_bytes;
        const auto* values = static_cast<const unsigned char*>(level.values);
        for (int64_t y = 0; y < level.height; y += options.tile_height)
            file.write_encoded_band(values + size_t(y) * row_bytes, y,
                                    std::min<int64_t>(options.tile_height, level.height - y));
        file.end_level();
    }
    return file.finish();
}

}  // namespace mip
