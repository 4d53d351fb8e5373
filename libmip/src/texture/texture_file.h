// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// A texture written one level at a time (level 0 first), each either from
// memory or in bands of tile rows, so a huge level 0 never has to exist as one
// float image. The container (TIFF, OpenEXR: texture_container.h) is chosen
// from the path; its tiles are compressed on the writer's threads and written
// in order whatever the container. Nothing is created before the first level;
// finish() renames the complete file into place, and a TextureFile destroyed
// unfinished removes its temporary file.

#include "mip/color/color.h"
#include "mip/core/image.h"
#include "mip/texture/texture_writer.h"

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace mip::detail {

class TextureFile {
public:
    // level0_mean_linear may be empty only when the format takes its metadata
    // late (late_metadata()): set_level0_metadata gives it then.
    TextureFile(const std::string& path, const ColorConfig& colors, const TextureWriteOptions& options, int channels,
                const std::vector<double>& level0_mean_linear, bool mipmapped);
    ~TextureFile();
    TextureFile(const TextureFile&) = delete;
    TextureFile& operator=(const TextureFile&) = delete;

    // A whole level held as float: each tile's part of it copied, clamped,
    // encoded and compressed by one of the writer's threads; the level is not
    // changed.
    void write_level(ConstImageView level);
    // A level in parts, for a caller that interleaves it with other work
    // (filtering level 1 while level 0's tiles compress): begin, then its bands
    // of tile rows in order (rows == tile height except at the bottom), each
    // either linear values (write_band: clamped in place, counted, and encoded
    // on `threads` threads) or values already encoded as the file stores them
    // (write_encoded_band: options.data_type in options.colorspace,
    // interleaved, written as they are), then end.
    void begin_level(int64_t width, int64_t height);
    void write_band(ImageView rows, int64_t y0, int threads);
    void write_encoded_band(const unsigned char* encoded, int64_t y0, int64_t rows);
    void end_level();
    // Compresses one tile of those bands still waiting for a thread, on the
    // calling one (any thread, while another writes bands): false when there
    // is none. A HelpWork for resample's workers (resample/resample_run.h).
    bool help_compress();
    // The colour space the file stores values in: the options', but linear
    // for sRGB colour in a block format that has no sRGB variant (bc4, bc5).
    const ColorSpace& colorspace() const;
    // Whether the metadata may still be given until level 0 ends.
    bool late_metadata() const;
    // The mean of level 0 when the constructor was given none, and the metadata
    // (replacing options.metadata) when it was not known either: before level 0
    // ends, and only when late_metadata().
    void set_level0_metadata(const std::vector<double>& level0_mean_linear,
                             const std::vector<std::pair<std::string, std::string>>& metadata);
    TextureWriteStats finish();

private:
    struct Impl;
    std::unique_ptr<Impl> m;
};

}  // namespace mip::detail
