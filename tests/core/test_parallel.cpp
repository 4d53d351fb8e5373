// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// The pool (mip/parallel.h): fixed partitions, every range on a thread of its
// own at once, threads made once and reused, errors carried to the caller.

#include "mip/core/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

using namespace mip;

namespace {

// Counts the threads that ever ran one: a thread_local is constructed once per thread.
std::atomic<int> threads_seen{0};
struct Seen {
    Seen() { ++threads_seen; }
};
void note_thread()
{
    thread_local Seen seen;
    (void)seen;
}

}  // namespace

TEST(Parallel, RangesDependOnlyOnTheCountAndTheThreadCount)
{
    for (int threads : {1, 2, 3, 7}) {
        std::mutex m;
        std::set<std::pair<int64_t, int64_t>> ranges;
        parallel_for(10, threads, [&](int64_t b, int64_t e) {
            std::lock_guard lock(m);
            ranges.emplace(b, e);
        });
        // count * k / n for k = 0..n: the partition the output bytes rely on.
        std::set<std::pair<int64_t, int64_t>> expected;
        for (int k = 0; k < threads; ++k)
            expected.emplace(10 * k / threads, 10 * (k + 1) / threads);
        EXPECT_EQ(ranges, expected) << threads << " threads";
    }
}

TEST(Parallel, EveryRangeRunsAtTheSameTimeAsTheOthers)
{
    // Each range waits until all have started: a pool that queued one range
    // behind another on a busy thread would never finish this.
    for (int threads : {2, 3, 6}) {
        std::mutex m;
        std::condition_variable cv;
        int started = 0;
        parallel_for(threads, threads, [&](int64_t, int64_t) {
            std::unique_lock lock(m);
            ++started;
            cv.notify_all();
            cv.wait(lock, [&] { return started == threads; });
        });
        EXPECT_EQ(started, threads);
    }
}

TEST(Parallel, ThreadsAreMadeOnceAndReused)
{
    // 200 loops of 3 ranges: a thread per range per call would be 400 threads
    // besides the caller; the pool needs 2 (more only if other tests left
    // more idle threads behind, never one per call).
    parallel_for(3, 3, [](int64_t, int64_t) {});
    const int before = threads_seen.load();
    for (int i = 0; i < 200; ++i)
        parallel_for(3, 3, [](int64_t, int64_t) { note_thread(); });
    EXPECT_LE(threads_seen.load() - before, 64);
    EXPECT_GE(threads_seen.load() - before, 2);  // the caller and at least one pool thread
}

TEST(Parallel, NestedLoopsAndTasksFinish)
{
    std::atomic<int64_t> sum{0};
    parallel_for(4, 4, [&](int64_t b, int64_t e) {
        for (int64_t i = b; i < e; ++i)
            parallel_for(100, 3, [&](int64_t b2, int64_t e2) {
                for (int64_t j = b2; j < e2; ++j)
                    sum += j;
            });
    });
    EXPECT_EQ(sum.load(), 4 * (99 * 100 / 2));
    Task outer([&] {
        Task inner([&] { sum += 1; });
        inner.wait();
    });
    outer.wait();
    EXPECT_EQ(sum.load(), 4 * (99 * 100 / 2) + 1);
}

TEST(Parallel, ErrorsReachTheCaller)
{
    EXPECT_THROW(parallel_for(8, 4, [](int64_t b, int64_t) {
                     if (b >= 4)
                         throw std::runtime_error("range failed");
                 }),
                 std::runtime_error);
    Task task([] { throw std::runtime_error("task failed"); });
    EXPECT_THROW(task.wait(), std::runtime_error);
    EXPECT_FALSE(task.running());
    // A task's destructor waits for it.
    std::atomic<bool> ran{false};
    {
        Task t([&] {
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
            ran = true;
        });
    }
    EXPECT_TRUE(ran.load());
}
