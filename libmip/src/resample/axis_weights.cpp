// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/resample/axis_weights.h"

#include "mip/core/error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace mip {

namespace {

// Raw (unnormalised) weight of input pixel j for an output centred at c with
// kernel scale s.
double raw_weight(FilterKind filter, int64_t j, double c, double s)
{
    if (filter == FilterKind::Box) {
        const double lo = std::max(double(j), c - 0.5 * s);
        const double hi = std::min(double(j) + 1.0, c + 0.5 * s);
        return std::max(0.0, hi - lo);
    }
    const double d = double(j) + 0.5 - c;
    if (std::abs(d) >= radius(filter) * s)
        return 0.0;
    return eval(filter, d / s);
}

}  // namespace

std::vector<KernelTap> kernel_taps(int64_t in_size, int64_t out_size, int64_t i, FilterKind filter)
{
    MIP_ASSERT(in_size > 0 && out_size > 0 && i >= 0 && i < out_size);
    const double r = double(in_size) / double(out_size);
    const double s = std::max(1.0, r);
    const double c = (double(i) + 0.5) * r;
    const double support = (filter == FilterKind::Box ? 0.5 : radius(filter)) * s;
    // Every j whose centre j + 0.5 lies within the support, with one pixel of slack
    // either side; raw_weight decides exactly.
    const int64_t first = int64_t(std::floor(c - support - 0.5)) - 1;
    const int64_t last = int64_t(std::ceil(c + support - 0.5)) + 1;

    std::vector<KernelTap> taps;
    taps.reserve(size_t(last - first + 1));
    for (int64_t j = first; j <= last; ++j)
        taps.push_back({j, raw_weight(filter, j, c, s)});
    while (!taps.empty() && taps.back().weight == 0.0)
        taps.pop_back();
    size_t lead = 0;
    while (lead < taps.size() && taps[lead].weight == 0.0)
        ++lead;
    taps.erase(taps.begin(), taps.begin() + std::ptrdiff_t(lead));

    double sum = 0.0;
    for (const KernelTap& t : taps)
        sum += t.weight;
    if (taps.empty() || !(std::abs(sum) > 1e-12)) {
        // Cannot happen for the kernels in filter_table (the nearest input pixel
        // always has positive weight), but a plan must never divide by zero.
        const int64_t nearest = std::clamp<int64_t>(int64_t(std::floor(c)), 0, in_size - 1);
        return {{nearest, 1.0}};
    }
    for (KernelTap& t : taps)
        t.weight /= sum;
    return taps;
}

std::vector<KernelTap> point_taps(int64_t in_size, int64_t out_size, int64_t i)
{
    MIP_ASSERT(in_size > 0 && out_size > 0 && i >= 0 && i < out_size);
    // floor((i + 0.5) n / m) in integers: exact, and always inside [0, n).
    const int64_t j = ((2 * i + 1) * in_size) / (2 * out_size);
    return {{j, 1.0}};
}

std::vector<KernelTap> supersample_taps(int64_t in_size, int64_t out_size, int64_t i, int samples)
{
    MIP_ASSERT(in_size > 0 && out_size > 0 && i >= 0 && i < out_size && samples > 0);
    const double r = double(in_size) / double(out_size);
    std::vector<KernelTap> taps;
    for (int a = 0; a < samples; ++a) {
        const double x = (double(i) + (a + 0.5) / samples) * r - 0.5;  // in texel-centre units
        const double j0 = std::floor(x);
        const double f = x - j0;
        for (const KernelTap& t : {KernelTap{int64_t(j0), 1.0 - f}, KernelTap{int64_t(j0) + 1, f}}) {
            if (t.weight == 0.0)
                continue;
            auto same = std::find_if(taps.begin(), taps.end(),
                                     [&](const KernelTap& k) { return k.index == t.index; });
            if (same != taps.end())
                same->weight += t.weight / samples;
            else
                taps.push_back({t.index, t.weight / samples});
        }
    }
    std::sort(taps.begin(), taps.end(),
              [](const KernelTap& a, const KernelTap& b) { return a.index < b.index; });
    return taps;
}

AxisWeights::AxisWeights(int64_t in_size, int64_t out_size, FilterKind filter, WrapMode wrap)
    : AxisWeights(in_size, out_size, wrap, [&](int64_t i) { return kernel_taps(in_size, out_size, i, filter); })
{
}

AxisWeights::AxisWeights(int64_t in_size, int64_t out_size, WrapMode wrap, const TapRule& rule)
    : m_in_size(in_size), m_out_size(out_size)
{
    if (in_size <= 0 || out_size <= 0)
        throw UsageError("cannot resample an axis of " + std::to_string(in_size) + " pixels to " +
                         std::to_string(out_size));
    if (in_size > std::numeric_limits<int32_t>::max())
        throw UsageError("an axis of " + std::to_string(in_size) + " pixels is too long");
    m_offsets.reserve(size_t(out_size) + 1);
    m_offsets.push_back(0);
    for (int64_t i = 0; i < out_size; ++i) {
        int taps = 0;
        for (const KernelTap& t : rule(i)) {
            const int64_t j = wrap_index(wrap, t.index, in_size);
            if (j < 0)
                continue;  // black: the tap reads zero
            m_indices.push_back(int32_t(j));
            m_weights.push_back(float(t.weight));
            ++taps;
        }
        m_max_taps = std::max(m_max_taps, taps);
        m_offsets.push_back(int64_t(m_indices.size()));
    }
    find_runs();
}

void AxisWeights::find_runs()
{
    m_run_starts.assign(size_t(m_out_size), -1);
    for (int64_t i = 0; i < m_out_size; ++i) {
        const int64_t b = begin(i), e = end(i);
        bool consecutive = b < e;
        for (int64_t k = b + 1; k < e && consecutive; ++k)
            consecutive = m_indices[size_t(k)] == m_indices[size_t(b)] + int32_t(k - b);
        if (consecutive)
            m_run_starts[size_t(i)] = m_indices[size_t(b)];
    }
}

AxisWeights AxisWeights::identity(int64_t size)
{
    MIP_ASSERT(size > 0);
    AxisWeights w;
    w.m_in_size = size;
    w.m_out_size = size;
    w.m_identity = true;
    w.m_max_taps = 1;
    w.m_offsets.resize(size_t(size) + 1);
    w.m_indices.resize(size_t(size));
    w.m_weights.assign(size_t(size), 1.0f);
    for (int64_t i = 0; i <= size; ++i)
        w.m_offsets[size_t(i)] = i;
    for (int64_t i = 0; i < size; ++i)
        w.m_indices[size_t(i)] = int32_t(i);
    w.find_runs();
    return w;
}

}  // namespace mip
