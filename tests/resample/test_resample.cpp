// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/resample/resample.h"
#include "resample/resample_run.h"

#include "mip/core/error.h"

#include "resample/row_kernels.h"

#include "reference.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

using namespace mip;

namespace {

const std::vector<std::pair<int64_t, int64_t>> size_pairs = {
    {1, 1}, {2, 1}, {3, 1}, {5, 2}, {7, 3}, {8, 4}, {17, 8}, {4, 9}, {3, 7}, {1, 4}, {64, 32},
};

}  // namespace

TEST(Resample, ConstantStaysConstant)
{
    for (const FilterInfo& f : filter_table)
        for (WrapMode w : {WrapMode::Clamp, WrapMode::Periodic, WrapMode::Mirror})
            for (auto [n, m] : size_pairs) {
                Image in(n, 5, 3);
                for (size_t i = 0; i < in.size(); ++i)
                    in.data()[i] = (i % 3 == 0) ? 0.25f : (i % 3 == 1 ? 1.0f : 7.5f);
                const Image out = resample(in.view(), m, 2, {f.kind, w, w, 1});
                for (int64_t y = 0; y < out.height(); ++y)
                    for (int64_t x = 0; x < out.width(); ++x) {
                        EXPECT_NEAR(out.at(x, y, 0), 0.25f, 2e-6) << f.name << " " << n << "->" << m;
                        EXPECT_NEAR(out.at(x, y, 1), 1.0f, 4e-6) << f.name;
                        EXPECT_NEAR(out.at(x, y, 2), 7.5f, 3e-5) << f.name;
                    }
            }
}

TEST(Resample, PeriodicTwoToOnePreservesTheMean)
{
    // At an exact 2:1 step with periodic wrap every input pixel receives the same
    // total weight, for every normalised kernel: the mean survives exactly.
    for (const FilterInfo& f : filter_table) {
        const Image in = testutil::random_image(16, 12, 1, 7);
        const Image out = resample(in.view(), 8, 6, {f.kind, WrapMode::Periodic, WrapMode::Periodic, 2});
        double a = 0, b = 0;
        for (size_t i = 0; i < in.size(); ++i)
            a += in.data()[i];
        for (size_t i = 0; i < out.size(); ++i)
            b += out.data()[i];
        EXPECT_NEAR(a / double(in.size()), b / double(out.size()), 2e-6) << f.name;
    }
}

TEST(Resample, BoxPreservesTheMeanAtEvenSizesForEveryWrap)
{
    for (const WrapInfo& w : wrap_table) {
        const Image in = testutil::random_image(32, 18, 2, 11);
        const Image out = resample(in.view(), 16, 9, {FilterKind::Box, w.mode, w.mode, 2});
        for (int c = 0; c < 2; ++c) {
            double a = 0, b = 0;
            for (int64_t y = 0; y < in.height(); ++y)
                for (int64_t x = 0; x < in.width(); ++x)
                    a += in.at(x, y, c);
            for (int64_t y = 0; y < out.height(); ++y)
                for (int64_t x = 0; x < out.width(); ++x)
                    b += out.at(x, y, c);
            EXPECT_NEAR(a / 576.0, b / 144.0, 1e-6) << w.name;
        }
    }
}

TEST(Resample, MatchesTheDoubleReferenceEveryFilterAndWrap)
{
    for (const FilterInfo& f : filter_table)
        for (const WrapInfo& w : wrap_table)
            for (auto [n, m] : size_pairs) {
                // When an axis keeps its size the reference leaves it alone while
                // resample() filters it at scale 1; the pyramid tests cover that rule.
                const int64_t mh = m + 1;
                if (m == n || mh == n + 2)
                    continue;
                const Image in = testutil::random_image(n, n + 2, 4, uint32_t(n * 31 + m), -0.5f, 4.0f);
                const Image out = resample(in.view(), m, mh, {f.kind, w.mode, w.mode, 2});
                const ref::Image expect = ref::resample(testutil::to_ref(in), m, mh, std::string(f.name),
                                                        std::string(w.name), std::string(w.name));
                for (size_t i = 0; i < out.size(); ++i)
                    ASSERT_NEAR(out.data()[i], expect.px[i], 1e-5 * std::max(1.0, std::abs(expect.px[i])))
                        << f.name << " " << w.name << " " << n << "->" << m << " at " << i;
            }
}

