// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/texture/latlong.h"

#include "mip/core/error.h"
#include "mip/core/parallel.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace mip {

namespace {

constexpr double pi = 3.14159265358979323846;

// Rows [a, b) of the rows that lie beyond a pole are rows of the map seen
// across it: [-b, -a) above the north pole, [2n - b, 2n - a) below the south.
std::pair<double, double> across_pole(double a, double b, int64_t n)
{
    if (b <= 0)
        return {-b, -a};
    if (a >= double(n))
        return {2.0 * double(n) - b, 2.0 * double(n) - a};
    return {a, b};
}

// Row j of the rows walked on past the poles: the map's row it is, and
// whether it is seen half a turn away (after an odd number of poles). A
// filter wider than the map crosses both.
struct PoleRow {
    int64_t row;
    bool turned;
};
PoleRow across_pole(int64_t j, int64_t n)
{
    const int64_t k = ((j % (2 * n)) + 2 * n) % (2 * n);
    return k < n ? PoleRow{k, false} : PoleRow{2 * n - 1 - k, true};
}

// The box's taps: the solid angle of each row's part inside output row i.
std::vector<KernelTap> box_taps(int64_t n, int64_t m, int64_t i)
{
    const double r = double(n) / double(m), s = std::max(1.0, r), c = (double(i) + 0.5) * r;
    const double lo = c - s / 2, hi = c + s / 2;
    std::vector<KernelTap> taps;
    for (int64_t j = int64_t(std::floor(lo)); double(j) < hi; ++j) {
        const double a = std::max(lo, double(j)), b = std::min(hi, double(j + 1));
        if (b <= a)
            continue;
        // Split at the poles: a part of a row never straddles one (rows end there).
        const auto [ra, rb] = across_pole(a, b, n);
        taps.push_back({j, latlong_rows_solid_angle(ra, rb, n)});
    }
    return taps;
}

}  // namespace

double latlong_rows_solid_angle(double a, double b, int64_t n)
{
    const double k = pi / (2.0 * double(n));
    return 2.0 * std::sin(k * (a + b)) * std::sin(k * (b - a)) / (2.0 * k);
}

std::vector<KernelTap> latlong_row_taps(int64_t n, int64_t m, int64_t i, FilterKind filter)
{
    MIP_ASSERT(n > 0 && m > 0 && i >= 0 && i < m);
    std::vector<KernelTap> taps;
    if (filter == FilterKind::Box) {
        taps = box_taps(n, m, i);
    } else {
        taps = kernel_taps(n, m, i, filter);
        for (KernelTap& t : taps) {
            const int64_t row = across_pole(t.index, n).row;
            t.weight *= latlong_rows_solid_angle(double(row), double(row + 1), n);
        }
    }
    double sum = 0;
    for (const KernelTap& t : taps)
        sum += t.weight;
    // Solid angles are positive, and a filter's lobes near its centre outweigh
    // the rest: every filter of filter_table at every size tried (the tests).
    MIP_ASSERT(sum > 0);
    for (KernelTap& t : taps)
        t.weight /= sum;
    return taps;
}

LatlongRows latlong_rows(int64_t n, int64_t m, FilterKind filter)
{
    std::vector<std::vector<KernelTap>> all(static_cast<size_t>(m));
    int64_t pad_top = 0, pad_bottom = 0;
    for (int64_t i = 0; i < m; ++i) {
        all[size_t(i)] = latlong_row_taps(n, m, i, filter);
        for (const KernelTap& t : all[size_t(i)]) {
            pad_top = std::max(pad_top, -t.index);
            pad_bottom = std::max(pad_bottom, t.index - (n - 1));
        }
    }
    const TapRule rule = [&](int64_t i) {
        std::vector<KernelTap> taps = all[size_t(i)];
        for (KernelTap& t : taps)
            t.index += pad_top;
        return taps;
    };
    return {AxisWeights(n + pad_top + pad_bottom, m, WrapMode::Clamp, rule), pad_top, pad_bottom};
}

void rotate_half_turn(const float* row, int64_t width, int channels, float* out)
{
    const int64_t half = width / 2;
    const size_t c = size_t(channels);
    if (width % 2 == 0) {
        std::memcpy(out, row + size_t(half) * c, size_t(width - half) * c * sizeof(float));
        std::memcpy(out + size_t(width - half) * c, row, size_t(half) * c * sizeof(float));
        return;
    }
    for (int64_t x = 0; x < width; ++x) {
        const float* a = row + size_t((x + half) % width) * c;
        const float* b = row + size_t((x + half + 1) % width) * c;
        for (size_t k = 0; k < c; ++k)
            out[size_t(x) * c + k] = 0.5f * (a[k] + b[k]);
    }
}

