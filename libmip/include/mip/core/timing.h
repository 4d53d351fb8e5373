// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Timings that hold still on a shared machine: every job runs once untimed
// (the warm-up: thread pool, page faults, caches), then all of them in turn,
// round-robin, so that a slow spell hits every job alike, until the time
// budget is spent and each has its minimum number of timed runs. A job whose
// minimum runs would take more than its share of the budget (budget / jobs,
// or least_share_seconds if that is more; judged from its warm-up) has only as
// many as fit in it, at least one: the timed runs take at most about
// max(budget, jobs x least_share_seconds) plus one round. What a job computes
// must not depend on which run it is.

#include <functional>
#include <vector>

namespace mip {

struct RunTimes {
    double median_ms = 0;
    double min_ms = 0;
    double max_ms = 0;
    int runs = 0;  // timed runs, after the warm-up
};

struct TimingOptions {
    double budget_seconds = 2.0;  // timed runs of all jobs together, at least
    int min_runs = 5;             // timed runs per job, at least
    int max_runs = 1000;          // per job, at most (a job of microseconds)
    double least_share_seconds = 0.25;  // a job's minimum runs may take this long, whatever the budget
};

std::vector<RunTimes> time_round_robin(const std::vector<std::function<void()>>& jobs,
                                       const TimingOptions& options = {});

// The median of a non-empty set (the mean of the middle two for an even count).
double median_of(std::vector<double> values);

}  // namespace mip
