// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "io/tiff_writer.h"

#include "io/tiff_deflate.h"
#include "io/tiff_tags.h"
#include "io/tile_copy.h"

#include "mip/core/buffer.h"
#include "mip/core/error.h"
#include "mip/core/parallel.h"

#include <tiffio.h>

#include <algorithm>
#include <cerrno>
#include <condition_variable>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <deque>
#include <exception>
#include <mutex>
#include <new>

namespace mip::detail {

// One tile to compress: the padded pixels in (or made from a TileSource by the
// compressing thread), the deflate stream out. Jobs are reused once written,
// buffers and all (a fresh pair of buffers per tile was a fifth of a 2-thread
// job's page faults, in the threads' own malloc arenas).
struct TileJob {
    ByteBuffer pixels;  // every byte written before use: not zero-filled first
    ByteBuffer compressed;
    const TiffTextureWriter::TileSource* source = nullptr;  // null: pixels given
    int64_t x0 = 0, y0 = 0, cols = 0, rows = 0;             // the tile's part of the level
    uint64_t counted = 0;                                   // what source returned
    uint32_t index = 0;  // TIFF tile number
    bool done = false;   // guarded by Impl::mutex
    bool empty = false;        // deflate gave no bytes
    std::exception_ptr error;  // what making or compressing the tile threw
};

struct TiffTextureWriter::Impl {
    TIFF* tif = nullptr;
    std::string shown;
    TiffTextureOptions options;
    std::string error;
    int64_t width = 0, height = 0;
    size_t pixel_bytes = 0;
    int level = 0;

    // Tiles are compressed by workers while the caller goes on producing rows
    // (filtering the next level, decoding the next band); the caller writes them
    // in submission order, so the file is the same for any thread count. A
    // tile's bytes depend only on its pixels and the level.
    std::vector<Task> workers;
    std::mutex mutex;
    std::condition_variable work_ready, job_done;
    std::deque<TileJob*> queue;                      // not yet taken by anyone
    std::deque<std::unique_ptr<TileJob>> pending;    // submitted, not yet written (caller only)
    std::vector<std::unique_ptr<TileJob>> spare;     // written, to be reused (caller only)
    bool stopping = false;
    size_t max_pending = 256;
    uint64_t counted = 0;  // the sources' counts of the tiles written

    [[noreturn]] void fail(const std::string& what) const
    {
        throw Error(shown + ": " + what + (error.empty() ? "" : ": " + error));
    }

    // A write the system refused says why (libtiff's own text for it names a
    // scanline of a tiled file: "Write error at scanline 4294967295").
    [[noreturn]] void fail_write(const std::string& what, int errno_value) const
    {
        if (errno_value == 0)
            fail(what);
        throw Error(shown + ": " + what + ": " + std::strerror(errno_value));
    }

    // A source's tile, zero-padded past the level's right and bottom edges.
    void make(TileJob& job) const
    {
        const TiffTextureOptions& o = options;
        const size_t tile_row = size_t(o.tile_width) * pixel_bytes;
        job.pixels.resize(tile_row * size_t(o.tile_height));
        if (job.cols == o.tile_width) {
            job.counted = (*job.source)(job.x0, job.y0, job.cols, job.rows, job.pixels.data());
            std::memset(job.pixels.data() + size_t(job.rows) * tile_row, 0,
                        size_t(o.tile_height - job.rows) * tile_row);
        } else {
            thread_local ByteBuffer part;
            part.resize(size_t(job.cols * job.rows) * pixel_bytes);
            job.counted = (*job.source)(job.x0, job.y0, job.cols, job.rows, part.data());
            copy_padded_tile(part.data(), job.cols, job.rows, 0, o.tile_width, o.tile_height, pixel_bytes,
                             job.pixels.data());
        }
    }

    void compress(TileJob& job) const
    {
        const TiffTextureOptions& o = options;
        try {
            if (job.source)
                make(job);
            // Uncompressed, or compressed by libtiff when written (LZW, PackBits).
            if (o.compression != COMPRESSION_ADOBE_DEFLATE) {
                std::swap(job.compressed, job.pixels);
                return;
            }
            job.empty = !deflate_block(job.pixels.data(), o.tile_width, o.tile_height, o.channels, o.data_type,
                                       job.compressed);
        } catch (...) {
            job.error = std::current_exception();
        }
    }

