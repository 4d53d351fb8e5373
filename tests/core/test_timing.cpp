// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/core/timing.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

using namespace mip;

// One untimed run of each job in order, then whole rounds in the same order:
// every job has the same number of timed runs, at least min_runs.
TEST(Timing, WarmUpThenWholeRoundsInTurn)
{
    std::vector<int> calls;
    std::vector<std::function<void()>> jobs;
    for (int i = 0; i < 3; ++i)
        jobs.push_back([&calls, i] { calls.push_back(i); });
    const auto times = time_round_robin(jobs, {0.0, 5, 1000});
    ASSERT_EQ(times.size(), 3u);
    for (const RunTimes& t : times) {
        EXPECT_EQ(t.runs, 5);
        EXPECT_LE(t.min_ms, t.median_ms);
        EXPECT_LE(t.median_ms, t.max_ms);
        EXPECT_GE(t.min_ms, 0.0);
    }
    ASSERT_EQ(calls.size(), size_t(3 * 6));
    for (size_t k = 0; k < calls.size(); ++k)
        EXPECT_EQ(calls[k], int(k % 3)) << k;
}

// Runs go on until the budget is spent (here 1 ms jobs, 200 ms of budget: about
// 100 rounds of two, and more than 5 even if a loaded machine's 1 ms sleeps
// take 15), never past max_runs.
TEST(Timing, BudgetAndCapsBoundTheRuns)
{
    const auto sleep_1ms = [] { std::this_thread::sleep_for(std::chrono::milliseconds(1)); };
    const auto start = std::chrono::steady_clock::now();
    const auto times = time_round_robin({sleep_1ms, sleep_1ms}, {0.2, 5, 1000});
    const double spent = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_GE(spent, 0.2);
    EXPECT_GT(times[0].runs, 5);
    EXPECT_EQ(times[0].runs, times[1].runs);
    EXPECT_GE(times[0].min_ms, 1.0);
    const auto capped = time_round_robin({sleep_1ms}, {10.0, 5, 8});
    EXPECT_EQ(capped[0].runs, 8);
}

// A job too slow for its minimum runs in its share of the budget gets fewer,
// at least one; the fast ones keep theirs. Here no budget beyond the minimum
// runs, 60 ms a run and a share of 0.1 s: one run (not 5, 300 ms), and 5 of
// the fast job.
TEST(Timing, SlowJobsGetFewerRunsWithinTheirShare)
{
    const auto sleep = [](int ms) {
        return [ms] { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); };
    };
    TimingOptions o{0.0, 5, 1000};
    o.least_share_seconds = 0.1;
    const auto start = std::chrono::steady_clock::now();
    const auto times = time_round_robin({sleep(60), [] {}}, o);
    const double spent = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_EQ(times[0].runs, 1);
    EXPECT_GE(times[1].runs, 5);
    EXPECT_LT(spent, 0.06 * 5);  // its warm-up and one run, far under 6 runs
    // With a share that holds two runs of it: two. A run measured anywhere in
    // 100-150 ms gives two (share / run in [2, 3)): a loaded machine's sleep
    // of 110 ms that takes up to 40 ms longer still does.
    o.least_share_seconds = 0.3;
    EXPECT_EQ(time_round_robin({sleep(110)}, o)[0].runs, 2);
}

TEST(Timing, MedianOfOddAndEvenCounts)
{
    EXPECT_EQ(median_of({3, 1, 2}), 2);
    EXPECT_EQ(median_of({4, 1, 3, 2}), 2.5);
    EXPECT_EQ(median_of({7}), 7);
}
