// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// The tiles of a texture level compressed on worker threads while the caller
// goes on producing rows (filtering the next level, decoding the next band),
// and written by the caller in submission order, so the file is the same for
// any thread count: a tile's bytes depend only on its pixels and its level.
// Every tiled container (TIFF, OpenEXR) writes through one of these; the
// container gives the codec (how a tile is compressed, how it is written).

#include "mip/core/buffer.h"
#include "mip/core/parallel.h"

#include <array>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

namespace mip::detail {

// Writes the pixels of one tile's part of the level, cols x rows at (x0, y0),
// as the file stores them, packed (cols pixels a row) into out, and returns
// how many values it clamped. Called on any of the writer's threads, for
// several tiles at once.
using TileSource = std::function<uint64_t(int64_t x0, int64_t y0, int64_t cols, int64_t rows, unsigned char* out)>;

// One tile: its padded pixels (tile_width x tile_height, zero past the level's
// edges), made from a TileSource by the compressing thread or given, and what
// the codec made of them. Jobs are reused once written, buffers and all (a
// fresh pair of buffers per tile was a fifth of a 2-thread job's page faults).
struct TileJob {
    ByteBuffer pixels;  // every byte written before use: not zero-filled first
    ByteBuffer compressed;
    const TileSource* source = nullptr;  // null: pixels given
    int level = 0;
    int64_t x0 = 0, y0 = 0, cols = 0, rows = 0;  // the tile's part of the level
    uint64_t counted = 0;                        // what source returned
    // What the codec measured of the tile, for its write to add up (the
    // block containers' squared errors, encoding time and effort); zero
    // otherwise.
    std::array<double, 6> measured{};
    bool done = false;                           // guarded by the queue's mutex
    std::exception_ptr error;                    // what making or compressing the tile threw
};

struct TileCodec {
    // Fills job.compressed from job.pixels; any thread, several at once. Throws
    // on failure.
    std::function<void(TileJob&)> compress;
    // Writes one compressed tile; the caller's thread, in submission order.
    std::function<void(const TileJob&)> write;
};

class TileQueue {
public:
    TileQueue(int64_t tile_width, int64_t tile_height, size_t pixel_bytes, int threads, TileCodec codec);
    ~TileQueue();
    TileQueue(const TileQueue&) = delete;
    TileQueue& operator=(const TileQueue&) = delete;

    void begin_level(int level, int64_t width, int64_t height);
    // One band of rows [y0, y0 + rows), rows == tile height except at the
    // bottom, interleaved, width x rows pixels.
    void write_band(const unsigned char* pixels, int64_t y0, int64_t rows);
    // Every tile of the level, each made by the thread that compresses it;
    // returns the sum of the source's counts.
    uint64_t write_tiles(const TileSource& source);
    // Compresses one tile waiting for a thread, on the calling one (any
    // thread, while another writes bands): false when none is waiting.
    bool help();
    // Waits for and writes every tile submitted.
    void end_level();
    // Stops the workers (abandoning queued tiles); idempotent.
    void stop();

private:
    void make(TileJob& job) const;
    void compress(TileJob& job) const;
    void compress_next(std::unique_lock<std::mutex>& lock);
    void worker();
    std::unique_ptr<TileJob> new_job();
    void submit(std::unique_ptr<TileJob> job);
    template <class Fill>
    void submit_band(int64_t y0, int64_t rows, const Fill& fill);
    void drain(bool all);
    void drain_or_throw(bool all);

    int64_t m_tile_width, m_tile_height;
    size_t m_pixel_bytes;
    TileCodec m_codec;
    int m_level = 0;
    int64_t m_width = 0, m_height = 0;
    std::vector<Task> m_workers;
    std::mutex m_mutex;
    std::condition_variable m_work_ready, m_job_done;
    std::deque<TileJob*> m_queue;                    // not yet taken by anyone
    std::deque<std::unique_ptr<TileJob>> m_pending;  // submitted, not yet written (caller only)
    std::vector<std::unique_ptr<TileJob>> m_spare;   // written, to be reused (caller only)
    bool m_stopping = false;
    size_t m_max_pending = 256;
    uint64_t m_counted = 0;  // the sources' counts of the tiles written
};

}  // namespace mip::detail
