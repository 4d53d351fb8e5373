// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/parallel.h"

#include <algorithm>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace mip {

int resolve_threads(int requested)
{
    if (requested > 0)
        return requested;
    const unsigned hw = std::thread::hardware_concurrency();
    return hw == 0 ? 1 : int(hw);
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
    std::vector<std::thread> pool;
    pool.reserve(size_t(n - 1));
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
    for (int64_t k = 1; k < n; ++k)
        pool.emplace_back(run, k);
    run(0);
    for (std::thread& t : pool)
        t.join();
    if (first_error)
        std::rethrow_exception(first_error);
}

}  // namespace mip
