// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Fixed-partition parallel loops. Work is split into contiguous index ranges that
// depend only on the count and the thread count, and each index is computed by
// exactly one thread with no shared accumulation, so results are bit-identical
// for any number of threads.

#include <cstdint>
#include <functional>

namespace mip {

// 0 means "all hardware threads".
int resolve_threads(int requested);

// Calls body(begin, end) over disjoint ranges covering [0, count). Exceptions
// thrown by body are rethrown (the first one) after all threads have joined.
void parallel_for(int64_t count, int threads, const std::function<void(int64_t, int64_t)>& body);

}  // namespace mip
