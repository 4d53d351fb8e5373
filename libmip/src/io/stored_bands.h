// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// The stored rows of a lazily read image (ReadOptions::lazy), a band of rows
// at a time: a band is read from the file by the first thread that asks for
// one of its rows (others wait for it), kept until released, and its buffer
// then serves a later band, so the pages are not faulted in again.

#include "mip/core/buffer.h"

#include "io/pending_rows.h"
#include "mip/io/image_io.h"

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <vector>

namespace mip::detail {

class StoredBands {
public:
    StoredBands(const StoredRows& source, int64_t height, size_t row_bytes, int64_t band_rows);

    int64_t bands() const { return int64_t(m_bands.size()); }
    int64_t rows_in(int64_t band) const;  // band_rows but for the last band

    // Row y's stored bytes, its band read first if no thread has yet; valid
    // until the band is released, and the band's later rows follow it.
    // Throws what reading threw (to every caller).
    const unsigned char* row(int64_t y);
    // The band's buffer goes back to the pool; none of its rows is asked for again.
    void release(int64_t b);
    bool released(int64_t b) const;

private:
    enum class State { Unread, Reading, Ready, Failed, Released };
    struct Band {
        State state = State::Unread;
        std::unique_ptr<ByteBuffer> buffer;
        std::exception_ptr error;
    };

    const StoredRows& m_source;
    int64_t m_height;
    size_t m_row_bytes;
    int64_t m_band_rows;
    mutable std::mutex m_mutex;
    std::condition_variable m_ready;
    std::vector<Band> m_bands;
    std::vector<std::unique_ptr<ByteBuffer>> m_pool;  // released buffers
};

}  // namespace mip::detail