    // Takes the first queued job (lock held, queue not empty) and compresses
    // it with the lock released.
    void compress_next(std::unique_lock<std::mutex>& lock)
    {
        TileJob* job = queue.front();
        queue.pop_front();
        lock.unlock();
        compress(*job);
        lock.lock();
        job->done = true;
        job_done.notify_all();
    }

    void worker()
    {
        std::unique_lock lock(mutex);
        for (;;) {
            work_ready.wait(lock, [&] { return stopping || !queue.empty(); });
            if (queue.empty())
                return;  // stopping, nothing left
            compress_next(lock);
        }
    }

    bool help()
    {
        std::unique_lock lock(mutex);
        if (queue.empty())
            return false;
        compress_next(lock);
        return true;
    }

    std::unique_ptr<TileJob> new_job()
    {
        if (spare.empty())
            return std::make_unique<TileJob>();
        std::unique_ptr<TileJob> job = std::move(spare.back());
        spare.pop_back();
        job->done = job->empty = false;
        job->source = nullptr;
        job->counted = 0;
        job->error = nullptr;
        return job;
    }

    void submit(std::unique_ptr<TileJob> job)
    {
        if (workers.empty()) {
            compress(*job);
            job->done = true;
        } else {
            std::lock_guard lock(mutex);
            queue.push_back(job.get());
            work_ready.notify_one();
        }
        pending.push_back(std::move(job));
    }

    // Every tile of the band [y0, y0 + rows), each job set up by fill (its
    // pixels, or what makes them), then the finished ones written.
    template <class Fill>
    void submit_band(int64_t y0, int64_t rows, const Fill& fill)
    {
        const int64_t tw = options.tile_width;
        const int64_t tiles = (width + tw - 1) / tw;
        // At most a few bands in flight.
        max_pending = size_t(std::max<int64_t>(64, 4 * tiles));
        for (int64_t t = 0; t < tiles; ++t) {
            std::unique_ptr<TileJob> job = new_job();
            job->x0 = t * tw;
            job->y0 = y0;
            job->cols = std::min(tw, width - job->x0);
            job->rows = rows;
            job->index = TIFFComputeTile(tif, uint32_t(job->x0), uint32_t(y0), 0, 0);
            fill(*job);
            submit(std::move(job));
        }
        drain(false);
    }

    // Writes finished tiles from the front; with `all`, or while more than
    // max_pending wait, the caller compresses queued tiles itself or waits.
    // On an error the workers are stopped first: none is still reading what a
    // job points to.
    void drain(bool all)
    {
        try {
            drain_or_throw(all);
        } catch (...) {
            stop_workers();
            throw;
        }
    }

    void drain_or_throw(bool all)
    {
        for (;;) {
            while (!pending.empty()) {
                TileJob& front = *pending.front();
                {
                    std::lock_guard lock(mutex);
                    if (!front.done)
                        break;
                }
                if (front.error)
                    std::rethrow_exception(front.error);
                if (front.empty)
                    fail("cannot compress a tile");
                const tmsize_t n = tmsize_t(front.compressed.size());
                errno = 0;
                const bool raw = options.compression == COMPRESSION_ADOBE_DEFLATE ||
                                 options.compression == COMPRESSION_NONE;
                if ((raw ? TIFFWriteRawTile(tif, front.index, front.compressed.data(), n)
                         : TIFFWriteEncodedTile(tif, front.index, front.compressed.data(), n)) < 0)
                    fail_write("cannot write a tile", errno);
                counted += front.counted;
                spare.push_back(std::move(pending.front()));
                pending.pop_front();
            }
            if (pending.empty() || (!all && pending.size() <= max_pending))
                return;
            std::unique_lock lock(mutex);
            if (!queue.empty())
                compress_next(lock);
            else
                job_done.wait(lock, [&] { return pending.front()->done; });
        }
    }

