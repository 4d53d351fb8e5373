// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Pixel buffers allocated without zero-filling what is about to be overwritten
// (zeroing the 5120x2880 PNG's stored copy before decoding over it was 4 % of
// the mkmip job's CPU time).

#include <cstddef>
#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace mip {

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
