// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// OpenEXR decodes and compresses chunks on its global thread pool; a file's
// numThreads argument only sets how many chunks are in flight. With no pool
// (OpenEXR's default, which OpenImageIO used to change for us when it was
// linked) everything runs on the calling thread (bench/README.md has the cost).

#include <OpenEXR/ImfThreading.h>

#include <mutex>

namespace mip::detail {

// Grows the global pool to `threads` workers (never shrinks it).
inline void use_exr_threads(int threads)
{
    static std::mutex mutex;
    std::lock_guard lock(mutex);
    if (threads > 1 && Imf::globalThreadCount() < threads)
        Imf::setGlobalThreadCount(threads);
}

}  // namespace mip::detail
