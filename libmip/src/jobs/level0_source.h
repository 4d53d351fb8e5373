// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Level 0 of a texture job, as the pass that writes its tiles and filters
// level 1 from it sees it: rows on demand, from any thread, wherever they are
// — a linear image in memory (a job that needed every texel first), or the
// input's stored values: in memory, still arriving from a PNG decoding on a
// thread of its own, or still in a strip TIFF, read a tile band at a time as
// first asked for (and hashed in order as its bands are written). No consumer
// asks which.

#include "io/stored_bands.h"
#include "mip/color/color.h"
#include "mip/core/hash.h"
#include "io/loaded_image.h"

#include <cstdint>
#include <optional>
#include <vector>

namespace mip::detail {

class Level0Source {
public:
    // decoder: how rows become linear light (it must decode `file`); band_rows:
    // the writer's band (the tile height).
    Level0Source(LoadedImage& file, const RowDecoder& decoder, int64_t band_rows);
    // Linear values already in memory (no stored values: band() is not for it).
    Level0Source(ConstImageView linear, int64_t band_rows);

    int64_t width() const { return m_width; }
    int64_t height() const { return m_height; }
    int channels() const { return m_channels; }
    int64_t band_rows() const { return m_band_rows; }
    // Level 0 itself when it is a linear image in memory, else an empty view.
    ConstImageView linear() const { return m_linear; }

    // Linear rows [y0, y0 + out.height) into out; any thread, concurrently.
    void decode(int64_t y0, ImageView out);
    // The stored values of the writer's band at y0 (band_rows rows, fewer at
    // the bottom), waiting for rows still arriving; valid until the band is
    // given back. Bands are asked for in order, by one thread at a time, each
    // once: a lazily read file's are hashed as they come.
    const unsigned char* band(int64_t y0);
    // The same band decoded to linear light (a float file's rows copied).
    void decode_band(int64_t y0, ImageView out, int threads);
    // The writer has written every band above `row`, and the filter is done
    // with rows [begin, end) (no later output reads them): what neither needs
    // again goes back to the system.
    void written_to(int64_t row);
    void filtered(int64_t begin, int64_t end);
    // The digest of the stored values once every band has been asked for
    // (LoadedImage::content for a file read at once).
    Digest content(int threads);

private:
    void try_release(int64_t band);

    void copy_linear(int64_t y0, ImageView out) const;

    LoadedImage* m_file = nullptr;          // null: m_linear holds level 0
    const RowDecoder* m_decoder = nullptr;
    ConstImageView m_linear{};
    int64_t m_width, m_height;
    int m_channels;
    int64_t m_band_rows;
    size_t m_row_bytes;
    std::optional<StoredBands> m_bands;   // a lazily read file's
    std::optional<DigestStream> m_hash;   // of its bands, in order
    std::vector<int64_t> m_filtered;      // per band: the rows the filter is done with
    int64_t m_written = 0;                // rows above it written
};

}  // namespace mip::detail
