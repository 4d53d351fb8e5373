// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/resample/resample.h"

#include "mip/core/error.h"
#include "mip/core/parallel.h"

#include "resample/row_kernels.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <vector>

namespace mip {

namespace {

// Horizontal pass over rows [y0, y1) for a channel count known at compile time
// (C > 0) or at run time (C == 0).
template <int C>
void horizontal_rows(ConstImageView src, ImageView dst, const AxisWeights& wx, int64_t y0,
                     int64_t y1)
{
    const int channels = C > 0 ? C : src.channels;
    const int32_t* index = wx.indices();
    const float* weight = wx.weights();
    for (int64_t y = y0; y < y1; ++y) {
        const float* in = src.row(y);
        float* out = dst.row(y);
        for (int64_t x = 0; x < dst.width; ++x, out += channels) {
            const int64_t b = wx.begin(x), e = wx.end(x);
            float acc[C > 0 ? C : 1];
            if constexpr (C > 0) {
                for (int c = 0; c < C; ++c)
                    acc[c] = 0.0f;
                for (int64_t k = b; k < e; ++k) {
                    const float* p = in + int64_t(index[k]) * C;
                    const float w = weight[k];
                    for (int c = 0; c < C; ++c)
                        acc[c] += w * p[c];
                }
                for (int c = 0; c < C; ++c)
                    out[c] = acc[c];
            } else {
                for (int c = 0; c < channels; ++c) {
                    float sum = 0.0f;
                    for (int64_t k = b; k < e; ++k)
                        sum += weight[k] * in[int64_t(index[k]) * channels + c];
                    out[c] = sum;
                }
                (void)acc;
            }
        }
    }
}

// Three or four channels through detail::horizontal_row3/4 (row_kernels.h):
// bit-identical to horizontal_rows<C>.
template <int C>
void horizontal_rows_v4(ConstImageView src, ImageView dst, const AxisWeights& wx, int64_t y0, int64_t y1)
{
    static_assert(C == 3 || C == 4);
    for (int64_t y = y0; y < y1; ++y)
        (C == 3 ? detail::horizontal_row3 : detail::horizontal_row4)(
            src.row(y), src.width, dst.row(y), dst.width, wx.offsets(), wx.indices(), wx.weights(), wx.run_starts());
}

using HorizontalFn = void (*)(ConstImageView, ImageView, const AxisWeights&, int64_t, int64_t);

// Chosen once per call, never per pixel.
HorizontalFn pick_horizontal(int channels)
{
    switch (channels) {
    case 1: return horizontal_rows<1>;
    case 2: return horizontal_rows<2>;
    case 3: return horizontal_rows_v4<3>;
    case 4: return horizontal_rows_v4<4>;
    default: return horizontal_rows<0>;
    }
}

// Vertical pass over output rows [y0, y1): each output row is a weighted sum of
// whole input rows (detail::weighted_rows). Output row y (plan row
// plan_y0 + (y - y0)) goes to out_row(y); input row j is row_of(j). Both the
// in-memory pass and the concurrent one use this, so their arithmetic is the
// same by construction.
// Column chunks outside, rows inside: the input rows a block of output rows
// shares are read from L2 by each of them rather than from memory. Each value
// still sums its taps in order, so the result depends on neither the chunking
// nor the rows in the block.
template <class RowOf, class OutRow>
void vertical_block(RowOf row_of, OutRow out_row, int64_t n, const AxisWeights& wy, int64_t plan_y0, int64_t y0,
                    int64_t y1, int64_t chunk = 1024)
{
    const int32_t* index = wy.indices();
    const float* weight = wy.weights();
    // Each output row's tap rows, offset to the chunk.
    constexpr int64_t on_stack = 32;
    const float* few[on_stack];
    std::vector<const float*> many;
    for (int64_t i0 = 0; i0 < n; i0 += chunk) {
        const int64_t i1 = std::min(n, i0 + chunk);
        for (int64_t y = y0; y < y1; ++y) {
            float* out = out_row(y);
            const int64_t b = wy.begin(plan_y0 + (y - y0)), e = wy.end(plan_y0 + (y - y0));
            if (b == e) {
                std::fill(out + i0, out + i1, 0.0f);
                continue;
            }
            if (e - b > on_stack && int64_t(many.size()) < e - b)
                many.resize(size_t(e - b));
            const float** rows = e - b > on_stack ? many.data() : few;
            for (int64_t k = b; k < e; ++k)
                rows[k - b] = row_of(index[k]) + i0;
            detail::weighted_rows(out + i0, rows, weight + b, e - b, i1 - i0);
        }
    }
}

void vertical_rows(ConstImageView src, ImageView dst, const AxisWeights& wy, int64_t y0, int64_t y1)
{
    vertical_block([&](int32_t j) { return src.row(j); }, [&](int64_t y) { return dst.row(y); },
                   dst.width * dst.channels, wy, y0, y0, y1);
}

}  // namespace

void resample(ConstImageView src, ImageView dst, const AxisWeights& wx, const AxisWeights& wy,
              int threads, PassOrder order)
{
    MIP_ASSERT(src.channels == dst.channels && src.channels > 0);
    MIP_ASSERT(src.pixel_stride == src.channels && dst.pixel_stride == dst.channels);
    MIP_ASSERT(src.width == wx.in_size() && src.height == wy.in_size());
    MIP_ASSERT(dst.width == wx.out_size() && dst.height == wy.out_size());

    if (wx.is_identity() && wy.is_identity()) {
        for (int64_t y = 0; y < src.height; ++y)
            std::memcpy(dst.row(y), src.row(y), size_t(src.width * src.channels) * sizeof(float));
        return;
    }
    if (wy.is_identity()) {
        parallel_for(dst.height, threads, [&](int64_t y0, int64_t y1) {
            pick_horizontal(src.channels)(src, dst, wx, y0, y1);
        });
        return;
    }
    if (wx.is_identity()) {
        parallel_for(dst.height, threads,
                     [&](int64_t y0, int64_t y1) { vertical_rows(src, dst, wy, y0, y1); });
        return;
    }
    // Both axes change. The vertical pass sums whole rows (contiguous, vectorised)
    // and costs about a quarter of the horizontal pass per tap, so the order that
    // puts the larger amount of work in the vertical pass wins. The choice
    // depends on the sizes and plans only, never on the thread count.
    const double taps_x = double(wx.end(wx.out_size() - 1)) / double(wx.out_size());
    const double taps_y = double(wy.end(wy.out_size() - 1)) / double(wy.out_size());
    const double vertical_cost = 0.25;
    const double h_first = double(src.height) * double(dst.width) * taps_x +
                           vertical_cost * double(dst.height) * double(dst.width) * taps_y;
    const double v_first = vertical_cost * double(dst.height) * double(src.width) * taps_y +
                           double(dst.height) * double(dst.width) * taps_x;
    const HorizontalFn horizontal = pick_horizontal(src.channels);
    if (order == PassOrder::Cheapest && h_first <= v_first) {
        Image scratch = Image::uninitialized(dst.width, src.height, src.channels);
        const ImageView tmp = scratch.view();
        parallel_for(tmp.height, threads, [&](int64_t y0, int64_t y1) { horizontal(src, tmp, wx, y0, y1); });
        parallel_for(dst.height, threads, [&](int64_t y0, int64_t y1) { vertical_rows(tmp, dst, wy, y0, y1); });
    } else {
        // A few output rows at a time through both passes, the vertical rows in
        // a small buffer of each thread's: no src.width x dst.height scratch to
        // fault in, and the source rows neighbouring outputs share stay in L2.
        constexpr int64_t block = 4;
        parallel_for(dst.height, threads, [&](int64_t y0, int64_t y1) {
            Image rows = Image::uninitialized(src.width, std::min(block, y1 - y0), src.channels);
            for (int64_t b0 = y0; b0 < y1; b0 += block) {
                const int64_t b1 = std::min(y1, b0 + block);
                ImageView tmp = rows.view();
                tmp.height = b1 - b0;
                vertical_block([&](int32_t j) { return src.row(j); }, [&](int64_t y) { return tmp.row(y - b0); },
                               src.width * src.channels, wy, b0, b0, b1);
                ImageView out = dst;
                out.data = dst.row(b0);
                out.height = b1 - b0;
                horizontal(tmp, out, wx, 0, b1 - b0);
            }
        });
    }
}

namespace {

// For RowsDone: the last output row that reads each source row.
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

}  // namespace

namespace {

// One worker's input rows for resample_concurrent: a few decoded source rows,
// kept while the output rows moving down still read them.
class RowCache {
public:
    RowCache(int64_t src_width, int64_t src_height, int channels, int64_t slots)
        : m_rows(Image::uninitialized(src_width, slots, channels)), m_held(size_t(slots), -1),
          m_stamp(size_t(slots), -1), m_slot_of(size_t(src_height), -1)
    {
    }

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

