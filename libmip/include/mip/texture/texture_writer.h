// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Writing tiled, MIP-mapped textures with libtiff and libdeflate (tiles
// compressed on the pool) or OpenEXR: TIFF (.tx, .tif, .tiff) with one
// directory per level, or OpenEXR (.exr) with MIPMAP levels rounded down. The
// metadata is what OpenImageIO's TextureSystem reads: textureformat "Plain
// Texture", wrapmodes, oiio:ColorSpace, associated alpha, oiio:AverageColor.
//
// The file is written under a temporary name in the output's directory and
// renamed into place only when complete, so a failure never leaves a partial file
// and never touches an existing one.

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

enum class FileFormat { Tiff, OpenEXR };

struct FileFormatInfo {
    FileFormat format;
    std::string_view name;         // as mipkit names it
    std::string_view extensions;   // space-separated, with dots
    std::string_view compressions; // space-separated; the first is the default
    int tile_multiple;             // tile sizes must be multiples of this
    bool integer_types;            // can store uint8 and uint16
};

inline constexpr std::array<FileFormatInfo, 2> file_format_table{{
    {FileFormat::Tiff, "tiff", ".tx .tif .tiff", "zip none lzw packbits", 16, true},
    {FileFormat::OpenEXR, "exr", ".exr",
     "zip none zips rle piz pxr24 b44 b44a dwaa dwab", 1, false},
}};

const FileFormatInfo& info(FileFormat format);
// From the path's extension (case-insensitive); nullopt if none matches.
std::optional<FileFormat> format_for_path(const std::string& path);
bool supports_compression(FileFormat format, std::string_view compression);
// The type a file of this format gets when the caller asked for none: `wanted`
// if the format stores it, else half (OpenEXR has no 8/16-bit integers).
PixelType storable_type(FileFormat format, PixelType wanted);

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
};

struct TextureWriteStats {
    uint64_t clamped = 0;  // stored values clamped: colour < 0, alpha outside [0, 1], |half| > 65504
};

// The value of a mipkit metadata key recorded in an existing texture (either
// storage), or empty when absent or the file is not readable.
std::string read_recorded(const std::string& path, const std::string& key);

// Sums of every channel over rows, in double, row by row: the same totals
// whether the rows come all at once or in bands.
struct ChannelSums {
    std::vector<double> sum;
    uint64_t texels = 0;
    void add(ConstImageView rows, int threads = 1);
    std::vector<double> mean() const;
};
// The mean of every channel.
std::vector<double> mean_linear(ConstImageView image);

// A texture written one level at a time (level 0 first), each either from memory
// or from a row source read a band of tile rows at a time, so a huge level 0
// never has to exist as one float image. Nothing is created before the first
// level; finish() renames the complete file into place, and a TextureFile
// destroyed unfinished removes its temporary file.
class TextureFile {
public:
    TextureFile(const std::string& path, const ColorConfig& colors, const TextureWriteOptions& options, int channels,
                const std::vector<double>& level0_mean_linear, bool mipmapped);
    ~TextureFile();
    TextureFile(const TextureFile&) = delete;
    TextureFile& operator=(const TextureFile&) = delete;

    // A whole level held as float. TIFF: each tile's part of the level is
    // copied, clamped, encoded and compressed by one of the writer's threads;
    // the level is not changed.
    void write_level(ConstImageView level);
    // The same from a level the caller is done with. OpenEXR: clamped in place
    // as writing clamps it, and encoded straight from its rows (no copy of the
    // level); TIFF: as write_level.
    void write_level_in_place(ImageView level);
    // A level in parts, for a caller that interleaves it with other work
    // (filtering level 1 while level 0's tiles compress): begin, then its bands
    // of tile rows in order (rows == tile height except at the bottom), each
    // either linear values (write_band: clamped in place, counted, and
    // encoded on `threads` threads) or values already encoded as the file
    // stores them (write_encoded_band: options.data_type in
    // options.colorspace, interleaved, written as they are), then end.
    void begin_level(int64_t width, int64_t height);
    void write_band(ImageView rows, int64_t y0, int threads);
    void write_encoded_band(const unsigned char* encoded, int64_t y0, int64_t rows);
    void end_level();
    // Compresses one TIFF tile of those bands still waiting for a thread, on
    // the calling one (any thread, while another writes bands): false when
    // there is none (or the file is OpenEXR). A HelpWork for resample's workers (ResampleRun).
    bool help_compress();
    // The mean of level 0 when the constructor was given none, and the metadata
    // (replacing options.metadata) when it was not known either: TIFF only (its
    // description is written with the directory, at the end of level 0), before
    // level 0 ends.
    void set_level0_metadata(const std::vector<double>& level0_mean_linear,
                             const std::vector<std::pair<std::string, std::string>>& metadata);
    TextureWriteStats finish();
    FileFormat format() const;

private:
    // begin_level, each band of tile rows as band(y0, rows) gives it (its
    // values may be clamped in place), end_level.
    void write_bands(int64_t width, int64_t height, const std::function<ImageView(int64_t, int64_t)>& band);
    // TIFF: begin_level, every tile made by the writer's thread that compresses
    // it, end_level.
    void write_tiles(ConstImageView level);
    struct Impl;
    std::unique_ptr<Impl> m;
};

// Encodes every level (linear float) into options.data_type and writes them all.
// Throws mip::UsageError for options the format cannot take, mip::Error naming
// the path for I/O failures.
TextureWriteStats write_texture(const std::string& path, const std::vector<Image>& levels,
                                const ColorConfig& colors, const TextureWriteOptions& options);

}  // namespace mip
