// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// The resampler's scheduling, apart from its arithmetic: which source
// rows each output row finishes with, each worker's cache of decoded source
// rows, and the order in which finished parts are told to the caller.

#include "mip/core/error.h"
#include "mip/core/image.h"
#include "mip/resample/resample.h"
#include "resample/resample_run.h"

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <vector>

namespace mip::detail {

// For ResampleRun::done: the last output row that reads each source row.
class SourceRelease {
public:
    // src_height 0: nothing is ever released (no RowsDone).
    SourceRelease(const AxisWeights& wy, int64_t src_height) : m_last_use(size_t(src_height), -1)
    {
        if (src_height == 0)
            return;
        for (int64_t y = 0; y < wy.out_size(); ++y)
            for (int64_t k = wy.begin(y); k < wy.end(y); ++k)
                m_last_use[size_t(wy.indices()[k])] = y;
    }

    // Calls done() on the runs of source rows whose last use is in [y0, y1);
    // rows no output reads go with the first call (y0 == 0).
    void release(int64_t y0, int64_t y1, const RowsDone& done) const
    {
        const int64_t n = int64_t(m_last_use.size());
        int64_t run = -1;
        for (int64_t r = 0; r <= n; ++r) {
            const int64_t last = r < n ? m_last_use[size_t(r)] : 0;
            const bool now = r < n && (last < 0 ? y0 == 0 : last >= y0 && last < y1);
            if (now && run < 0)
                run = r;
            if (!now && run >= 0) {
                done(run, r);
                run = -1;
            }
        }
    }

private:
    std::vector<int64_t> m_last_use;  // -1: no output row reads it
};


// One worker's input rows: a few source rows, kept while the output rows
// moving down still read them.
class RowCache {
public:
    RowCache(int64_t row_width, int64_t src_height, int channels, int64_t slots)
        : m_rows(Image::uninitialized(row_width, slots, channels)), m_held(size_t(slots), -1),
          m_stamp(size_t(slots), -1), m_slot_of(size_t(src_height), -1)
    {
    }
    // Rows already in memory as they are needed: read where they are, nothing cached.
    explicit RowCache(ConstImageView rows) : m_direct(rows) {}

    // Forget every row (a new part of the output starts elsewhere).
    void clear()
    {
        for (size_t s = 0; s < m_held.size(); ++s) {
            if (m_held[s] >= 0)
                m_slot_of[size_t(m_held[s])] = -1;
            m_held[s] = -1;
            m_stamp[s] = -1;
        }
    }

    // Row j for output row y, loaded (load(j, one-row view)) on first use into
    // the slot no row of y needs that was used longest ago.
    template <class Load>
    const float* get(int32_t j, int64_t y, const Load& load)
    {
        if (m_direct.data)
            return m_direct.row(j);
        int32_t s = m_slot_of[size_t(j)];
        if (s < 0) {
            s = 0;
            for (size_t t = 1; t < m_stamp.size(); ++t)
                if (m_stamp[t] < m_stamp[size_t(s)])
                    s = int32_t(t);
            MIP_ASSERT(m_stamp[size_t(s)] < y);
            if (m_held[size_t(s)] >= 0)
                m_slot_of[size_t(m_held[size_t(s)])] = -1;
            ImageView row = m_rows.view();
            row.data = m_rows.row(s);
            row.height = 1;
            load(j, row);
            m_held[size_t(s)] = j;
            m_slot_of[size_t(j)] = s;
        }
        m_stamp[size_t(s)] = y;
        return m_rows.row(s);
    }

private:
    ConstImageView m_direct{};
    Image m_rows;
    std::vector<int32_t> m_held;   // the source row in each slot, -1: none
    std::vector<int64_t> m_stamp;  // the last output row that read each slot
    std::vector<int32_t> m_slot_of;
};

// The order the resampler's parts are handed to done() in. Parts
// finish in any order; done() hears of those below the finished prefix, in
// order, one worker at a time. A worker that finishes a part while another is
// in done() leaves the new prefix to it and goes on (done() may take a while:
// writing tiles, compressing some) instead of waiting with a core idle. A part
// more than `ahead` parts past what done() has been told of waits for it, its
// worker doing the caller's work (help) meanwhile if there is any, so the rows
// held for done() stay a few parts' worth.
class PartProgress {
public:
    // tell(from, to): parts [from, to) are finished (empty: nothing to tell).
    PartProgress(int64_t parts, std::function<void(int64_t, int64_t)> tell, const HelpWork& help, int64_t ahead)
        : m_done(size_t(parts), 0), m_tell(std::move(tell)), m_help(help), m_ahead(ahead)
    {
    }

    // Before a worker starts `part`. Every part before it has been taken by a
    // worker that is not waiting (its part is nearer), so what done() has been
    // told of moves on.
    // False once a worker has failed: no more parts are started.
    bool wait_turn(int64_t part)
    {
        if (!m_tell)
            return true;
        std::unique_lock lock(m_mutex);
        while (part >= m_released + m_ahead && !m_failed) {
            lock.unlock();
            const bool helped = m_help && m_help();
            lock.lock();
            if (!helped && part >= m_released + m_ahead && !m_failed)
                m_told.wait(lock);
        }
        return !m_failed;
    }

    void finish(int64_t part)
    {
        if (!m_tell)
            return;
        std::unique_lock lock(m_mutex);
        m_done[size_t(part)] = 1;
        while (m_prefix < int64_t(m_done.size()) && m_done[size_t(m_prefix)])
            ++m_prefix;
        if (m_telling || m_failed)
            return;
        m_telling = true;
        while (m_released < m_prefix) {
            const int64_t from = m_released, to = m_prefix;
            m_released = to;
            lock.unlock();
            try {
                m_tell(from, to);
            } catch (...) {
                lock.lock();
                m_telling = false;
                throw;  // the worker's failure: fail()
            }
            lock.lock();
            m_told.notify_all();
        }
        m_telling = false;
    }

    // Whatever a worker throws (the source, done(), help) ends the pass: no
    // worker waits for the part the failed one was doing, and done() is not
    // called again.
    void fail()
    {
        std::lock_guard lock(m_mutex);
        m_failed = true;
        m_told.notify_all();
    }

private:
    std::mutex m_mutex;
    std::condition_variable m_told;  // m_released moved on, or a worker failed
    std::vector<char> m_done;        // per part
    int64_t m_prefix = 0;            // parts [0, m_prefix) finished
    int64_t m_released = 0;          // parts [0, m_released) told, or being told
    bool m_telling = false, m_failed = false;
    std::function<void(int64_t, int64_t)> m_tell;
    const HelpWork& m_help;
    int64_t m_ahead;
};

}  // namespace mip::detail
