// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
// The resampler on random sizes up and down (1..160 per axis, to 1..160),
// every filter, point sampling and supersampling (N = 1..8), every wrap, and
// values with extremes among them. For any input:
// - the output is the same bits at 1 and 3 threads, and from rows read through
//   a RowSource into a RowSink as from the image in memory;
// - finite values no larger than 1e30 give finite values;
// - a filter without negative lobes, point sampling and supersampling keep
//   every value within the input's range (any wrap but black, which adds 0);
// - a constant image stays constant (any wrap but black).
#include "fuzz_util.h"

#include "mip/core/filter.h"
#include "mip/core/image.h"
#include "mip/core/wrap.h"
#include "mip/resample/resample.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

using fuzz::check;

namespace {

bool same_bits(const mip::Image& a, const mip::Image& b)
{
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    fuzz::Bytes b(data, size);
    const int64_t w = 1 + b.pick(160), h = 1 + b.pick(160);
    const int64_t ow = 1 + b.pick(160), oh = 1 + b.pick(160);
    const int channels = 1 + int(b.pick(5));
    mip::ResampleOptions o;
    const mip::FilterInfo& filter = mip::filter_table[b.pick(uint32_t(mip::filter_table.size()))];
    o.filter = filter.kind;
    o.method = mip::ResampleMethod(b.pick(3));
    o.samples = 1 + int(b.pick(8));
    o.wrap_x = mip::wrap_table[b.pick(uint32_t(mip::wrap_table.size()))].mode;
    o.wrap_y = mip::wrap_table[b.pick(uint32_t(mip::wrap_table.size()))].mode;
    const bool constant = b.flag();
    mip::Image in(w, h, channels);
    for (size_t i = 0; i < in.size(); ++i)
        in.data()[i] = constant && i >= size_t(channels) ? in.data()[i % size_t(channels)] : b.value();
    bool tame = true;
    float lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < in.size(); ++i) {
        const float v = in.data()[i];
        tame = tame && std::isfinite(v) && std::abs(v) <= 1e30f;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
    }

    o.threads = 1;
    const mip::Image one = mip::resample(in.view(), ow, oh, o);
    o.threads = 3;
    check(same_bits(one, mip::resample(in.view(), ow, oh, o)), "other bits at 3 threads");
    // The same through a RowSource and a RowSink.
    const mip::AxisWeights wx = mip::axis_plan(w, ow, o.wrap_x, o), wy = mip::axis_plan(h, oh, o.wrap_y, o);
    mip::Image sunk(ow, oh, channels);
    const mip::ResampleSource rows(w, h, channels, [&](int64_t y0, mip::ImageView out) {
        for (int64_t y = 0; y < out.height; ++y)
            std::memcpy(out.row(y), in.row(y0 + y), size_t(w * channels) * sizeof(float));
    });
    const mip::RowSink sink = [&](int64_t y0, mip::ImageView band) {
        for (int64_t y = 0; y < band.height; ++y)
            std::memcpy(sunk.row(y0 + y), band.row(y), size_t(ow * channels) * sizeof(float));
    };
    mip::resample(rows, sink, wx, wy, 2);
    check(same_bits(one, sunk), "other bits through a RowSource and a RowSink");

    if (!tame)
        return 0;
    const bool black = o.wrap_x == mip::WrapMode::Black || o.wrap_y == mip::WrapMode::Black;
    const bool positive = o.method != mip::ResampleMethod::Filter || !filter.negative_lobes;
    // Rounding, relative to the values, and absolute below the normal range,
    // where each product rounds to a multiple of the smallest denormal.
    const float slack = 1e-5f * std::max(std::abs(lo), std::abs(hi)) + 1e-37f;
    for (size_t i = 0; i < one.size(); ++i) {
        const float v = one.data()[i];
        check(std::isfinite(v), "a non-finite value from finite input");
        if (positive && !black)
            check(v >= lo - slack && v <= hi + slack,
                  "a value outside the input's range: " + std::to_string(v) + " not in [" + std::to_string(lo) +
                      ", " + std::to_string(hi) + "], " + std::to_string(w) + "x" + std::to_string(h) + " -> " +
                      std::to_string(ow) + "x" + std::to_string(oh) + " " + std::string(filter.name) + " method " +
                      std::to_string(int(o.method)) + " samples " + std::to_string(o.samples));
        if (constant && !black) {
            const float c = in.data()[i % size_t(channels)];
            check(std::abs(v - c) <= 1e-5f * std::abs(c) + 1e-30f, "a constant image is not constant");
        }
    }
    return 0;
}
