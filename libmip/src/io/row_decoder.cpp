// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// Rows of a loaded image as linear float: from its stored values (in memory,
// or read from the file as asked), decoded, non-finite values zeroed and
// colour premultiplied as the job asks.

#include "io/loaded_image.h"

#include "io/pending_rows.h"
#include "mip/core/buffer.h"
#include "mip/core/error.h"
#include "mip/core/parallel.h"

#include <Imath/half.h>

#include <algorithm>
#include <cmath>

namespace mip {

RowDecoder::RowDecoder(const LoadedImage& image, const ColorConfig& colors, const ColorSpace& space, bool premultiply,
                       bool zero_nonfinite)
    : m_image(image), m_colors(colors), m_space(space), m_premultiply(premultiply), m_zero_nonfinite(zero_nonfinite)
{
}

int64_t RowDecoder::width() const { return m_image.width; }
int64_t RowDecoder::height() const { return m_image.height; }
int RowDecoder::channels() const { return m_image.channels; }

void RowDecoder::decode(int64_t y0, ImageView out, int threads) const
{
    MIP_ASSERT(out.width == m_image.width && out.channels == m_image.channels && out.pixel_stride == out.channels);
    MIP_ASSERT(y0 >= 0 && y0 + out.height <= m_image.height);
    if (m_image.arrival)
        m_image.arrival->wait(y0 + out.height);
    const size_t row_values = size_t(m_image.width) * size_t(m_image.channels);
    const size_t row_bytes = row_values * info(m_image.stored_type).bytes;
    // Row y0 as stored: in the LoadedImage, or read from the file.
    if (m_image.lazy) {
        // This thread's rows; the buffer stays for its next call.
        thread_local ByteBuffer rows;
        if (rows.size() < size_t(out.height) * row_bytes)
            rows.resize(size_t(out.height) * row_bytes);
        m_image.lazy->read(y0, out.height, rows.data());
        decode_stored(rows.data(), out, threads);
    } else if (!m_image.stored.empty()) {
        decode_stored(m_image.stored.data() + size_t(y0) * row_bytes, out, threads);
    } else {
        for (int64_t y = 0; y < out.height; ++y)
            std::copy_n(m_image.pixels.row(y0 + y), row_values, out.row(y));
        m_colors.to_linear(out, m_image.alpha_channel, m_space, m_image.stored_type, threads);
        finish_rows(out, threads);
    }
}

void RowDecoder::decode_stored(const unsigned char* first, ImageView out, int threads) const
{
    MIP_ASSERT(out.width == m_image.width && out.channels == m_image.channels && out.pixel_stride == out.channels);
    MIP_ASSERT(m_image.stored_type != PixelType::Float);
    const int alpha = m_image.alpha_channel;
    const size_t row_values = size_t(m_image.width) * size_t(m_image.channels);
    if (m_image.stored_type == PixelType::Half) {
        const half* in = reinterpret_cast<const half*>(first);
        parallel_for(out.height, threads, [&](int64_t a, int64_t b) {
            for (int64_t y = a; y < b; ++y) {
                const half* r = in + size_t(y) * row_values;
                float* o = out.row(y);
                for (size_t i = 0; i < row_values; ++i)
                    o[i] = float(r[i]);
            }
        });
        m_colors.to_linear(out, alpha, m_space, m_image.stored_type, threads);
    } else {
        m_colors.decode_codes(first, m_image.stored_type == PixelType::UInt8 ? 8 : 16, out, alpha, m_space, threads);
    }
    finish_rows(out, threads);
}

void RowDecoder::finish_rows(ImageView out, int threads) const
{
    const size_t row_values = size_t(m_image.width) * size_t(m_image.channels);
    if (m_zero_nonfinite)
        parallel_for(out.height, threads, [&](int64_t a, int64_t b) {
            for (int64_t y = a; y < b; ++y) {
                float* o = out.row(y);
                for (size_t i = 0; i < row_values; ++i)
                    if (!std::isfinite(o[i]))
                        o[i] = 0.0f;
            }
        });
    if (m_premultiply)
        premultiply(out, m_image.alpha_channel, threads);
}

}  // namespace mip