namespace {

// The probe at (u, v) in [0, 1]^2, bilinear, clamped.
void probe_at(ConstImageView probe, double u, double v, float* out)
{
    const double x = u * double(probe.width) - 0.5, y = v * double(probe.height) - 0.5;
    const double fx = std::floor(x), fy = std::floor(y);
    const double ax = x - fx, ay = y - fy;
    const auto clamp_x = [&](double k) { return int64_t(std::clamp(k, 0.0, double(probe.width - 1))); };
    const auto clamp_y = [&](double k) { return int64_t(std::clamp(k, 0.0, double(probe.height - 1))); };
    const int64_t x0 = clamp_x(fx), x1 = clamp_x(fx + 1), y0 = clamp_y(fy), y1 = clamp_y(fy + 1);
    for (int c = 0; c < probe.channels; ++c) {
        const double top = (1 - ax) * probe.pixel(x0, y0)[c] + ax * probe.pixel(x1, y0)[c];
        const double bottom = (1 - ax) * probe.pixel(x0, y1)[c] + ax * probe.pixel(x1, y1)[c];
        out[c] = float((1 - ay) * top + ay * bottom);
    }
}

}  // namespace

Image lightprobe_to_latlong(ConstImageView probe, int threads)
{
    const int64_t w = probe.width, h = std::max<int64_t>(1, probe.height / 2);
    Image out = Image::uninitialized(w, h, probe.channels);
    parallel_for(h, threads, [&](int64_t y0, int64_t y1) {
        for (int64_t j = y0; j < y1; ++j)
            for (int64_t i = 0; i < w; ++i) {
                const double a = 2 * pi * (double(i) + 0.5) / double(w);
                const double p = pi * (1 - (double(j) + 0.5) / double(h));
                const double dx = std::sin(p) * std::sin(a), dy = std::cos(p), dz = -std::sin(p) * std::cos(a);
                const double rim = std::hypot(dx, dy);
                // Straight forward is the probe's centre; straight back, any
                // point of its rim (the one to the right).
                const double r = rim > 1e-12 ? std::acos(std::clamp(dz, -1.0, 1.0)) / (pi * rim) : 0.0;
                const double u = rim > 1e-12 ? (1 + dx * r) / 2 : dz > 0 ? 0.5 : 1.0;
                const double v = rim > 1e-12 ? (1 + dy * r) / 2 : 0.5;
                probe_at(probe, u, v, out.row(j) + size_t(i) * size_t(probe.channels));
            }
    });
    return out;
}

ResampleSource across_the_poles(const ResampleSource& source, int64_t pad_top, int64_t pad_bottom)
{
    const int64_t n = source.height, w = source.width;
    const int c = source.channels;
    // Rows [y0, y0 + count) of the source into out's rows from `at`.
    const auto read = [source, w, c](int64_t y0, int64_t count, const ImageView& out, int64_t at) {
        ImageView part = out;
        part.data = out.row(at);
        part.height = count;
        if (!source.view.data) {
            source.rows(y0, part);
            return;
        }
        for (int64_t y = 0; y < count; ++y)
            for (int64_t x = 0; x < w; ++x)
                std::memcpy(part.pixel(x, y), source.view.pixel(x, y0 + y), size_t(c) * sizeof(float));
    };
    const RowSource rows = [read, n, w, c, pad_top](int64_t y0, ImageView out) {
        std::vector<float> row, turned;  // a row across a pole, before and after its half turn
        for (int64_t v = 0; v < out.height;) {
            const int64_t j = y0 + v - pad_top;
            if (j >= 0 && j < n) {
                const int64_t count = std::min(out.height - v, n - j);
                read(j, count, out, v);
                v += count;
                continue;
            }
            const PoleRow across = across_pole(j, n);
            if (!across.turned) {
                read(across.row, 1, out, v++);
                continue;
            }
            row.resize(size_t(w) * size_t(c));
            ImageView one{row.data(), w, 1, c, c, w * c};
            read(across.row, 1, one, 0);
            turned.resize(row.size());
            rotate_half_turn(row.data(), w, c, turned.data());
            for (int64_t x = 0; x < w; ++x)
                std::memcpy(out.pixel(x, v), turned.data() + size_t(x) * size_t(c), size_t(c) * sizeof(float));
            ++v;
        }
    };
    return ResampleSource(w, n + pad_top + pad_bottom, c, rows);
}

}  // namespace mip
