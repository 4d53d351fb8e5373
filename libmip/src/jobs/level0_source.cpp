// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "jobs/level0_source.h"

#include "io/pending_rows.h"

#include "core/release_pages.h"
#include "mip/core/error.h"

#include <algorithm>

namespace mip::detail {

Level0Source::Level0Source(LoadedImage& file, const RowDecoder& decoder, int64_t band_rows)
    : m_file(&file), m_decoder(&decoder), m_width(file.width), m_height(file.height), m_channels(file.channels),
      m_band_rows(band_rows), m_row_bytes(size_t(file.width) * size_t(file.channels) * info(file.stored_type).bytes)
{
    if (file.lazy) {
        m_bands.emplace(*file.lazy, file.height, m_row_bytes, band_rows);
        m_hash.emplace();
        m_filtered.assign(size_t(m_bands->bands()), 0);
    }
}

Level0Source::Level0Source(ConstImageView linear, int64_t band_rows)
    : m_linear(linear), m_width(linear.width), m_height(linear.height), m_channels(linear.channels),
      m_band_rows(band_rows), m_row_bytes(0)
{
}

void Level0Source::copy_linear(int64_t y0, ImageView out) const
{
    for (int64_t y = 0; y < out.height; ++y)
        std::copy_n(m_linear.row(y0 + y), size_t(m_width) * size_t(m_channels), out.row(y));
}

void Level0Source::decode(int64_t y0, ImageView out)
{
    if (!m_file) {
        copy_linear(y0, out);
        return;
    }
    if (!m_bands) {
        if (m_file->arrival)
            m_file->arrival->wait(y0 + out.height);
        m_decoder->decode(y0, out, 1);
        return;
    }
    // A band no one has asked for yet is read here.
    for (int64_t y = 0; y < out.height; ++y) {
        ImageView one = out;
        one.data = out.row(y);
        one.height = 1;
        m_decoder->decode_stored(m_bands->row(y0 + y), one, 1);
    }
}

const unsigned char* Level0Source::band(int64_t y0)
{
    MIP_ASSERT(m_file);
    const int64_t rows = std::min(m_band_rows, height() - y0);
    if (m_file->arrival)
        m_file->arrival->wait(y0 + rows);
    if (!m_bands)
        return m_file->stored.data() + size_t(y0) * m_row_bytes;
    const unsigned char* p = m_bands->row(y0);
    m_hash->add(p, size_t(rows) * m_row_bytes);
    return p;
}

void Level0Source::decode_band(int64_t y0, ImageView out, int threads)
{
    if (!m_file)
        copy_linear(y0, out);
    else if (m_file->stored.empty() && !m_bands)
        m_decoder->decode(y0, out, threads);  // held as float
    else
        m_decoder->decode_stored(band(y0), out, threads);
}

void Level0Source::written_to(int64_t row)
{
    const int64_t before = m_written;
    m_written = std::max(m_written, row);
    if (m_bands)
        for (int64_t b = before / m_band_rows; b * m_band_rows < m_written; ++b)
            try_release(b);
}

void Level0Source::filtered(int64_t begin, int64_t end)
{
    if (m_bands) {
        for (int64_t b = begin / m_band_rows; b * m_band_rows < end; ++b) {
            m_filtered[size_t(b)] += std::min(end, (b + 1) * m_band_rows) - std::max(begin, b * m_band_rows);
            try_release(b);
        }
    } else if (m_file && !m_file->arrival && !m_file->stored.empty()) {
        // A PNG still arriving keeps its rows: its hash is taken over all of
        // them at the end. Rows go only once written.
        MIP_ASSERT(m_written >= end);
        release_pages(m_file->stored.data() + size_t(begin) * m_row_bytes, size_t(end - begin) * m_row_bytes);
    }
}

// A band goes back to the pool once its tiles are written and the filter is
// done with all its rows.
void Level0Source::try_release(int64_t b)
{
    const bool written = std::min(height(), (b + 1) * m_band_rows) <= m_written;
    if (!m_bands->released(b) && written && m_filtered[size_t(b)] == m_bands->rows_in(b))
        m_bands->release(b);
}

Digest Level0Source::content(int threads)
{
    MIP_ASSERT(m_file);
    if (m_file->arrival) {
        finish_loading(*m_file);
        m_file->content = content_digest(*m_file, threads);
    } else if (m_hash) {
        m_file->content = content_digest(*m_file, m_hash->finish());
        m_hash.reset();
    }
    return m_file->content;
}

}  // namespace mip::detail