    void stop_workers()
    {
        {
            std::lock_guard lock(mutex);
            stopping = true;
            queue.clear();  // abandoned on error: nobody writes them
        }
        work_ready.notify_all();
        for (Task& t : workers)
            t.wait();
        workers.clear();
    }
};

TiffTextureWriter::TiffTextureWriter(const std::string& path, const std::string& shown_path,
                                     const TiffTextureOptions& options, bool big)
    : m(std::make_unique<Impl>())
{
    m->shown = shown_path;
    m->options = options;
    m->pixel_bytes = size_t(options.channels) * info(options.data_type).bytes;
    TIFFOpenOptions* open = TIFFOpenOptionsAlloc();
    TIFFOpenOptionsSetErrorHandlerExtR(open, record_tiff_error, &m->error);
    TIFFOpenOptionsSetWarningHandlerExtR(open, ignore_tiff_warning, nullptr);
    m->tif = TIFFOpenExt(path.c_str(), big ? "w8" : "w", open);
    TIFFOpenOptionsFree(open);
    if (!m->tif)
        m->fail("cannot create output");
    // threads - 1 workers beside the caller, which helps when it waits.
    const int threads = resolve_threads(options.threads);
    for (int k = 1; k < threads; ++k)
        m->workers.emplace_back([this] { m->worker(); });
}

TiffTextureWriter::~TiffTextureWriter()
{
    m->stop_workers();
    if (m->tif)
        TIFFClose(m->tif);
}

void TiffTextureWriter::begin_level(int64_t width, int64_t height)
{
    const TiffTextureOptions& o = m->options;
    m->width = width;
    m->height = height;
    TIFF* tif = m->tif;
    if (m->level == 0 && o.exif_srgb && !write_exif_srgb(tif))
        m->fail("cannot write the Exif colour space");
    set_tiff_layout(tif, width, height, o.data_type, o.channels, o.alpha_channel, o.alpha_associated, o.compression);
    TIFFSetField(tif, TIFFTAG_TILEWIDTH, uint32_t(o.tile_width));
    TIFFSetField(tif, TIFFTAG_TILELENGTH, uint32_t(o.tile_height));
    if (!o.description.empty())
        TIFFSetField(tif, TIFFTAG_IMAGEDESCRIPTION, o.description.c_str());
    if (!o.date_time.empty())
        TIFFSetField(tif, TIFFTAG_DATETIME, o.date_time.c_str());
    if (!o.software.empty())
        TIFFSetField(tif, TIFFTAG_SOFTWARE, o.software.c_str());
    TIFFSetField(tif, TIFFTAG_PIXAR_TEXTUREFORMAT, o.texture_format.c_str());
    TIFFSetField(tif, TIFFTAG_PIXAR_WRAPMODES, o.wrap_modes.c_str());
}

void TiffTextureWriter::write_band(const unsigned char* pixels, int64_t y0, int64_t rows)
{
    const size_t tile_bytes = size_t(m->options.tile_width * m->options.tile_height) * m->pixel_bytes;
    m->submit_band(y0, rows, [&](TileJob& job) {
        job.pixels.resize(tile_bytes);
        copy_padded_tile(pixels, m->width, rows, job.x0, m->options.tile_width, m->options.tile_height,
                         m->pixel_bytes, job.pixels.data());
    });
}

uint64_t TiffTextureWriter::write_tiles(const TileSource& source)
{
    m->counted = 0;
    for (int64_t y0 = 0; y0 < m->height; y0 += m->options.tile_height)
        m->submit_band(y0, std::min(m->options.tile_height, m->height - y0),
                       [&](TileJob& job) { job.source = &source; });
    m->drain(true);  // on an error, drain stops the workers: none reads `source` after
    return m->counted;
}

bool TiffTextureWriter::help() { return m->help(); }

void TiffTextureWriter::end_level()
{
    m->drain(true);
    if (!TIFFWriteDirectory(m->tif))
        m->fail("cannot finish a MIP level");
    ++m->level;
}

void TiffTextureWriter::set_description(const std::string& text)
{
    m->options.description = text;
    if (!text.empty())
        TIFFSetField(m->tif, TIFFTAG_IMAGEDESCRIPTION, text.c_str());
}

void TiffTextureWriter::close()
{
    m->stop_workers();
    TIFF* tif = m->tif;
    m->tif = nullptr;
    TIFFClose(tif);
    if (!m->error.empty())
        m->fail("cannot finish writing");
}

}  // namespace mip::detail
