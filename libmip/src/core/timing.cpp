// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/core/timing.h"

#include "mip/core/error.h"

#include <algorithm>
#include <chrono>

namespace mip {

double median_of(std::vector<double> values)
{
    MIP_ASSERT(!values.empty());
    std::sort(values.begin(), values.end());
    const size_t n = values.size();
    return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

std::vector<RunTimes> time_round_robin(const std::vector<std::function<void()>>& jobs, const TimingOptions& options)
{
    using Clock = std::chrono::steady_clock;
    for (const auto& job : jobs)
        job();
    std::vector<std::vector<double>> times(jobs.size());
    const auto start = Clock::now();
    const int least = std::max(1, options.min_runs), most = std::max(least, options.max_runs);
    for (int round = 0; round < most; ++round) {
        const double spent = std::chrono::duration<double>(Clock::now() - start).count();
        if (round >= least && spent >= options.budget_seconds)
            break;
        for (size_t i = 0; i < jobs.size(); ++i) {
            const auto t0 = Clock::now();
            jobs[i]();
            times[i].push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        }
    }
    std::vector<RunTimes> out(jobs.size());
    for (size_t i = 0; i < jobs.size(); ++i) {
        if (times[i].empty())
            continue;
        out[i].median_ms = median_of(times[i]);
        out[i].min_ms = *std::min_element(times[i].begin(), times[i].end());
        out[i].max_ms = *std::max_element(times[i].begin(), times[i].end());
        out[i].runs = int(times[i].size());
    }
    return out;
}

}  // namespace mip
