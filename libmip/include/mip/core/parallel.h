// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// The process's threads, and fixed-partition parallel loops on them.
//
// Every thread libmip runs work on is made here, in one pool: a task goes to
// an idle pool thread, or to a new one when none is idle, and the thread goes
// back to the pool when the task ends, so a process makes as many threads as
// it ever runs tasks at once and no more, whatever the number of calls. A task
// always has a thread of its own while it runs: tasks may wait for each other
// (a compression worker for tiles, a filter part for the part before it)
// without the risk of two of them queued behind one thread.
//
// parallel_for splits [0, count) into contiguous ranges that depend only on
// the count and the thread count; each index is computed by exactly one thread
// with no shared accumulation, so results are bit-identical for any number of
// threads.

#include <cstdint>
#include <exception>
#include <functional>
#include <memory>

namespace mip {

// 0 means "all hardware threads".
int resolve_threads(int requested);

// One piece of work running on a pool thread from construction until wait().
// An exception it throws is rethrown by wait(); the destructor waits too (and
// drops such an exception: call wait() to see it).
class Task {
public:
    Task() = default;
    explicit Task(std::function<void()> work);
    Task(Task&&) noexcept;
    Task& operator=(Task&&) noexcept;
    ~Task();

    // Blocks until the work has ended; rethrows what it threw. Once only.
    void wait();
    bool running() const { return m_state != nullptr; }

    struct State;

private:
    std::shared_ptr<State> m_state;
};

// Calls body(begin, end) over disjoint ranges covering [0, count), at most
// `threads` of them, each on its own thread at the same time (the first on the
// caller's). Exceptions thrown by body are rethrown (the first one) once every
// range has ended.
void parallel_for(int64_t count, int threads, const std::function<void(int64_t, int64_t)>& body);

}  // namespace mip
