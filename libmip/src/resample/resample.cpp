// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/resample/resample.h"

#include "mip/core/error.h"
#include "mip/core/names.h"
#include "mip/core/parallel.h"
#include "resample/part_schedule.h"
#include "resample/passes.h"
#include "resample/resample_run.h"

#include <algorithm>
#include <atomic>
#include <cstring>
#include <vector>

namespace mip {

using namespace detail;

namespace {

// Output rows go through the vertical pass in pairs, which share most of
// their source rows: a worker's cache has slots for the distinct rows any two
// neighbours read, plus one.
int64_t cache_slots(const AxisWeights& wy)
{
    const int64_t out_h = wy.out_size();
    int64_t slots = 1;
    std::vector<int32_t> taps;
    for (int64_t y = 0; y < out_h; ++y) {
        taps.assign(wy.indices() + wy.begin(y), wy.indices() + wy.end(std::min(out_h - 1, y + 1)));
        std::sort(taps.begin(), taps.end());
        slots = std::max<int64_t>(slots, int64_t(std::unique(taps.begin(), taps.end()) - taps.begin()) + 1);
    }
    return slots;
}

// One resample: the output rows in parts the workers take in turn, each part
// through the worker's own cache of source rows and buffers.
class Resampler {
public:
    Resampler(const ResampleSource& source, const ResampleSink& sink, const AxisWeights& wx,
              const AxisWeights& wy, const ResampleRun& run)
        : m_source(source), m_sink(sink), m_wx(wx), m_wy(wy), m_run(run), m_horizontal(pick_horizontal(source.channels))
    {
        const int64_t out_h = wy.out_size();
        m_workers = int(std::min<int64_t>(resolve_threads(run.threads), out_h));
        // More parts than workers, taken in turn, so a core slowed by something
        // else does not hold the others up; each part re-reads the few source
        // rows its first output rows share with the part above. A part reads
        // at most about 32 MiB of source rows at float: what a streaming
        // caller holds until done() hears of it is a few parts (a 16384-wide
        // RGBA level 0 went in parts of 1024 rows, 256 MiB, otherwise).
        const int64_t row_bytes = std::max<int64_t>(1, source.width * source.channels * int64_t(sizeof(float)));
        const int64_t rows_in_budget = std::max<int64_t>(1, (int64_t(32) << 20) / row_bytes);
        const int64_t budget_rows = rows_in_budget * out_h / std::max<int64_t>(1, wy.in_size());
        m_part_rows = std::max<int64_t>(16, std::min((out_h + 8 * m_workers - 1) / (8 * m_workers), budget_rows));
        m_parts = (out_h + m_part_rows - 1) / m_part_rows;
        m_workers = int(std::min<int64_t>(m_workers, m_parts));
        if (!source.view.data)
            m_slots = wy.is_identity() ? 1 : cache_slots(wy);
    }

    void run()
    {
        const SourceRelease release(m_wy, m_run.done ? m_source.height : 0);
        std::function<void(int64_t, int64_t)> tell;
        if (m_run.done)
            tell = [&](int64_t from, int64_t to) {
                release.release(from * m_part_rows, std::min(m_wy.out_size(), to * m_part_rows), m_run.done);
            };
        // Parts up to `workers` past what done() has been told of, so the rows
        // held for done() stay a few parts' worth (the trade is in bench/README.md).
        PartProgress progress(m_parts, std::move(tell), m_run.help, int64_t(m_workers));
        std::atomic<int64_t> next{0};
        parallel_for(m_workers, m_workers, [&](int64_t, int64_t) {
            Worker worker = make_worker();
            try {
                for (int64_t part; (part = next.fetch_add(1)) < m_parts && progress.wait_turn(part);) {
                    run_part(part, worker);
                    progress.finish(part);
                }
                // No part left: the caller's work until there is none, rather
                // than sleeping with work waiting.
                while (m_run.help && m_run.help()) {
                }
            } catch (...) {
                progress.fail();
                throw;
            }
        });
    }

private:
    static constexpr int64_t sink_rows = 8;

    struct Worker {
        RowCache cache;
        Image vertical;  // the vertical pass's rows
        Image band;      // output rows for a RowSink
    };

