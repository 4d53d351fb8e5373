// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// An image as read, before it is decoded: its stored values (or, for float
// files, its float pixels), rows perhaps still arriving from a PNG decoding on
// a thread of its own or still in a strip TIFF, and how rows become linear
// light (RowDecoder). What the readers give and the jobs stream; the public
// API decodes whole images (mip/io/image_io.h: load_linear).

#include "mip/io/image_io.h"

#include <memory>
#include <string>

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
    // LoadOptions::lazy: `stored` stays empty and its rows come from here.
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

// What a job may ask of a read beyond ReadOptions.
struct LoadOptions : ReadOptions {
    LoadOptions() = default;
    LoadOptions(const ReadOptions& read) : ReadOptions(read) {}  // neither of these
    // Decode the rows of a non-interlaced PNG on a thread of
    // their own after the header, so the caller can work on the first rows
    // (LoadedImage::arrival; other files are read at once). Not for "-".
    bool background = false;
    // Leave the stored rows in the file until RowDecoder asks
    // for them (LoadedImage::lazy), for a caller that reads each row about once
    // (resample; mkmip's one-pass path, which hashes them as they come): strip
    // TIFFs in 8-bit, 16-bit or half (other files are read at once). Not for "-".
    bool lazy = false;
};

// The first subimage, level 0. Throws mip::Error("PATH: what went wrong") for a
// missing, unreadable, truncated or corrupt file. "-" reads standard input (the
// format is recognised from the content).
LoadedImage read_image(const std::string& path, const LoadOptions& options = {});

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
LoadedImage load_stored(const std::string& path, const LoadOptions& options, bool hash = true);
// The colour space of a loaded file: colorspace if not empty, else its tag if
// known, else srgb for integer files and linear for half and float ones.
ColorSpace choose_colorspace(const LoadedImage& file, const ColorConfig& colors, const std::string& colorspace);

// The decoding half of load_linear, for a file already loaded (its stored copy
// is released).
LinearImage decode_linear(LoadedImage&& file, const ColorConfig& colors, const ColorSpace& space, int threads);

}  // namespace mip
