// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/resample/resample.h"

#include "mip/core/error.h"
#include "mip/core/parallel.h"
#include "resample/part_schedule.h"
#include "resample/passes.h"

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

// The worker loop both resample_concurrent share: target(band, y0, n) is where
// output rows [y0, y0 + n) go (band: the worker's own buffer of sink_rows rows,
// allocated when own_band says the target uses it), finished(y0, view) is told
// when they are there.
template <class Target, class Finished>
void concurrent_parts(int64_t src_width, int64_t src_height, int channels, const RowSource& source,
                      ConstImageView direct, const AxisWeights& wx, const AxisWeights& wy, int threads,
                      const RowsDone& done, const HelpWork& help, bool own_band, const Target& target,
                      const Finished& finished)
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
    const int64_t slots = wy.is_identity() ? 1 : cache_slots(wy);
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
        RowCache cache = direct.data ? RowCache(direct) : RowCache(src_width, src_height, channels, slots);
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

// Output rows [y0, y0 + n) of dst, as concurrent_parts' target.
auto into(ImageView dst)
{
    return [dst](Image&, int64_t y0, int64_t n) {
        ImageView out = dst;
        out.data = dst.row(y0);
        out.height = n;
        return out;
    };
}

}  // namespace

void resample_concurrent(int64_t src_width, int64_t src_height, int channels, const RowSource& source,
                         const RowSink& sink, const AxisWeights& wx, const AxisWeights& wy, int threads)
{
    concurrent_parts(
        src_width, src_height, channels, source, {}, wx, wy, threads, {}, {}, true,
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
    concurrent_parts(src_width, src_height, channels, source, {}, wx, wy, threads, done, help, false,
                     into(dst), [](int64_t, ImageView) {});
}

void resample_concurrent(ConstImageView src, ImageView dst, const AxisWeights& wx, const AxisWeights& wy,
                         int threads, const RowsDone& done, const HelpWork& help)
{
    MIP_ASSERT(src.pixel_stride == src.channels && dst.channels == src.channels);
    MIP_ASSERT(dst.width == wx.out_size() && dst.height == wy.out_size());
    concurrent_parts(src.width, src.height, src.channels, {}, src, wx, wy, threads, done, help, false, into(dst),
                     [](int64_t, ImageView) {});
}

}  // namespace mip
