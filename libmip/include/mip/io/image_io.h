// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Reading images as stored — TIFF, PNG, OpenEXR, JPEG, Targa, BMP, PSD and
// Radiance HDR through their codecs (stb_image for the last four),
// everything else through the OpenImageIO module: no colour transform, alpha
// left as the file has it (readers that would premultiply in encoded values
// are asked not to), integer codes normalised to [0, 1].

#include "mip/core/buffer.h"
#include "mip/color/color.h"
#include "mip/core/hash.h"
#include "mip/core/image.h"
#include "mip/core/pixel_type.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace mip {

struct ReadOptions {
    int threads = 0;
    // An image larger than this many bytes at float (width x height x
    // channels x 4) fails the read as soon as the header is read, before any
    // pixel memory is taken (mip/io/memory_cap.h). 0: none.
    int64_t max_bytes = 0;
};

struct LoadedImage;  // what the readers give (private: io/loaded_image.h)

// An image as its file stores it, not decoded: values of type() (the file's
// type mapped to the nearest of uint8, uint16, half and float), interleaved,
// rows without padding; no colour transform, alpha as the file has it.
class StoredImage {
public:
    explicit StoredImage(std::shared_ptr<const LoadedImage> file);
    int64_t width() const;
    int64_t height() const;
    int channels() const;
    PixelType type() const;
    int alpha_channel() const;         // -1: none
    bool alpha_associated() const;     // colour already multiplied by alpha in the file
    const std::string& colorspace_tag() const;  // the file's, may be empty
    const void* values() const;

private:
    std::shared_ptr<const LoadedImage> m_file;
};

// The first subimage, level 0, read with the codecs mkmip reads it with, on
// options.threads threads. Throws mip::Error("PATH: what went wrong") for a
// missing, unreadable or corrupt file, and for one over options.max_bytes.
StoredImage read_stored(const std::string& path, const ReadOptions& options = {});

// An image decoded to linear light, colour premultiplied by alpha (except data).
struct LinearImage {
    Image pixels;
    ColorSpace space;               // what the stored values were encoded in
    PixelType stored_type = PixelType::Float;
    int alpha_channel = -1;
    bool premultiplied = false;     // colour is premultiplied by alpha now
    bool was_associated = false;    // the file stored premultiplied colour
    std::vector<std::string> channel_names;
    Digest content;                 // of the stored pixel values, their type and shape
};

// read_image, then choose the colour space (colorspace if not empty, else the
// file's tag if known, else srgb for integer files and linear for float ones),
// decode to linear and premultiply straight alpha in linear light ("raw" data is
// neither decoded nor premultiplied). Throws mip::UsageError for an unknown
// colour space, mip::Error for a bad file.
LinearImage load_linear(const std::string& path, const ColorConfig& colors, const std::string& colorspace,
                        const ReadOptions& options);
// Values a caller holds in memory (the Python package's arrays), as a file
// would store them: interleaved rows without padding, uint8 or uint16 codes
// (full range), half or float values.
struct PixelsInMemory {
    const void* values = nullptr;
    PixelType type = PixelType::UInt8;
    int64_t width = 0, height = 0;
    int channels = 0;
    int alpha_channel = -1;         // -1: none
    bool alpha_associated = false;  // colour already multiplied by alpha
};
// load_linear for values in memory, read where they are: colorspace if not
// empty, else srgb for integers and linear for half and float. Throws
// mip::UsageError for an unknown colour space or a shape that holds nothing.
LinearImage decode_linear(const PixelsInMemory& pixels, const ColorConfig& colors, const std::string& colorspace,
                          int threads);
// The colour space decode_linear takes them to be in (a usage error for an
// unknown name).
ColorSpace choose_colorspace(const PixelsInMemory& pixels, const ColorConfig& colors, const std::string& colorspace);
// Whether decode_linear would leave every value as it is (float values in a
// linear or raw space, with no alpha or alpha already multiplied in): then a
// caller may read them in place instead of decoding a copy.
bool decodes_to_itself(const PixelsInMemory& pixels, const ColorSpace& space);

struct ImageWriteOptions {
    PixelType data_type = PixelType::UInt8;
    ColorSpace colorspace;           // the encoding of the stored values
    int alpha_channel = -1;
    bool alpha_associated = false;   // how the values handed in relate to alpha
    std::vector<std::string> channel_names;
    std::string format;              // "png", "tif", "exr", "jpg"...; empty: from the path
    std::string compression;         // the format's name for it; empty: the format's default
    int threads = 0;
    // write_encoded_image only: when set, the values are still arriving while
    // the file is written (in order, so the file is the same). The writer
    // calls it before it reads rows; it returns once rows [0, rows) are in
    // place, or false when they never will be (the write then fails, leaving
    // nothing behind).
    std::function<bool(int64_t rows)> rows_ready;
};

// Writes a plain (scanline) image: encodes the linear values and writes them
// (TIFF, OpenEXR and sRGB PNG with their codecs, a zip TIFF's strips
// compressed on the pool; other formats through the OpenImageIO module) under
// a temporary name renamed into place when complete. "-"
// writes to standard output (options.format is then required). Throws
// mip::UsageError for a format or type the file cannot take, mip::Error for I/O.
void write_image(const std::string& path, ConstImageView linear, const ColorConfig& colors,
                 const ImageWriteOptions& options);
// The writing half of write_image, for values already encoded as
// ColorConfig::encode leaves them (options.data_type, width x height x channels,
// interleaved, no row padding).
void write_encoded_image(const std::string& path, int64_t width, int64_t height, int channels, const void* encoded,
                         const ImageWriteOptions& options);

// "png, tif, exr, jpg, hdr"
std::string output_format_names();
// The type to write when the caller asked for none: `wanted` if the format
// (from `format`, else from the path's extension) stores it, else the nearest it
// does. Throws mip::UsageError for an unknown format.
PixelType storable_image_type(const std::string& path, const std::string& format, PixelType wanted);
// Whether that format stores premultiplied (associated) alpha: TIFF and OpenEXR
// do, PNG and JPEG store straight alpha.
bool output_alpha_associated(const std::string& path, const std::string& format);
// Whether write_encoded_image compresses that format as one serial stream on
// its own thread while the rows arrive (PNG's zlib stream), the slowest part
// of a job producing them: the producer leaves it a core. Other formats are
// compressed on the pool (TIFF, OpenEXR) or written once every row is there.
bool output_written_as_one_stream(const std::string& path, const std::string& format);

// What a texture file's header says, without decoding pixels.
struct TextureHeader {
    std::string format_name;
    int channels = 0;
    uint64_t pixel_bytes = 0;  // bytes per texel, all channels, as stored
    std::string data_type;     // OIIO's name of the stored type
    uint64_t tile_width = 0;   // 0: scanline file
    uint64_t tile_height = 0;
    std::vector<std::pair<uint64_t, uint64_t>> level_sizes;  // subimage 0, every MIP level
    uint64_t file_bytes = 0;
};

// Through the OpenImageIO module (PNG's by libpng). Throws mip::Error("PATH:
// ...") for a file it cannot read as an image, or that does not hold its
// pixels: a tiled file's tiles are checked against its length from its
// tables; any other image is read whole (refused over max_bytes at float, 0
// for the default cap) and its pixels dropped.
TextureHeader read_texture_header(const std::string& path, int64_t max_bytes = 0);

}  // namespace mip
