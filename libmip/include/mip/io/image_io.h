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

namespace detail {
class RowArrival;  // rows still being decoded (io/pending_rows.h)
class StoredRows;  // rows still in the file
}  // namespace detail

struct LoadedImage {
    // Set while rows are still arriving. First member, and reset first by the
    // destructor: the decoding thread stops before `stored` goes away.
    std::shared_ptr<const detail::RowArrival> arrival;
    Image pixels;  // float files' values; empty for the others, kept in `stored`
    // Every file but float ones: the values as the file stores them (uint8,
    // uint16 or half, per stored_type), interleaved (8-bit, 16-bit and half
    // files kept in their own type: a quarter to a half of float's memory,
    // decoded a band at a time by RowDecoder through exact tables).
    ByteBuffer stored;
    // ReadOptions::lazy: `stored` stays empty and its rows come from here.
    std::shared_ptr<const detail::StoredRows> lazy;
    PixelType stored_type = PixelType::Float;  // the file's type, mapped to the nearest
    std::string colorspace_tag;                 // the file's oiio:ColorSpace, may be empty
    int alpha_channel = -1;
    bool alpha_associated = false;  // colour already multiplied by alpha in the file
    std::vector<std::string> channel_names;
    std::string format_name;        // OIIO's name of the file format
    int64_t width = 0, height = 0;
    int channels = 0;
    Digest content;  // set by load_stored: of the stored values, their type and shape

    LoadedImage() = default;
    LoadedImage(LoadedImage&&) = default;
    LoadedImage& operator=(LoadedImage&&) = default;
    // Copy only after finish_loading: a copy's rows would not arrive (a lazy
    // one shares its reader).
    LoadedImage(const LoadedImage&) = default;
    LoadedImage& operator=(const LoadedImage&) = default;
    ~LoadedImage() { arrival.reset(); }
};

// Waits for every row of a file read in the background, or reads every row of
// a lazy one into `stored` (on `threads` threads; nothing when it was neither),
// and drops the arrival or the reader; throws what decoding threw.
void finish_loading(LoadedImage& file, int threads = 1);
// The content digest load_stored sets: of the stored values (all rows must
// have arrived), their type and shape.
Digest content_digest(const LoadedImage& file, int threads);
// The same from the digest of the stored values, taken by the caller (e.g. as
// the rows were read: DigestStream).
Digest content_digest(const LoadedImage& file, const Digest& values);

struct ReadOptions {
    int threads = 0;
    // Decode the rows of a non-interlaced PNG on a thread of
    // their own after the header, so the caller can work on the first rows
    // (LoadedImage::arrival; other files are read at once). Not for "-".
    bool background = false;
    // Leave the stored rows in the file until RowDecoder asks
    // for them (LoadedImage::lazy), for a caller that reads each row about once
    // (resample; mkmip's one-pass path, which hashes them as they come): strip
    // TIFFs in 8-bit, 16-bit or half (other files are read at once). Not for "-".
    bool lazy = false;
    // An image larger than this many bytes at float (width x height x
    // channels x 4) fails the read as soon as the header is read, before any
    // pixel memory is taken (mip/io/memory_cap.h). 0: none.
    int64_t max_bytes = 0;
};

// The first subimage, level 0. Throws mip::Error("PATH: what went wrong") for a
// missing, unreadable, truncated or corrupt file. "-" reads standard input (the
// format is recognised from the content).
LoadedImage read_image(const std::string& path, const ReadOptions& options = {});

// Decodes bands of rows of a loaded image (kept stored or float) to linear
// light, colour premultiplied by alpha when asked, non-finite values replaced by
// zero when asked. Used for whole images and for streaming large ones.
class RowDecoder {
public:
    RowDecoder(const LoadedImage& image, const ColorConfig& colors, const ColorSpace& space, bool premultiply,
               bool zero_nonfinite);
    int64_t width() const;
    int64_t height() const;
    int channels() const;
    // Rows [y0, y0 + out.height) into out (width x rows).
    void decode(int64_t y0, ImageView out, int threads) const;
    // out.height rows as the file stores them, contiguous at `stored` (rows of
    // a lazy image the caller read itself), into out.
    void decode_stored(const unsigned char* stored, ImageView out, int threads) const;

private:
    void finish_rows(ImageView out, int threads) const;  // non-finite values, premultiplication
    const LoadedImage& m_image;
    const ColorConfig& m_colors;
    ColorSpace m_space;
    bool m_premultiply;
    bool m_zero_nonfinite;
};

// read_image keeping the stored values, plus (when asked) the content digest.
LoadedImage load_stored(const std::string& path, const ReadOptions& options, bool hash = true);
// The colour space of a loaded file: colorspace if not empty, else its tag if
// known, else srgb for integer files and linear for half and float ones.
ColorSpace choose_colorspace(const LoadedImage& file, const ColorConfig& colors, const std::string& colorspace);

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
// The decoding half of load_linear, for a file already loaded (its stored copy
// is released).
LinearImage decode_linear(LoadedImage&& file, const ColorConfig& colors, const ColorSpace& space, int threads);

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

// Through the OpenImageIO module. Throws mip::Error("PATH: ...") for a file it
// cannot read as an image.
TextureHeader read_texture_header(const std::string& path);

}  // namespace mip
