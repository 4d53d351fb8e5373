// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/resample.h"

#include "reference.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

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
