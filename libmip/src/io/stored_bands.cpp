// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "io/stored_bands.h"

#include "mip/core/error.h"

#include <algorithm>

namespace mip::detail {

StoredBands::StoredBands(const StoredRows& source, int64_t height, size_t row_bytes, int64_t band_rows)
    : m_source(source), m_height(height), m_row_bytes(row_bytes), m_band_rows(std::max<int64_t>(1, band_rows)),
      m_bands(size_t((height + m_band_rows - 1) / m_band_rows))
{
}

int64_t StoredBands::rows_in(int64_t b) const { return std::min(m_band_rows, m_height - b * m_band_rows); }

const unsigned char* StoredBands::row(int64_t y)
{
    MIP_ASSERT(y >= 0 && y < m_height);
    const int64_t b = y / m_band_rows;
    Band& band = m_bands[size_t(b)];
    std::unique_lock lock(m_mutex);
    m_ready.wait(lock, [&] { return band.state != State::Reading; });
    MIP_ASSERT(band.state != State::Released);
    if (band.state == State::Unread) {
        band.state = State::Reading;
        std::unique_ptr<ByteBuffer> buffer;
        if (!m_pool.empty()) {
            buffer = std::move(m_pool.back());
            m_pool.pop_back();
        }
        lock.unlock();
        std::exception_ptr error;
        try {
            if (!buffer)
                buffer = std::make_unique<ByteBuffer>(size_t(m_band_rows) * m_row_bytes);
            m_source.read(b * m_band_rows, rows_in(b), buffer->data());
        } catch (...) {
            error = std::current_exception();
        }
        lock.lock();
        band.buffer = std::move(buffer);
        band.error = error;
        band.state = error ? State::Failed : State::Ready;
        m_ready.notify_all();
    }
    if (band.state == State::Failed)
        std::rethrow_exception(band.error);
    return band.buffer->data() + size_t(y - b * m_band_rows) * m_row_bytes;
}

void StoredBands::release(int64_t b)
{
    std::lock_guard lock(m_mutex);
    Band& band = m_bands[size_t(b)];
    MIP_ASSERT(band.state == State::Ready);
    m_pool.push_back(std::move(band.buffer));
    band.state = State::Released;
}

bool StoredBands::released(int64_t b) const
{
    std::lock_guard lock(m_mutex);
    return m_bands[size_t(b)].state == State::Released;
}

}  // namespace mip::detail
