// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Output rows finished in any order by several workers and read in order by
// one writer, which waits for the rows it needs next: how resize writes its
// file while the resampler is still filling it.

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <vector>

namespace mip::detail {

class FinishedRows {
public:
    explicit FinishedRows(int64_t rows) : m_done(size_t(rows), 0) {}

    // Rows [y0, y0 + n) are in place (from any thread).
    void finished(int64_t y0, int64_t n)
    {
        std::lock_guard lock(m_mutex);
        for (int64_t y = y0; y < y0 + n; ++y)
            m_done[size_t(y)] = 1;
        const int64_t before = m_prefix;
        while (m_prefix < int64_t(m_done.size()) && m_done[size_t(m_prefix)])
            ++m_prefix;
        if (m_prefix != before)
            m_moved.notify_all();
    }

    // No more rows will come.
    void fail()
    {
        std::lock_guard lock(m_mutex);
        m_failed = true;
        m_moved.notify_all();
    }

    // Blocks until rows [0, rows) are in place: true, or false once they
    // never will be.
    bool wait(int64_t rows)
    {
        std::unique_lock lock(m_mutex);
        m_moved.wait(lock, [&] { return m_prefix >= rows || m_failed; });
        return m_prefix >= rows;
    }

private:
    std::mutex m_mutex;
    std::condition_variable m_moved;
    std::vector<char> m_done;
    int64_t m_prefix = 0;
    bool m_failed = false;
};

}  // namespace mip::detail
