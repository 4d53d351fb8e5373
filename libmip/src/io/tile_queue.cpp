// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "io/tile_queue.h"

#include "io/tile_copy.h"

#include <algorithm>
#include <cstring>

namespace mip::detail {

TileQueue::TileQueue(int64_t tile_width, int64_t tile_height, size_t pixel_bytes, int threads, TileCodec codec)
    : m_tile_width(tile_width), m_tile_height(tile_height), m_pixel_bytes(pixel_bytes), m_codec(std::move(codec))
{
    // threads - 1 workers beside the caller, which helps when it waits.
    for (int k = 1; k < resolve_threads(threads); ++k)
        m_workers.emplace_back([this] { worker(); });
}

TileQueue::~TileQueue() { stop(); }

void TileQueue::begin_level(int level, int64_t width, int64_t height)
{
    m_level = level;
    m_width = width;
    m_height = height;
}

// A source's tile, zero-padded past the level's right and bottom edges.
void TileQueue::make(TileJob& job) const
{
    const size_t tile_row = size_t(m_tile_width) * m_pixel_bytes;
    job.pixels.resize(tile_row * size_t(m_tile_height));
    if (job.cols == m_tile_width) {
        job.counted = (*job.source)(job.x0, job.y0, job.cols, job.rows, job.pixels.data());
        std::memset(job.pixels.data() + size_t(job.rows) * tile_row, 0, size_t(m_tile_height - job.rows) * tile_row);
    } else {
        thread_local ByteBuffer part;
        part.resize(size_t(job.cols * job.rows) * m_pixel_bytes);
        job.counted = (*job.source)(job.x0, job.y0, job.cols, job.rows, part.data());
        copy_padded_tile(part.data(), job.cols, job.rows, 0, m_tile_width, m_tile_height, m_pixel_bytes,
                         job.pixels.data());
    }
}

void TileQueue::compress(TileJob& job) const
{
    try {
        if (job.source)
            make(job);
        m_codec.compress(job);
    } catch (...) {
        job.error = std::current_exception();
    }
}

// Takes the first queued job (lock held, queue not empty) and compresses it
// with the lock released.
void TileQueue::compress_next(std::unique_lock<std::mutex>& lock)
{
    TileJob* job = m_queue.front();
    m_queue.pop_front();
    lock.unlock();
    compress(*job);
    lock.lock();
    job->done = true;
    m_job_done.notify_all();
}

void TileQueue::worker()
{
    std::unique_lock lock(m_mutex);
    for (;;) {
        m_work_ready.wait(lock, [&] { return m_stopping || !m_queue.empty(); });
        if (m_queue.empty())
            return;  // stopping, nothing left
        compress_next(lock);
    }
}

bool TileQueue::help()
{
    std::unique_lock lock(m_mutex);
    if (m_queue.empty())
        return false;
    compress_next(lock);
    return true;
}

std::unique_ptr<TileJob> TileQueue::new_job()
{
    if (m_spare.empty())
        return std::make_unique<TileJob>();
    std::unique_ptr<TileJob> job = std::move(m_spare.back());
    m_spare.pop_back();
    job->done = false;
    job->source = nullptr;
    job->counted = 0;
    job->error = nullptr;
    return job;
}

void TileQueue::submit(std::unique_ptr<TileJob> job)
{
    if (m_workers.empty()) {
        compress(*job);
        job->done = true;
    } else {
        std::lock_guard lock(m_mutex);
        m_queue.push_back(job.get());
        m_work_ready.notify_one();
    }
    m_pending.push_back(std::move(job));
}

// Every tile of the band [y0, y0 + rows), each job set up by fill (its
// pixels, or what makes them), then the finished ones written.
template <class Fill>
void TileQueue::submit_band(int64_t y0, int64_t rows, const Fill& fill)
{
    const int64_t tiles = (m_width + m_tile_width - 1) / m_tile_width;
    // At most a few bands in flight.
    m_max_pending = size_t(std::max<int64_t>(64, 4 * tiles));
    for (int64_t t = 0; t < tiles; ++t) {
        std::unique_ptr<TileJob> job = new_job();
        job->level = m_level;
        job->x0 = t * m_tile_width;
        job->y0 = y0;
        job->cols = std::min(m_tile_width, m_width - job->x0);
        job->rows = rows;
        fill(*job);
        submit(std::move(job));
    }
    drain(false);
}

void TileQueue::write_band(const unsigned char* pixels, int64_t y0, int64_t rows)
{
    const size_t tile_bytes = size_t(m_tile_width * m_tile_height) * m_pixel_bytes;
    submit_band(y0, rows, [&](TileJob& job) {
        job.pixels.resize(tile_bytes);
        copy_padded_tile(pixels, m_width, rows, job.x0, m_tile_width, m_tile_height, m_pixel_bytes,
                         job.pixels.data());
    });
}

uint64_t TileQueue::write_tiles(const TileSource& source)
{
    m_counted = 0;
    for (int64_t y0 = 0; y0 < m_height; y0 += m_tile_height)
        submit_band(y0, std::min(m_tile_height, m_height - y0), [&](TileJob& job) { job.source = &source; });
    drain(true);  // on an error, drain stops the workers: none reads `source` after
    return m_counted;
}

void TileQueue::end_level() { drain(true); }

// Writes finished tiles from the front; with `all`, or while more than
// max_pending wait, the caller compresses queued tiles itself or waits. On an
// error the workers are stopped first: none is still reading what a job
// points to.
void TileQueue::drain(bool all)
{
    try {
        drain_or_throw(all);
    } catch (...) {
        stop();
        throw;
    }
}

void TileQueue::drain_or_throw(bool all)
{
    for (;;) {
        while (!m_pending.empty()) {
            TileJob& front = *m_pending.front();
            {
                std::lock_guard lock(m_mutex);
                if (!front.done)
                    break;
            }
            if (front.error)
                std::rethrow_exception(front.error);
            m_codec.write(front);
            m_counted += front.counted;
            m_spare.push_back(std::move(m_pending.front()));
            m_pending.pop_front();
        }
        if (m_pending.empty() || (!all && m_pending.size() <= m_max_pending))
            return;
        std::unique_lock lock(m_mutex);
        if (!m_queue.empty())
            compress_next(lock);
        else
            m_job_done.wait(lock, [&] { return m_pending.front()->done; });
    }
}

void TileQueue::stop()
{
    {
        std::lock_guard lock(m_mutex);
        m_stopping = true;
        m_queue.clear();  // abandoned on error: nobody writes them
    }
    m_work_ready.notify_all();
    for (Task& t : m_workers)
        t.wait();
    m_workers.clear();
}

}  // namespace mip::detail