TEST(Resample, BitIdenticalForAnyThreadCount)
{
    const Image in = testutil::random_image(301, 199, 3, 5);
    for (FilterKind f : {FilterKind::Box, FilterKind::Lanczos3, FilterKind::Gaussian}) {
        const Image one = resample(in.view(), 97, 61, {f, WrapMode::Mirror, WrapMode::Clamp, 1});
        for (int threads : {2, 3, 7, 16}) {
            const Image many = resample(in.view(), 97, 61, {f, WrapMode::Mirror, WrapMode::Clamp, threads});
            EXPECT_EQ(std::memcmp(one.data(), many.data(), one.size() * sizeof(float)), 0) << threads;
        }
    }
}

TEST(Resample, OneWideAndExtremeRatios)
{
    // 1xN and 65536:1 work and stay finite.
    const Image column = testutil::random_image(1, 9, 1, 3);
    const Image up = resample(column.view(), 1, 40, {FilterKind::Lanczos3, WrapMode::Clamp, WrapMode::Clamp, 2});
    for (size_t i = 0; i < up.size(); ++i)
        EXPECT_TRUE(std::isfinite(up.data()[i]));
    Image row(65536, 1, 1);
    double sum = 0;
    for (int64_t x = 0; x < 65536; ++x) {
        row.at(x, 0, 0) = float(x % 3);
        sum += double(x % 3);
    }
    const Image one = resample(row.view(), 1, 1, {FilterKind::Box, WrapMode::Clamp, WrapMode::Clamp, 2});
    EXPECT_NEAR(one.at(0, 0, 0), sum / 65536.0, 1e-4);
}

TEST(Resample, StridedViewsAreHonoured)
{
    // A window into a larger image resamples like the same pixels copied out.
    const Image big = testutil::random_image(40, 30, 2, 9);
    ConstImageView window = big.view();
    window.data = big.view().pixel(5, 3);
    window.width = 20;
    window.height = 16;
    Image copy(20, 16, 2);
    for (int64_t y = 0; y < 16; ++y)
        for (int64_t x = 0; x < 20; ++x)
            for (int c = 0; c < 2; ++c)
                copy.at(x, y, c) = big.at(x + 5, y + 3, c);
    const ResampleOptions o{FilterKind::Mitchell, WrapMode::Mirror, WrapMode::Periodic, 2};
    const Image a = resample(window, 7, 5, o);
    const Image b = resample(copy.view(), 7, 5, o);
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)), 0);
}

