// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "internal/tiff_writer.h"

#include "internal/tiff_tags.h"
#include "internal/tile_copy.h"

#include "mip/buffer.h"
#include "mip/error.h"
#include "mip/parallel.h"

#include <libdeflate.h>
#include <tiffio.h>

#include <algorithm>
#include <condition_variable>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <deque>
#include <mutex>
#include <thread>

namespace mip::detail {

namespace {

// libdeflate level 4: on the 4096^2 photo of bench/, the size of maketx's zlib
// level 6 tiles (7.43 MB against 7.41 MB) in 20 % less time than libdeflate
// level 6 (7.10 MB); levels 1-3 were no faster end to end (the job is no longer
// bound by compression there) and up to 15 % larger.
constexpr int deflate_level = 4;

// TIFF's horizontal predictor: each sample minus the same channel of the pixel
// before it in the row, modulo the sample size. Into a separate buffer, so the
// loop vectorises (in place it would have to run backwards, one sample at a time).
template <class T>
void horizontal_difference(const T* __restrict tile, T* __restrict out, int64_t width, int64_t rows, int channels)
{
    for (int64_t y = 0; y < rows; ++y) {
        const T* row = tile + y * width * channels;
        T* o = out + y * width * channels;
        for (int64_t i = 0; i < channels; ++i)
            o[i] = row[i];
        for (int64_t i = channels; i < width * channels; ++i)
            o[i] = T(row[i] - row[i - channels]);
    }
}

}  // namespace

// One tile to compress: the padded pixels in, the deflate stream out.
struct TileJob {
    ByteBuffer pixels;  // every byte written by copy_padded_tile: not zero-filled first
    ByteBuffer compressed;
    uint32_t index = 0;  // TIFF tile number
    bool done = false;   // guarded by Impl::mutex
    bool failed = false;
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
    std::vector<std::thread> workers;
    std::vector<libdeflate_compressor*> compressors;  // [0] the caller's, then one per worker
    std::mutex mutex;
    std::condition_variable work_ready, job_done;
    std::deque<TileJob*> queue;                      // not yet taken by anyone
    std::deque<std::unique_ptr<TileJob>> pending;    // submitted, not yet written (caller only)
    bool stopping = false;
    size_t max_pending = 256;

    [[noreturn]] void fail(const std::string& what) const
    {
        throw Error(shown + ": " + what + (error.empty() ? "" : ": " + error));
    }

    void compress(TileJob& job, libdeflate_compressor* compressor) const
    {
        const TiffTextureOptions& o = options;
        try {
            // Uncompressed, or compressed by libtiff when written (LZW, PackBits).
            if (o.compression != COMPRESSION_ADOBE_DEFLATE) {
                job.compressed = std::move(job.pixels);
                return;
            }
            // The predicted tile, in a buffer each compressing thread keeps.
            thread_local ByteBuffer predicted;
            const unsigned char* in = job.pixels.data();
            if (o.data_type == PixelType::UInt8 || o.data_type == PixelType::UInt16) {
                predicted.resize(job.pixels.size());
                if (o.data_type == PixelType::UInt8)
                    horizontal_difference(job.pixels.data(), predicted.data(), o.tile_width, o.tile_height,
                                          o.channels);
                else
                    horizontal_difference(reinterpret_cast<const uint16_t*>(job.pixels.data()),
                                          reinterpret_cast<uint16_t*>(predicted.data()), o.tile_width, o.tile_height,
                                          o.channels);
                in = predicted.data();
            }
            job.compressed.resize(libdeflate_zlib_compress_bound(nullptr, job.pixels.size()));
            const size_t n = libdeflate_zlib_compress(compressor, in, job.pixels.size(), job.compressed.data(),
                                                      job.compressed.size());
            job.failed = n == 0;
            job.compressed.resize(n);
            job.pixels = {};
        } catch (...) {
            job.failed = true;
        }
    }

    void worker(libdeflate_compressor* compressor)
    {
        std::unique_lock lock(mutex);
        for (;;) {
            work_ready.wait(lock, [&] { return stopping || !queue.empty(); });
            if (queue.empty())
                return;  // stopping, nothing left
            TileJob* job = queue.front();
            queue.pop_front();
            lock.unlock();
            compress(*job, compressor);
            lock.lock();
            job->done = true;
            job_done.notify_all();
        }
    }

