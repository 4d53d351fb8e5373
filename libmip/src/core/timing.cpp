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
    const auto seconds_since = [](Clock::time_point t) {
        return std::chrono::duration<double>(Clock::now() - t).count();
    };
    // The warm-up, timed: a job whose minimum runs would take more than its
    // share of the budget (or a quarter second, whichever is more) gets as
    // many as fit in it, at least one.
    const int least = std::max(1, options.min_runs), most = std::max(least, options.max_runs);
    const double share = std::max(options.budget_seconds / double(std::max<size_t>(jobs.size(), 1)),
                                  options.least_share_seconds);
    std::vector<int> least_runs(jobs.size(), least);
    for (size_t i = 0; i < jobs.size(); ++i) {
        const auto t0 = Clock::now();
        jobs[i]();
        const double once = seconds_since(t0);
        if (once * least > share)
            least_runs[i] = std::clamp(int(share / once), 1, least);
    }
    std::vector<std::vector<double>> times(jobs.size());
    const auto start = Clock::now();
    for (bool ran = true; ran;) {
        ran = false;
        const bool budget_left = seconds_since(start) < options.budget_seconds;
        for (size_t i = 0; i < jobs.size(); ++i) {
            const int runs = int(times[i].size());
            if (runs >= most || (runs >= least_runs[i] && !budget_left))
                continue;
            const auto t0 = Clock::now();
            jobs[i]();
            times[i].push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
            ran = true;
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
