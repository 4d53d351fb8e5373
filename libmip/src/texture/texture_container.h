// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// The protocol every texture container implements (TIFF, OpenEXR, DDS and
// KTX2): created with the texture's shape and level 0's size,
// then for each level, begin, its tiles compressed (on any thread) and
// written (in order, on the caller's), end; then close. The tiles move
// through a TileQueue that TextureFile owns, so a container says only how a
// tile is compressed and written, what goes at a level's ends, and where
// attributes go. What it can do is in its row of file_format_table
// (texture_writer.h); open_container is the one place a format is chosen.

#include "io/tile_queue.h"
#include "mip/core/pixel_type.h"
#include "mip/texture/texture_writer.h"

#include <array>
#include <cstdint>
#include <optional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace mip::detail {

using Attributes = std::vector<std::pair<std::string, std::string>>;

struct ContainerOptions {
    PixelType data_type = PixelType::UInt8;
    int channels = 3;
    std::vector<std::string> channel_names;  // one per channel
    int alpha_channel = -1;
    bool alpha_associated = true;
    int64_t tile_width = 64;
    int64_t tile_height = 64;
    std::string compression = "zip";  // one of the format's (file_format_table)
    bool mipmapped = true;
    std::string texture_format = "Plain Texture";
    std::string wrap_modes = "clamp,clamp";  // as OIIO's TextureSystem reads them
    std::string date_time;                   // empty: none written
    std::string software;
    std::string colorspace_tag;  // oiio:ColorSpace; TIFF also marks sRGB in Exif
    Attributes attributes;       // oiio:AverageColor, oiio:ColorSpace, mipkit:*, ...
    Attributes user_attributes;  // the caller's (TextureWriteOptions::attributes)
    // Block containers (DDS, KTX2): as TextureWriteOptions has them, with
    // whether the stored colour is sRGB and each colour code's linear value
    // (for the error of the blocks in linear light).
    std::optional<BlockFormat> block_format;
    int block_effort = 50;
    double block_target_psnr = 0;
    float coverage_threshold = 0;  // --alpha-coverage's, measured after the blocks; 0: none
    bool normal_map = false;
    bool srgb = false;
    std::array<float, 256> code_to_linear{};
};

class TextureContainer {
public:
    virtual ~TextureContainer() = default;
    // How a tile is compressed and written; asked once, before level 0.
    virtual TileCodec codec() = 0;
    virtual void begin_level(int level, int64_t width, int64_t height) = 0;
    // After every tile of the level is written.
    virtual void end_level(int level) = 0;
    // Replaces the attributes, before level 0 ends: only a container whose
    // row has late_attributes (TIFF writes them with level 0's directory).
    virtual void set_attributes(const Attributes& attributes) = 0;
    // Completes the file; throws mip::Error naming the shown path.
    virtual void close() = 0;
    // Block containers: each level's error and encoding time, once closed.
    virtual std::vector<BlockLevelStats> block_stats() const { return {}; }
};

// Creates `path` (a temporary; errors name `shown_path`) for a level 0 of
// width x height.
std::unique_ptr<TextureContainer> open_container(FileFormat format, const std::string& path,
                                                 const std::string& shown_path, const ContainerOptions& options,
                                                 int64_t width, int64_t height);

std::unique_ptr<TextureContainer> open_tiff_container(const std::string& path, const std::string& shown_path,
                                                      const ContainerOptions& options, int64_t width,
                                                      int64_t height);
std::unique_ptr<TextureContainer> open_exr_container(const std::string& path, const std::string& shown_path,
                                                     const ContainerOptions& options, int64_t width,
                                                     int64_t height);
std::unique_ptr<TextureContainer> open_dds_container(const std::string& path, const std::string& shown_path,
                                                     const ContainerOptions& options, int64_t width,
                                                     int64_t height);
std::unique_ptr<TextureContainer> open_ktx2_container(const std::string& path, const std::string& shown_path,
                                                      const ContainerOptions& options, int64_t width,
                                                      int64_t height);

}  // namespace mip::detail