    Worker make_worker() const
    {
        const int64_t src_w = m_source.width;
        const int c = m_source.channels;
        return {m_source.view.data ? RowCache(m_source.view) : RowCache(src_w, m_source.height, c, m_slots),
                Image::uninitialized(src_w, sink_rows, c),
                m_sink.view.data ? Image() : Image::uninitialized(m_wx.out_size(), sink_rows, c)};
    }

    // Where output rows [y0, y0 + n) go.
    ImageView target(Worker& w, int64_t y0, int64_t n) const
    {
        ImageView out = m_sink.view.data ? m_sink.view : w.band.view();
        if (m_sink.view.data)
            out.data = m_sink.view.row(y0);
        out.height = n;
        return out;
    }

    void run_part(int64_t part, Worker& w) const
    {
        const auto get = [&](int32_t j, int64_t y) { return w.cache.get(j, y, m_source.rows); };
        w.cache.clear();
        const int64_t p1 = std::min(m_wy.out_size(), (part + 1) * m_part_rows);
        const int64_t n = m_source.width * m_source.channels;
        for (int64_t y0 = part * m_part_rows; y0 < p1; y0 += sink_rows) {
            const int64_t rows = std::min(sink_rows, p1 - y0);
            const ImageView out = target(w, y0, rows);
            ImageView tmp = out;
            if (!m_wx.is_identity()) {
                tmp = w.vertical.view();
                tmp.height = rows;
            }
            for (int64_t r = 0; r < rows;) {
                const int64_t y = y0 + r;
                if (m_wy.is_identity()) {
                    std::memcpy(tmp.row(r), get(int32_t(y), y), size_t(n) * sizeof(float));
                    ++r;
                    continue;
                }
                // The rows of this pair first, so none of them is evicted
                // while it is summed; then both outputs a column chunk at a
                // time, the shared rows' chunks read from L1 the second time.
                const int64_t pair = std::min<int64_t>(2, rows - r);
                for (int64_t k = m_wy.begin(y); k < m_wy.end(y + pair - 1); ++k)
                    get(m_wy.indices()[k], y);
                vertical_block([&](int32_t j) { return get(j, y); },
                               [&](int64_t yy) { return tmp.row(r + (yy - y)); }, n, m_wy, y, y, y + pair, 512);
                r += pair;
            }
            if (!m_wx.is_identity())
                m_horizontal(tmp, out, m_wx, 0, rows);
            if (m_sink.rows)
                m_sink.rows(y0, out);
        }
    }

    const ResampleSource& m_source;
    const ResampleSink& m_sink;
    const AxisWeights& m_wx;
    const AxisWeights& m_wy;
    const ResampleRun& m_run;
    const HorizontalFn m_horizontal;
    int m_workers = 1;
    int64_t m_part_rows = 16, m_parts = 0;
    int64_t m_slots = 1;  // each worker's cache, for a RowSource
};

}  // namespace

void detail::resample(const ResampleSource& source, const ResampleSink& sink, const AxisWeights& wx,
                      const AxisWeights& wy, const ResampleRun& run)
{
    MIP_ASSERT(source.channels > 0 && (source.view.data || source.rows));
    MIP_ASSERT(!source.view.data || source.view.pixel_stride == source.channels);
    MIP_ASSERT(source.width == wx.in_size() && source.height == wy.in_size());
    MIP_ASSERT(sink.view.data || sink.rows);
    MIP_ASSERT(!sink.view.data || (sink.view.channels == source.channels &&
                                   sink.view.pixel_stride == sink.view.channels &&
                                   sink.view.width == wx.out_size() && sink.view.height == wy.out_size()));
    Resampler(source, sink, wx, wy, run).run();
}

void resample(const ResampleSource& source, const ResampleSink& sink, const AxisWeights& wx,
              const AxisWeights& wy, int threads)
{
    detail::resample(source, sink, wx, wy, detail::ResampleRun{threads});
}

bool set_resample_method(ResampleOptions& options, std::string_view name, int supersample)
{
    const std::optional<FilterKind> filter = parse_filter(name);
    if (!filter && !same_name(name, "point"))
        return false;
    if (supersample > 0) {
        options.method = ResampleMethod::Supersample;
        options.samples = supersample;
    } else if (!filter) {
        options.method = ResampleMethod::Point;
    } else {
        options.method = ResampleMethod::Filter;
        options.filter = *filter;
    }
    return true;
}

std::string resample_method_names() { return filter_names() + ", point"; }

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
