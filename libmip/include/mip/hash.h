// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// 128-bit content digests for cache keys: XXH3's 128-bit hash (libxxhash),
// whose values are fixed across platforms and releases since xxHash 0.8. Large
// buffers are cut into 1 MiB chunks fingerprinted in parallel, then the ordered
// chunk digests are fingerprinted together: the same bytes give the same digest
// for any thread count.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace mip {

struct Digest {
    uint64_t high = 0;
    uint64_t low = 0;
    std::string hex() const;  // 32 lowercase hex digits
    bool operator==(const Digest&) const = default;
};

Digest digest(const void* data, size_t bytes, int threads = 1);
Digest digest(std::string_view text);

}  // namespace mip
