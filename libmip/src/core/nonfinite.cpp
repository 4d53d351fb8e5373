// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/core/nonfinite.h"

#include "core/enum_table.h"
#include "mip/core/parallel.h"

#include <cmath>
#include <vector>

namespace mip {

static_assert(nan_policy_table.size() == 3, "one row per NanPolicy");

std::optional<NanPolicy> parse_nan_policy(std::string_view name)
{
    if (const auto* row = detail::find_by_name(nan_policy_table, name))
        return row->policy;
    return std::nullopt;
}

std::string nan_policy_names(std::string_view separator) { return detail::join_names(nan_policy_table, separator); }

NonFiniteScan scan_nonfinite(ConstImageView image, int threads)
{
    // Per-row results combined in row order: the same answer for any thread count.
    std::vector<NonFiniteScan> rows(size_t(image.height));
    parallel_for(image.height, threads, [&](int64_t y0, int64_t y1) {
        for (int64_t y = y0; y < y1; ++y) {
            NonFiniteScan& r = rows[size_t(y)];
            const float* p = image.row(y);
            for (int64_t x = 0; x < image.width; ++x, p += image.pixel_stride)
                for (int c = 0; c < image.channels; ++c)
                    if (!std::isfinite(p[c])) {
                        if (r.count++ == 0) {
                            r.first_x = x;
                            r.first_y = y;
                            r.first_channel = c;
                        }
                    }
        }
    });
    NonFiniteScan total;
    for (const NonFiniteScan& r : rows) {
        if (r.count && !total.count) {
            total.first_x = r.first_x;
            total.first_y = r.first_y;
            total.first_channel = r.first_channel;
        }
        total.count += r.count;
    }
    return total;
}

uint64_t replace_nonfinite(ImageView image, NanPolicy policy, int threads)
{
    if (policy == NanPolicy::Error)
        return 0;
    struct Fix {
        int64_t x, y;
        int c;
        float value;
    };
    std::vector<std::vector<Fix>> fixes(size_t(image.height));
    parallel_for(image.height, threads, [&](int64_t y0, int64_t y1) {
        for (int64_t y = y0; y < y1; ++y)
            for (int64_t x = 0; x < image.width; ++x)
                for (int c = 0; c < image.channels; ++c) {
                    if (std::isfinite(image.pixel(x, y)[c]))
                        continue;
                    float value = 0.0f;
                    if (policy == NanPolicy::Fill) {
                        double sum = 0;
                        int n = 0;
                        for (int64_t dy = -1; dy <= 1; ++dy)
                            for (int64_t dx = -1; dx <= 1; ++dx) {
                                const int64_t nx = x + dx, ny = y + dy;
                                if ((dx || dy) && nx >= 0 && ny >= 0 && nx < image.width && ny < image.height) {
                                    const float v = image.pixel(nx, ny)[c];
                                    if (std::isfinite(v)) {
                                        sum += v;
                                        ++n;
                                    }
                                }
                            }
                        value = n ? float(sum / n) : 0.0f;
                    }
                    fixes[size_t(y)].push_back({x, y, c, value});
                }
    });
    uint64_t count = 0;
    for (const auto& row : fixes)
        for (const Fix& f : row) {
            image.pixel(f.x, f.y)[f.c] = f.value;
            ++count;
        }
    return count;
}

}  // namespace mip
