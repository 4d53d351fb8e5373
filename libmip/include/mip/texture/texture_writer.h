// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// The texture containers mipkit writes and what each can take: TIFF (.tx,
// .tif, .tiff) with one directory per level, or OpenEXR (.exr) with MIPMAP
// levels rounded down, tiles compressed on the job's threads in both. The
// metadata is what OpenImageIO's TextureSystem reads: textureformat "Plain
// Texture", wrapmodes, oiio:ColorSpace, associated alpha, oiio:AverageColor.
// A file is written under a temporary name in the output's directory and
// renamed into place only when complete, so a failure never leaves a partial
// file and never touches an existing one.

#include "mip/block/block_format.h"
#include "mip/color/color.h"
#include "mip/core/image.h"
#include "mip/core/pixel_type.h"
#include "mip/resample/resample.h"
#include "mip/core/wrap.h"

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mip {

enum class FileFormat { Tiff, OpenEXR, Dds, Ktx2 };

struct FileFormatInfo {
    FileFormat format;
    std::string_view name;         // as mipkit names it
    std::string_view extensions;   // space-separated, with dots
    std::string_view compressions; // space-separated; the first is the default
    int tile_multiple;             // tile sizes must be multiples of this
    bool integer_types;            // can store uint8 and uint16
    // Takes the average colour and the metadata until level 0 ends (TIFF
    // writes them with level 0's directory; OpenEXR's header comes first).
    bool late_metadata;
    // Stores GPU blocks (mip/block/block_format.h) of 8-bit texels, not
    // tiles: the tile size is only how the work is cut.
    bool blocks;
};

inline constexpr std::array<FileFormatInfo, 4> file_format_table{{
    {FileFormat::Tiff, "tiff", ".tx .tif .tiff", "zip none lzw packbits", 16, true, true, false},
    {FileFormat::OpenEXR, "exr", ".exr",
     "zip none zips rle piz pxr24 b44 b44a dwaa dwab", 1, false, false, false},
    {FileFormat::Dds, "dds", ".dds", "none", 4, true, true, true},
    {FileFormat::Ktx2, "ktx2", ".ktx2", "none zstd", 4, true, true, true},
}};

const FileFormatInfo& info(FileFormat format);
// From the path's extension (case-insensitive); nullopt if none matches.
std::optional<FileFormat> format_for_path(const std::string& path);
bool supports_compression(FileFormat format, std::string_view compression);
// The type a file of this format gets when the caller asked for none: `wanted`
// if the format stores it, else half (OpenEXR has no 8/16-bit integers), and
// uint8 for block formats (whose type is their block format's:
// block_value_type).
PixelType storable_type(FileFormat format, PixelType wanted);
// The values a block format's texels are encoded from: half for bc6h, else uint8.
PixelType block_value_type(BlockFormat format);

// The format of path, after checking that it can take the compression and tile
// size; throws mip::UsageError otherwise.
FileFormat check_output(const std::string& path, const std::string& compression, int tile_width,
                        int tile_height);

struct TextureWriteOptions {
    PixelType data_type = PixelType::UInt8;
    int tile_width = 64;
    int tile_height = 64;
    std::string compression = "zip";
    WrapMode wrap_s = WrapMode::Clamp;
    WrapMode wrap_t = WrapMode::Clamp;
    // The textureformat TextureSystem reads: "Plain Texture" or "LatLong
    // Environment".
    std::string texture_format = "Plain Texture";
    ColorSpace colorspace;              // the encoding of the stored values
    int alpha_channel = -1;
    bool alpha_associated = true;       // stored colour is premultiplied by alpha
    std::vector<std::string> channel_names;
    int threads = 0;
    // Clamp colour to >= 0 and alpha to [0, 1] in the stored values (never the
    // float levels), as needed after negative-lobe filters; off for data.
    // Half and float outputs keep level 0 as it is (every input value) and
    // clamp coarser levels to `range` instead: the colour range widened to
    // level 0's own values, so ringing stays within what the input holds.
    bool clamp_to_range = true;
    ColorRange range;
    std::string constant_color;  // written as oiio:ConstantColor when not empty
    // Further string attributes (mipkit:hash, mipkit:options...). OpenEXR stores
    // them as header attributes; TIFF, which has no free-form tags, in the
    // ImageDescription as space-separated key=value words (values must not
    // contain spaces), where OIIO also looks for its oiio:* hints.
    std::vector<std::pair<std::string, std::string>> metadata;
    // The caller's own string attributes: OpenEXR header attributes, or in
    // TIFF the tags of tiff_attribute_tags.
    std::vector<std::pair<std::string, std::string>> attributes;
    // For DDS and KTX2: the block format (required there), the encoders'
    // effort (0 to 100), and whether three channels are a normal map's x, y
    // and z (bc5 then keeps x and y).
    std::optional<BlockFormat> block_format;
    int block_effort = 50;
    // When positive, each tile takes the lowest effort of 0, 10, 25, 50, 75,
    // 100 whose blocks reach this PSNR (so every level does), or 100.
    double block_target_psnr = 0;
    // The alpha-test threshold (--alpha-coverage) whose coverage each level's
    // blocks are measured for; 0: none.
    float coverage_threshold = 0;
    bool normal_map = false;
};

// The block format a texture gets when the caller names none: bc6h for HDR
// (values of a float `type`: half or float) of one or three channels without
// alpha; else bc4 for one channel, bc5 for two or a normal map, bc3 with
// alpha, bc1 for the rest.
BlockFormat default_block_format(int channels, int alpha_channel, bool normal_map, PixelType type);

// The attributes a TIFF texture stores, each in its tag (as OpenImageIO
// reads them back by these names).
inline constexpr std::array<std::string_view, 6> tiff_attribute_tags{"Artist",       "Copyright", "DocumentName",
                                                                      "HostComputer", "Make",      "Model"};
// "" when an attribute of this name can go into a file of this format, else why not.
std::string attribute_problem(FileFormat format, std::string_view name);

// One level of a block-compressed texture: its blocks decoded again and
// compared with the 8-bit texels they encode, over the channels the texture
// has (alpha not counted when the format adds an opaque one).
struct BlockLevelStats {
    int64_t width = 0, height = 0;
    double values = 0;          // texels x channels compared
    double squared_codes = 0;   // sum of squared code differences
    double squared_linear = 0;  // the same in linear light (colour decoded, alpha / 255)
    double rmse_linear = 0;
    double psnr = 0;            // 10 log10(255^2 / mean squared code difference); inf when exact
    double encode_seconds = 0;  // encoding time summed over the threads
    int effort = 0;             // the highest effort a tile of the level was encoded at
    // With a coverage threshold: texels whose alpha passes it, and their
    // fraction of the level, in the 8-bit level and in its decoded blocks.
    bool coverage_measured = false;
    double covered_before = 0, covered_after = 0;
    double coverage_before = 0, coverage_after = 0;
};

struct TextureWriteStats {
    uint64_t clamped = 0;  // stored values clamped: colour < 0, alpha outside [0, 1], |half| > 65504
    std::vector<BlockLevelStats> block_levels;  // DDS and KTX2: one per level
    std::optional<BlockFormat> block_format;   // DDS and KTX2: the one written
};

// One level a caller made, already encoded as the file stores it:
// options.data_type values in options.colorspace (alpha as
// options.alpha_associated says), interleaved, rows without padding.
struct EncodedLevel {
    int64_t width = 0, height = 0;
    const void* values = nullptr;
};

// Writes a caller's own levels as a tiled texture, tiled, compressed on
// options.threads threads and written by the writer mkmip's jobs use (the
// container from the path, as check_output takes it): level 0 first, then
// either no more or every level down to 1x1, each next_level_size() of the one
// before on each axis (mip/texture/pyramid.h). level0_mean_linear is level
// 0's mean per channel in linear light (oiio:AverageColor). The bytes do not
// depend on the thread count. The file appears complete or not at all. Throws
// mip::UsageError for a bad path, options or level sizes, mip::Error for I/O.
TextureWriteStats write_encoded_texture(const std::string& path, const std::vector<EncodedLevel>& levels,
                                        const ColorConfig& colors, const TextureWriteOptions& options,
                                        const std::vector<double>& level0_mean_linear);

// The value of a mipkit metadata key recorded in an existing texture (either
// storage), or empty when absent, the file is not readable, or it does not
// hold every tile or level its tables declare (cut after its header).
std::string read_recorded(const std::string& path, const std::string& key);

}  // namespace mip
