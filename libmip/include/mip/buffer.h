// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Large pixel buffers: allocated without zero-filling what is about to be
// overwritten, and, from 8 MiB, advised to the kernel for transparent huge
// pages (one fault per 2 MiB instead of per 4 KiB: page faults were a tenth of
// a 4096^2 mkmip job's CPU time).

#include <cstddef>
#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace mip {

namespace detail {
// madvise(MADV_HUGEPAGE) over the whole pages of [p, p + bytes) when large.
void advise_huge_pages(void* p, size_t bytes) noexcept;
}  // namespace detail

// std::allocator that default-initialises (leaves unsigned char and float
// unset) instead of value-initialising on resize().
template <class T>
struct UninitializedAllocator : std::allocator<T> {
    using value_type = T;
    template <class U>
    struct rebind {
        using other = UninitializedAllocator<U>;
    };
    UninitializedAllocator() = default;
    template <class U>
    UninitializedAllocator(const UninitializedAllocator<U>&) noexcept
    {
    }
    T* allocate(size_t n)
    {
        T* p = std::allocator<T>::allocate(n);
        detail::advise_huge_pages(p, n * sizeof(T));
        return p;
    }
    template <class U>
    void construct(U* p) noexcept
    {
        ::new (static_cast<void*>(p)) U;
    }
    template <class U, class... Args>
    void construct(U* p, Args&&... args)
    {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
};

template <class T, class U>
bool operator==(const UninitializedAllocator<T>&, const UninitializedAllocator<U>&) noexcept
{
    return true;
}

// Stored pixel values, as a file has them.
using ByteBuffer = std::vector<unsigned char, UninitializedAllocator<unsigned char>>;

}  // namespace mip