namespace {

// The two passes written out plainly as the resampler documents them:
// vertical first, its sums starting from the first tap's product, then
// horizontal, its sums from 0, every product rounded and added in tap order
// (row_kernels.h).
Image two_passes(const Image& in, const AxisWeights& wx, const AxisWeights& wy)
{
    const int c = in.channels();
    const auto horizontal = [&](const Image& src) {
        if (wx.is_identity())
            return src;
        Image out(wx.out_size(), src.height(), c);
        for (int64_t y = 0; y < src.height(); ++y)
            for (int64_t x = 0; x < out.width(); ++x)
                for (int ch = 0; ch < c; ++ch) {
                    float sum = 0.0f;
                    for (int64_t k = wx.begin(x); k < wx.end(x); ++k)
                        sum += wx.weights()[k] * src.at(wx.indices()[k], y, ch);
                    out.at(x, y, ch) = sum;
                }
        return out;
    };
    const auto vertical = [&](const Image& src) {
        if (wy.is_identity())
            return src;
        Image out(src.width(), wy.out_size(), c);
        for (int64_t y = 0; y < out.height(); ++y)
            for (int64_t x = 0; x < out.width(); ++x)
                for (int ch = 0; ch < c; ++ch) {
                    const int64_t b = wy.begin(y), e = wy.end(y);
                    float sum = b == e ? 0.0f : wy.weights()[b] * src.at(x, wy.indices()[b], ch);
                    for (int64_t k = b + 1; k < e; ++k)
                        sum += wy.weights()[k] * src.at(x, wy.indices()[k], ch);
                    out.at(x, y, ch) = sum;
                }
        return out;
    };
    return horizontal(vertical(in));
}

// The one resampler's result from each kind of source into each kind of sink:
// the image read in place, rows read through a RowSource, into an image or
// copied out as a RowSink sees them from any worker.
struct Results {
    Image view_to_view, rows_to_view, view_to_sink, rows_to_sink;
};

Results every_way(const Image& in, const AxisWeights& wx, const AxisWeights& wy, int threads)
{
    const int c = in.channels();
    const ResampleSource rows(in.width(), in.height(), c, [&](int64_t y0, ImageView out) {
        for (int64_t y = 0; y < out.height; ++y)
            std::memcpy(out.row(y), in.row(y0 + y), size_t(in.width() * c) * sizeof(float));
    });
    Results r{Image(wx.out_size(), wy.out_size(), c), Image(wx.out_size(), wy.out_size(), c),
              Image(wx.out_size(), wy.out_size(), c), Image(wx.out_size(), wy.out_size(), c)};
    const auto copy_to = [&](Image& dst) {
        return RowSink([&dst, c](int64_t y0, ImageView band) {
            for (int64_t y = 0; y < band.height; ++y)
                std::memcpy(dst.row(y0 + y), band.row(y), size_t(band.width * c) * sizeof(float));
        });
    };
    resample(in.view(), r.view_to_view.view(), wx, wy, threads);
    resample(rows, r.rows_to_view.view(), wx, wy, threads);
    resample(in.view(), copy_to(r.view_to_sink), wx, wy, threads);
    resample(rows, copy_to(r.rows_to_sink), wx, wy, threads);
    return r;
}

bool same_bytes(const Image& a, const Image& b)
{
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

}  // namespace

// Every source and sink and every thread count give the plain two passes'
// values (vertical first) bit for bit, for every wrap (periodic and mirror
// rows wrap to the far end), channel count (3 and 4 take the 4-lane
// horizontal pass), identity axes, magnification and minification, 1xN.
TEST(Resample, EverySourceAndSinkMatchesThePlainTwoPasses)
{
    const std::vector<std::array<int64_t, 4>> shapes = {
        {37, 53, 11, 17}, {53, 37, 80, 9}, {1, 40, 1, 7}, {40, 1, 9, 1}, {16, 300, 16, 21},
        {30, 24, 30, 61}, {29, 31, 7, 31}, {64, 64, 64, 64}, {3, 200, 5, 3}, {12, 9, 50, 40},
    };
    for (int channels : {1, 2, 3, 4, 5})
        for (WrapMode wrap : {WrapMode::Clamp, WrapMode::Periodic, WrapMode::Mirror})
            for (FilterKind f : {FilterKind::Box, FilterKind::Lanczos3, FilterKind::Mitchell})
                for (const auto& [w, h, ow, oh] : shapes) {
                    const Image in = testutil::random_image(w, h, channels, uint32_t(w * 131 + h + channels), -0.5f, 2.0f);
                    const AxisWeights wx(w, ow, f, wrap);
                    const AxisWeights wy(h, oh, f, wrap);
                    const Image plain = two_passes(in, wx, wy);
                    for (int threads : {1, 2, 3}) {
                        const Results r = every_way(in, wx, wy, threads);
                        const std::string what = std::to_string(w) + "x" + std::to_string(h) + "->" +
                                                 std::to_string(ow) + "x" + std::to_string(oh) + " c" +
                                                 std::to_string(channels) + " t" + std::to_string(threads);
                        EXPECT_TRUE(same_bytes(r.view_to_view, plain)) << what;
                        EXPECT_TRUE(same_bytes(r.rows_to_view, plain)) << what;
                        EXPECT_TRUE(same_bytes(r.view_to_sink, plain)) << what;
                        EXPECT_TRUE(same_bytes(r.rows_to_sink, plain)) << what;
                    }
                }
}

// ResampleRun::done: told of every source row once, in order, by
// one worker at a time, while a slow done() does not let the workers run far
// ahead of it: they call help() instead, and the rows read but not yet handed
// to done() stay a few parts' worth (here at most half the source; without the
// bound the workers read all 4096 rows during done()'s first calls). The
// result is the in-memory one, bit for bit.
TEST(Resample, ConcurrentDoneHearsEachRowOnceWhileWorkersHelp)
{
    const int64_t w = 48, h = 4096;
    const Image in = testutil::random_image(w, h, 1, 11, -0.5f, 2.0f);
    const AxisWeights wx(w, w / 2, FilterKind::Lanczos3, WrapMode::Clamp);
    const AxisWeights wy(h, h / 2, FilterKind::Lanczos3, WrapMode::Clamp);
    const Image memory = two_passes(in, wx, wy);
    for (int threads : {2, 3}) {
        std::atomic<int64_t> deepest{-1};  // the lowest source row read yet
        const RowSource source = [&](int64_t y0, ImageView out) {
            int64_t seen = deepest.load();
            while (y0 + out.height - 1 > seen && !deepest.compare_exchange_weak(seen, y0 + out.height - 1)) {
            }
            for (int64_t y = 0; y < out.height; ++y)
                std::memcpy(out.row(y), in.row(y0 + y), size_t(w) * sizeof(float));
        };
        std::atomic<bool> inside{false};
        int64_t next = 0, held = 0;
        bool in_order = true, alone = true;
        const detail::RowsDone done = [&](int64_t begin, int64_t end) {
            alone = alone && !inside.exchange(true);
            in_order = in_order && begin == next && end > begin;
            next = end;
            held = std::max(held, deepest.load() + 1 - begin);
            std::this_thread::sleep_for(std::chrono::milliseconds(4));
            inside = false;
        };
        // A caller with 200 pieces of work of 0.2 ms each.
        std::atomic<int> helped{0};
        const detail::HelpWork help = [&] {
            if (++helped > 200)
                return false;
            std::this_thread::sleep_for(std::chrono::microseconds(200));
            return true;
        };
        Image out(w / 2, h / 2, 1);
        detail::resample({w, h, 1, source}, out.view(), wx, wy, {threads, done, help});
        EXPECT_TRUE(same_bytes(out, memory)) << threads << " threads";
        EXPECT_TRUE(in_order) << threads << " threads";
        EXPECT_TRUE(alone) << threads << " threads";
        EXPECT_EQ(next, h) << threads << " threads";
        // The caller's work is all done by the time the pass returns: help was
        // called until it said there was none (200 pieces, then false for
        // each worker that asked again).
        EXPECT_GT(helped.load(), 200) << threads << " threads";
        EXPECT_LE(held, h / 2) << threads << " threads";
    }
}

// A done() or a source that throws ends the resample with its error,
// and done() is not called again: the workers waiting for done() to move on
// are woken and start no more parts.
TEST(Resample, ConcurrentDoneThatThrowsEndsTheResample)
{
    const int64_t w = 16, h = 2048;
    const Image in = testutil::random_image(w, h, 1, 5);
    const AxisWeights wx(w, w / 2, FilterKind::Box, WrapMode::Clamp);
    const AxisWeights wy(h, h / 2, FilterKind::Box, WrapMode::Clamp);
    const RowSource source = [&](int64_t y0, ImageView out) {
        for (int64_t y = 0; y < out.height; ++y)
            std::memcpy(out.row(y), in.row(y0 + y), size_t(w) * sizeof(float));
    };
    for (int threads : {2, 3}) {
        int calls = 0;
        const detail::RowsDone done = [&](int64_t, int64_t) {
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
            if (++calls == 1)
                throw Error("done failed");
        };
        Image out(w / 2, h / 2, 1);
        EXPECT_THROW(detail::resample({w, h, 1, source}, out.view(), wx, wy, {threads, done, [] { return false; }}),
                     Error)
            << threads << " threads";
        EXPECT_EQ(calls, 1) << threads << " threads";
        // A source failing part-way (a damaged file) while done() is slow:
        // done() is told only of rows every output reading them has finished
        // with, in order from row 0, so never of row 700 or any row after it
        // (the parts after the failed one never finish the prefix).
        int64_t told = 0;
        bool in_order = true;
        const RowSource failing = [&](int64_t y0, ImageView rows) {
            if (y0 >= 700)
                throw Error("row " + std::to_string(y0) + " unreadable");
            source(y0, rows);
        };
        const detail::RowsDone slow = [&](int64_t begin, int64_t end) {
            in_order = in_order && begin == told;
            told = end;
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        };
        EXPECT_THROW(detail::resample({w, h, 1, failing}, out.view(), wx, wy, {threads, slow, [] { return false; }}),
                     Error)
            << threads << " threads";
        EXPECT_TRUE(in_order) << threads << " threads";
        EXPECT_LE(told, 700) << threads << " threads";
    }
}

// Channels never mix: an RGB(A) image resampled at once is, channel by
// channel, bit-identical to each channel resampled on its own through the
// one-channel pass.
TEST(Resample, EachChannelAsIfAlone)
{
    for (int channels : {2, 3, 4, 5})
        for (WrapMode wrap : {WrapMode::Clamp, WrapMode::Periodic, WrapMode::Mirror, WrapMode::Black})
            for (auto [n, m] :
                 std::vector<std::pair<int64_t, int64_t>>{{64, 23}, {64, 32}, {23, 64}, {7, 3}, {2, 1}}) {
                const Image in = testutil::random_image(n, 9, channels, uint32_t(n * 7 + channels), -1.0f, 3.0f);
                const Image all = resample(in.view(), m, 4, {FilterKind::Lanczos3, wrap, wrap, 1});
                for (int c = 0; c < channels; ++c) {
                    Image one(n, 9, 1);
                    for (int64_t y = 0; y < 9; ++y)
                        for (int64_t x = 0; x < n; ++x)
                            one.at(x, y, 0) = in.at(x, y, c);
                    const Image alone = resample(one.view(), m, 4, {FilterKind::Lanczos3, wrap, wrap, 1});
                    for (int64_t y = 0; y < 4; ++y)
                        for (int64_t x = 0; x < m; ++x) {
                            const float a = all.at(x, y, c), b = alone.at(x, y, 0);
                            EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0)
                                << channels << " channels, channel " << c << " at " << x << "," << y;
                        }
                }
            }
}

