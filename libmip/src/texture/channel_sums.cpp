// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// Sums of every channel in double, row by row, in order: the same totals
// whether the rows come at once, in bands, or in any order (RowSums).

#include "texture/channel_sums.h"
#include "texture/row_sums.h"

#include "mip/core/error.h"
#include "mip/core/parallel.h"

namespace mip {

namespace {

// The sums of one row, every channel, in double, left to right.
template <int C>
void row_sums(const float* p, int64_t width, int64_t stride, int channels, double* out)
{
    const int n = C > 0 ? C : channels;
    double acc[16] = {};
    for (int64_t x = 0; x < width; ++x, p += stride)
        for (int c = 0; c < n; ++c)
            acc[c] += double(p[c]);
    for (int c = 0; c < n; ++c)
        out[c] = acc[c];
}

}  // namespace

namespace {

// The sums of each row of `rows`, every channel, in double, left to right.
void sum_each_row(ConstImageView rows, double* per_row, int threads)
{
    const int channels = rows.channels;
    parallel_for(rows.height, channels <= 16 ? threads : 1, [&](int64_t y0, int64_t y1) {
        for (int64_t y = y0; y < y1; ++y) {
            double* out = per_row + size_t(y) * size_t(channels);
            const float* p = rows.row(y);
            if (channels > 16) {
                for (int c = 0; c < channels; ++c)
                    out[c] = 0;
                for (int64_t x = 0; x < rows.width; ++x, p += rows.pixel_stride)
                    for (int c = 0; c < channels; ++c)
                        out[c] += double(p[c]);
            } else if (channels == 3) {
                row_sums<3>(p, rows.width, rows.pixel_stride, channels, out);
            } else if (channels == 4) {
                row_sums<4>(p, rows.width, rows.pixel_stride, channels, out);
            } else if (channels == 1) {
                row_sums<1>(p, rows.width, rows.pixel_stride, channels, out);
            } else {
                row_sums<0>(p, rows.width, rows.pixel_stride, channels, out);
            }
        }
    });
}

}  // namespace

void ChannelSums::add(ConstImageView rows, int threads)
{
    const int channels = rows.channels;
    if (sum.empty())
        sum.assign(size_t(channels), 0.0);
    // Each row summed by one thread, then the rows added in order: the same
    // totals for any thread count and any banding.
    std::vector<double> per_row(size_t(rows.height) * size_t(channels));
    sum_each_row(rows, per_row.data(), threads);
    for (int64_t y = 0; y < rows.height; ++y)
        for (int c = 0; c < channels; ++c)
            sum[size_t(c)] += per_row[size_t(y) * size_t(channels) + size_t(c)];
    texels += uint64_t(rows.width) * uint64_t(rows.height);
}

detail::RowSums::RowSums(int64_t width, int64_t height, int channels)
    : m_width(width), m_height(height), m_channels(channels),
      m_per_row(size_t(height) * size_t(channels)), m_seen(std::make_unique<std::atomic<bool>[]>(size_t(height)))
{
}

void detail::RowSums::add(int64_t y0, ConstImageView rows, int threads)
{
    MIP_ASSERT(rows.width == m_width && rows.channels == m_channels && y0 >= 0 && y0 + rows.height <= m_height);
    // Runs of rows this call claims, each summed straight into its place.
    for (int64_t a = 0; a < rows.height;) {
        if (m_seen[size_t(y0 + a)].exchange(true)) {
            ++a;
            continue;
        }
        int64_t b = a + 1;
        while (b < rows.height && !m_seen[size_t(y0 + b)].exchange(true))
            ++b;
        ConstImageView run = rows;
        run.data = rows.row(a);
        run.height = b - a;
        sum_each_row(run, m_per_row.data() + size_t(y0 + a) * size_t(m_channels), threads);
        a = b + 1;  // row b, if any, was claimed earlier
    }
}

int64_t detail::RowSums::first_missing(int64_t begin, int64_t end) const
{
    while (begin < end && m_seen[size_t(begin)].load())
        ++begin;
    return begin;
}

ChannelSums detail::RowSums::total() const
{
    MIP_ASSERT(first_missing(0, m_height) == m_height);
    ChannelSums sums;
    sums.sum.assign(size_t(m_channels), 0.0);
    for (int64_t y = 0; y < m_height; ++y)
        for (int c = 0; c < m_channels; ++c)
            sums.sum[size_t(c)] += m_per_row[size_t(y) * size_t(m_channels) + size_t(c)];
    sums.texels = uint64_t(m_width) * uint64_t(m_height);
    return sums;
}

std::vector<double> ChannelSums::mean() const
{
    std::vector<double> m = sum;
    for (double& v : m)
        v /= double(texels);
    return m;
}

std::vector<double> mean_linear(ConstImageView image)
{
    ChannelSums sums;
    sums.add(image);
    return sums.mean();
}

}  // namespace mip