    // Source row j for output row y, decoded on first use into the slot no row
    // of y needs that was used longest ago.
    const float* get(int32_t j, int64_t y, const RowSource& source)
    {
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
            source(j, row);
            m_held[size_t(s)] = j;
            m_slot_of[size_t(j)] = s;
        }
        m_stamp[size_t(s)] = y;
        return m_rows.row(s);
    }

private:
    Image m_rows;
    std::vector<int32_t> m_held;   // the source row in each slot, -1: none
    std::vector<int64_t> m_stamp;  // the last output row that read each slot
    std::vector<int32_t> m_slot_of;
};

// The order resample_concurrent's parts are handed to done() in. Parts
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

// The worker loop both resample_concurrent share: target(band, y0, n) is where
// output rows [y0, y0 + n) go (band: the worker's own buffer of sink_rows rows,
// allocated when own_band says the target uses it), finished(y0, view) is told
// when they are there.
template <class Target, class Finished>
void concurrent_parts(int64_t src_width, int64_t src_height, int channels, const RowSource& source,
                      const AxisWeights& wx, const AxisWeights& wy, int threads, const RowsDone& done,
                      const HelpWork& help, bool own_band, const Target& target, const Finished& finished)
{
    MIP_ASSERT(src_width == wx.in_size() && src_height == wy.in_size());
    const int64_t out_w = wx.out_size(), out_h = wy.out_size();
    const int workers = int(std::min<int64_t>(resolve_threads(threads), out_h));
    // More parts than workers, taken in turn, so a core slowed by something
    // else does not hold the others up; each part re-reads the few source rows
    // its first output rows share with the part above.
    const int64_t part_rows = std::max<int64_t>(16, (out_h + 8 * workers - 1) / (8 * workers));
    const int64_t parts = (out_h + part_rows - 1) / part_rows;
    constexpr int64_t sink_rows = 8;
    // Output rows go through the vertical pass in pairs, which share most of
    // their source rows: enough slots for the distinct rows any two neighbours
    // read, plus one.
    int64_t slots = 1;
    std::vector<int32_t> taps;
    for (int64_t y = 0; y < out_h; ++y) {
        taps.assign(wy.indices() + wy.begin(y), wy.indices() + wy.end(std::min(out_h - 1, y + 1)));
        std::sort(taps.begin(), taps.end());
        slots = std::max<int64_t>(slots, int64_t(std::unique(taps.begin(), taps.end()) - taps.begin()) + 1);
    }
    const HorizontalFn horizontal = pick_horizontal(channels);
    const int64_t n = src_width * channels;
    std::atomic<int64_t> next{0};
    // done() hears of the source rows every output row of the parts told of has
    // finished with.
    const SourceRelease release(wy, done ? src_height : 0);
    std::function<void(int64_t, int64_t)> tell;
    if (done)
        tell = [&](int64_t from, int64_t to) {
            release.release(from * part_rows, std::min(out_h, to * part_rows), done);
        };
    // Parts up to `workers` past what done() has been told of, so the rows held
    // for done() stay a few parts' worth (the trade is in bench/README.md).
    PartProgress progress(parts, std::move(tell), help, int64_t(workers));
    // One part of the output, through the worker's own cache and buffers.
    const auto run_part = [&](int64_t part, RowCache& cache, Image& vertical, Image& band) {
        cache.clear();
        const int64_t p1 = std::min(out_h, (part + 1) * part_rows);
        for (int64_t y0 = part * part_rows; y0 < p1; y0 += sink_rows) {
            const int64_t rows = std::min(sink_rows, p1 - y0);
            const ImageView out = target(band, y0, rows);
            ImageView tmp = vertical.view();
            tmp.height = rows;
            if (wx.is_identity())
                tmp = out;
            for (int64_t r = 0; r < rows;) {
                const int64_t y = y0 + r;
                if (wy.is_identity()) {
                    std::memcpy(tmp.row(r), cache.get(int32_t(y), y, source), size_t(n) * sizeof(float));
                    ++r;
                    continue;
                }
                // The rows of this pair first, so none of them is evicted
                // while it is summed; then both outputs a column chunk at a
                // time, the shared rows' chunks read from L1 the second time.
                const int64_t pair = std::min<int64_t>(2, rows - r);
                for (int64_t k = wy.begin(y); k < wy.end(y + pair - 1); ++k)
                    cache.get(wy.indices()[k], y, source);
                vertical_block([&](int32_t j) { return cache.get(j, y, source); },
                               [&](int64_t yy) { return tmp.row(r + (yy - y)); }, n, wy, y, y, y + pair, 512);
                r += pair;
            }
            if (!wx.is_identity())
                horizontal(tmp, out, wx, 0, rows);
            finished(y0, out);
        }
    };
    parallel_for(workers, workers, [&](int64_t, int64_t) {
        RowCache cache(src_width, src_height, channels, wy.is_identity() ? 1 : slots);
        Image vertical = Image::uninitialized(src_width, sink_rows, channels);
        Image band = own_band ? Image::uninitialized(out_w, sink_rows, channels) : Image();
        try {
            for (int64_t part; (part = next.fetch_add(1)) < parts && progress.wait_turn(part);) {
                run_part(part, cache, vertical, band);
                progress.finish(part);
            }
            // No part left: the caller's work until there is none, rather
            // than sleeping with work waiting.
            while (help && help()) {
            }
        } catch (...) {
            progress.fail();
            throw;
        }
    });
}

}  // namespace

