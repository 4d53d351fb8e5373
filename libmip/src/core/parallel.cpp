// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/core/parallel.h"

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>
#include <vector>

namespace mip {

struct Task::State {
    std::function<void()> work;
    std::mutex mutex;
    std::condition_variable ended;
    bool done = false;
    std::exception_ptr error;
};

namespace {

// The only place in libmip that makes threads. A thread that has run a task
// waits for the next one; a task that finds no thread waiting gets a new one.
// Counts: every task queued has a thread waiting to take it (`waiting` says how
// many waiting threads no queued task has claimed yet), so no task ever waits
// behind another.
class Pool {
public:
    ~Pool()
    {
        {
            std::lock_guard lock(m_mutex);
            m_stopping = true;
        }
        m_ready.notify_all();
        for (std::thread& t : m_threads)
            t.join();
    }

    void start(std::shared_ptr<Task::State> task)
    {
        std::lock_guard lock(m_mutex);
        m_queue.push_back(std::move(task));
        if (m_waiting > 0) {
            --m_waiting;
            m_ready.notify_one();
        } else {
            m_threads.emplace_back([this] { serve(); });
        }
    }

private:
    void serve()
    {
        std::unique_lock lock(m_mutex);
        while (true) {
            m_ready.wait(lock, [&] { return !m_queue.empty() || m_stopping; });
            if (m_queue.empty())
                return;
            std::shared_ptr<Task::State> task = std::move(m_queue.front());
            m_queue.pop_front();
            lock.unlock();
            run(*task);
            lock.lock();
            ++m_waiting;
        }
    }

    static void run(Task::State& task)
    {
        std::exception_ptr error;
        {
            // Its captures are gone before wait() returns.
            const std::function<void()> work = std::move(task.work);
            try {
                work();
            } catch (...) {
                error = std::current_exception();
            }
        }
        std::lock_guard lock(task.mutex);
        task.error = error;
        task.done = true;
        task.ended.notify_all();
    }

    std::mutex m_mutex;
    std::condition_variable m_ready;
    std::deque<std::shared_ptr<Task::State>> m_queue;
    std::vector<std::thread> m_threads;
    int64_t m_waiting = 0;
    bool m_stopping = false;
};

Pool& pool()
{
    static Pool instance;
    return instance;
}

}  // namespace

int resolve_threads(int requested)
{
    if (requested > 0)
        return requested;
    const unsigned hw = std::thread::hardware_concurrency();
    return hw == 0 ? 1 : int(hw);
}

Task::Task(std::function<void()> work) : m_state(std::make_shared<State>())
{
    m_state->work = std::move(work);
    pool().start(m_state);
}

Task::Task(Task&&) noexcept = default;

Task& Task::operator=(Task&& other) noexcept
{
    if (this != &other) {
        if (m_state) {
            try {
                wait();
            } catch (...) {
            }
        }
        m_state = std::move(other.m_state);
    }
    return *this;
}

Task::~Task()
{
    if (!m_state)
        return;
    try {
        wait();
    } catch (...) {
    }
}

void Task::wait()
{
    const std::shared_ptr<State> state = std::move(m_state);
    if (!state)
        return;
    std::unique_lock lock(state->mutex);
    state->ended.wait(lock, [&] { return state->done; });
    if (state->error)
        std::rethrow_exception(state->error);
}

void parallel_for(int64_t count, int threads, const std::function<void(int64_t, int64_t)>& body)
{
    if (count <= 0)
        return;
    const int64_t n = std::min<int64_t>(resolve_threads(threads), count);
    if (n <= 1) {
        body(0, count);
        return;
    }
    std::exception_ptr first_error;
    std::mutex error_mutex;
    auto run = [&](int64_t k) {
        const int64_t begin = count * k / n;
        const int64_t end = count * (k + 1) / n;
        try {
            body(begin, end);
        } catch (...) {
            std::lock_guard lock(error_mutex);
            if (!first_error)
                first_error = std::current_exception();
        }
    };
    std::vector<Task> tasks;
    tasks.reserve(size_t(n - 1));
    for (int64_t k = 1; k < n; ++k)
        tasks.emplace_back([&run, k] { run(k); });
    run(0);
    for (Task& t : tasks)
        t.wait();
    if (first_error)
        std::rethrow_exception(first_error);
}

}  // namespace mip
