// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Gives the whole pages inside [data, data + bytes) back to the system while the
// buffer stays allocated (Linux MADV_DONTNEED: they read as zero afterwards, so
// only for bytes that will not be read again).

#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>

namespace mip::detail {

inline void release_pages(unsigned char* data, size_t bytes)
{
    const auto page = uintptr_t(sysconf(_SC_PAGESIZE));
    const uintptr_t begin = (uintptr_t(data) + page - 1) & ~(page - 1);
    const uintptr_t end = (uintptr_t(data) + bytes) & ~(page - 1);
    if (end > begin)
        madvise(reinterpret_cast<void*>(begin), end - begin, MADV_DONTNEED);
}

}  // namespace mip::detail