void resample_concurrent(int64_t src_width, int64_t src_height, int channels, const RowSource& source,
                         const RowSink& sink, const AxisWeights& wx, const AxisWeights& wy, int threads)
{
    concurrent_parts(
        src_width, src_height, channels, source, wx, wy, threads, {}, {}, true,
        [](Image& band, int64_t, int64_t n) {
            ImageView out = band.view();
            out.height = n;
            return out;
        },
        sink);
}

void resample_concurrent(int64_t src_width, int64_t src_height, int channels, const RowSource& source,
                         ImageView dst, const AxisWeights& wx, const AxisWeights& wy, int threads,
                         const RowsDone& done, const HelpWork& help)
{
    MIP_ASSERT(dst.width == wx.out_size() && dst.height == wy.out_size() && dst.channels == channels);
    concurrent_parts(
        src_width, src_height, channels, source, wx, wy, threads, done, help, false,
        [&](Image&, int64_t y0, int64_t n) {
            ImageView out = dst;
            out.data = dst.row(y0);
            out.height = n;
            return out;
        },
        [](int64_t, ImageView) {});
}

AxisWeights axis_plan(int64_t in_size, int64_t out_size, WrapMode wrap, const ResampleOptions& options)
{
    switch (options.method) {
    case ResampleMethod::Filter: return AxisWeights(in_size, out_size, options.filter, wrap);
    case ResampleMethod::Point:
        return AxisWeights(in_size, out_size, wrap,
                           [&](int64_t i) { return point_taps(in_size, out_size, i); });
    case ResampleMethod::Supersample:
        if (options.samples < 1)
            throw UsageError("supersampling needs at least one sample per axis");
        return AxisWeights(in_size, out_size, wrap, [&](int64_t i) {
            return supersample_taps(in_size, out_size, i, options.samples);
        });
    }
    MIP_UNREACHABLE("unhandled ResampleMethod");
}

Image resample(ConstImageView src, int64_t out_width, int64_t out_height,
               const ResampleOptions& options)
{
    const AxisWeights wx = axis_plan(src.width, out_width, options.wrap_x, options);
    const AxisWeights wy = axis_plan(src.height, out_height, options.wrap_y, options);
    Image out = Image::uninitialized(out_width, out_height, src.channels);
    resample(src, out.view(), wx, wy, options.threads);
    return out;
}

}  // namespace mip