    void submit(std::unique_ptr<TileJob> job)
    {
        if (workers.empty()) {
            compress(*job, compressors[0]);
            job->done = true;
        } else {
            std::lock_guard lock(mutex);
            queue.push_back(job.get());
            work_ready.notify_one();
        }
        pending.push_back(std::move(job));
    }

    // Writes finished tiles from the front; with `all`, or while more than
    // max_pending wait, the caller compresses queued tiles itself or waits.
    void drain(bool all)
    {
        for (;;) {
            while (!pending.empty()) {
                TileJob& front = *pending.front();
                {
                    std::lock_guard lock(mutex);
                    if (!front.done)
                        break;
                }
                if (front.failed)
                    fail("cannot compress a tile");
                const tmsize_t n = tmsize_t(front.compressed.size());
                const bool raw = options.compression == COMPRESSION_ADOBE_DEFLATE ||
                                 options.compression == COMPRESSION_NONE;
                if ((raw ? TIFFWriteRawTile(tif, front.index, front.compressed.data(), n)
                         : TIFFWriteEncodedTile(tif, front.index, front.compressed.data(), n)) < 0)
                    fail("cannot write a tile");
                pending.pop_front();
            }
            if (pending.empty() || (!all && pending.size() <= max_pending))
                return;
            std::unique_lock lock(mutex);
            if (!queue.empty()) {
                TileJob* job = queue.front();
                queue.pop_front();
                lock.unlock();
                compress(*job, compressors[0]);
                lock.lock();
                job->done = true;
            } else {
                job_done.wait(lock, [&] { return pending.front()->done; });
            }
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
        for (std::thread& t : workers)
            t.join();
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
    m->compressors.push_back(libdeflate_alloc_compressor(deflate_level));
    for (int k = 1; k < threads; ++k) {
        libdeflate_compressor* c = libdeflate_alloc_compressor(deflate_level);
        m->compressors.push_back(c);
        m->workers.emplace_back([this, c] { m->worker(c); });
    }
}

TiffTextureWriter::~TiffTextureWriter()
{
    m->stop_workers();
    for (libdeflate_compressor* c : m->compressors)
        libdeflate_free_compressor(c);
    if (m->tif)
        TIFFClose(m->tif);
}

void TiffTextureWriter::begin_level(int64_t width, int64_t height)
{
    const TiffTextureOptions& o = m->options;
    m->width = width;
    m->height = height;
    TIFF* tif = m->tif;
    set_tiff_layout(tif, width, height, o.data_type, o.channels, o.alpha_channel, o.alpha_associated, o.compression);
    TIFFSetField(tif, TIFFTAG_TILEWIDTH, uint32_t(o.tile_width));
    TIFFSetField(tif, TIFFTAG_TILELENGTH, uint32_t(o.tile_height));
    if (!o.description.empty())
        TIFFSetField(tif, TIFFTAG_IMAGEDESCRIPTION, o.description.c_str());
    if (!o.date_time.empty())
        TIFFSetField(tif, TIFFTAG_DATETIME, o.date_time.c_str());
    TIFFSetField(tif, TIFFTAG_PIXAR_TEXTUREFORMAT, o.texture_format.c_str());
    TIFFSetField(tif, TIFFTAG_PIXAR_WRAPMODES, o.wrap_modes.c_str());
}

void TiffTextureWriter::write_band(const unsigned char* pixels, int64_t y0, int64_t rows)
{
    const TiffTextureOptions& o = m->options;
    const int64_t tw = o.tile_width, th = o.tile_height;
    const int64_t tiles = (m->width + tw - 1) / tw;
    const size_t tile_bytes = size_t(tw * th) * m->pixel_bytes;
    // At most a few bands of level 0 in flight.
    m->max_pending = size_t(std::max<int64_t>(64, 4 * tiles));
    for (int64_t t = 0; t < tiles; ++t) {
        auto job = std::make_unique<TileJob>();
        job->pixels.resize(tile_bytes);
        copy_padded_tile(pixels, m->width, rows, t * tw, tw, th, m->pixel_bytes, job->pixels.data());
        job->index = TIFFComputeTile(m->tif, uint32_t(t * tw), uint32_t(y0), 0, 0);
        m->submit(std::move(job));
    }
    m->drain(false);
}

void TiffTextureWriter::end_level()
{
    m->drain(true);
    if (!TIFFWriteDirectory(m->tif))
        m->fail("cannot finish a MIP level");
    if (m->level++ == 0 && m->options.exif_srgb && !link_exif_srgb(m->tif))
        m->fail("cannot write the Exif colour space");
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
