// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "jobs/level0_pass.h"

#include "mip/core/error.h"
#include "texture/pyramid_step.h"

#include <algorithm>

namespace mip::detail {

Level0Pass::Level0Pass(Level0Source& source, TextureFile& texture, bool same_codes, bool sum_rows,
                       std::function<void(double)> progress, std::function<void(ImageView)> before_write)
    : m_source(source), m_texture(texture), m_same_codes(same_codes), m_progress(std::move(progress)),
      m_before_write(std::move(before_write))
{
    if (sum_rows)
        m_sums.emplace(source.width(), source.height(), source.channels());
}

// Whole tile bands, so the last one may reach past `row`.
void Level0Pass::write_through(int64_t row, int threads)
{
    const int64_t h = m_source.height(), band = m_source.band_rows();
    for (; m_written < std::min(row, h); m_written += std::min(band, h - m_written)) {
        const int64_t n = std::min(band, h - m_written);
        if (m_same_codes) {
            m_texture.write_encoded_band(m_source.band(m_written), m_written, n);
        } else {
            if (m_band.empty())
                m_band = Image::uninitialized(m_source.width(), band, m_source.channels());
            ImageView view = m_band.view();
            view.height = n;
            m_source.decode_band(m_written, view, threads);
            if (m_before_write)
                m_before_write(view);
            m_texture.write_band(view, m_written, threads);
        }
        m_source.written_to(m_written + n);
    }
    if (m_progress)
        m_progress(double(m_written) / double(h));
}

Image Level0Pass::filter(const PyramidOptions& pyramid)
{
    // Called by the filter's workers, a few rows each, concurrently.
    const RowSource rows = [&](int64_t y0, ImageView out) {
        m_source.decode(y0, out);
        if (m_sums)
            m_sums->add(y0, out, 1);
    };
    // Rows level 1 has finished with, in order, one call at a time. Tiles need
    // only the stored rows, so they are written through `end` even where the
    // filter is not yet done with rows above `begin` (a periodic wrap's first
    // rows, last read by the last outputs).
    const RowsDone done = [&](int64_t begin, int64_t end) {
        // Every filter's 2:1 footprint reads every row, so all were summed.
        MIP_ASSERT(!m_sums || m_sums->first_missing(begin, end) == end);
        write_through(end, 1);
        m_source.filtered(begin, end);
    };
    const HelpWork help = [&] { return m_texture.help_compress(); };
    // A level 0 in memory is read where it is.
    const ResampleSource level0 = m_source.linear().data
                                      ? ResampleSource(m_source.linear())
                                      : ResampleSource(m_source.width(), m_source.height(), m_source.channels(), rows);
    Image level1 = next_level(level0, pyramid, done, help);
    write_through(m_source.height(), 1);
    return level1;
}

Image Level0Pass::run(const std::optional<PyramidOptions>& level1, int threads)
{
    m_texture.begin_level(m_source.width(), m_source.height());
    if (!level1)
        write_through(m_source.height(), threads);
    return level1 ? filter(*level1) : Image();
}

std::vector<double> Level0Pass::mean() const
{
    MIP_ASSERT(m_sums);
    return m_sums->total().mean();
}

}  // namespace mip::detail