// The vertical kernel against the sum it is specified to compute, written out
// in float in tap order: every length (the vector body and the scalar tail) and
// tap count (across the groups of 16 the kernel keeps in registers), and
// non-finite inputs, bit for bit.
TEST(Resample, VerticalKernelSumsInTapOrder)
{
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> value(-4.0f, 4.0f);
    for (int64_t taps : {1, 2, 3, 12, 15, 16, 17, 33, 70}) {
        for (int64_t n : {0, 1, 7, 8, 31, 32, 33, 95, 130}) {
            std::vector<std::vector<float>> rows(static_cast<size_t>(taps), std::vector<float>(static_cast<size_t>(n)));
            std::vector<float> weights(static_cast<size_t>(taps));
            for (auto& row : rows)
                for (float& v : row)
                    v = value(rng);
            for (float& w : weights)
                w = value(rng) / float(taps);
            if (n > 3 && taps > 2) {
                rows[1][2] = std::numeric_limits<float>::quiet_NaN();
                rows[2][3] = std::numeric_limits<float>::infinity();
            }
            std::vector<const float*> pointers;
            for (const auto& row : rows)
                pointers.push_back(row.data());
            std::vector<float> out(static_cast<size_t>(n), -1.0f);
            detail::weighted_rows(out.data(), pointers.data(), weights.data(), taps, n);
            for (int64_t i = 0; i < n; ++i) {
                volatile float sum = weights[0] * rows[0][size_t(i)];
                for (int64_t k = 1; k < taps; ++k) {
                    volatile float product = weights[size_t(k)] * rows[size_t(k)][size_t(i)];
                    sum = sum + product;
                }
                const float expected = sum;
                EXPECT_EQ(std::memcmp(&expected, &out[size_t(i)], sizeof expected), 0)
                    << "taps " << taps << " n " << n << " i " << i << ": " << expected << " vs " << out[size_t(i)];
            }
        }
    }
}
