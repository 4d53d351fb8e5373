// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/hash.h"

#include "mip/parallel.h"

#include <xxhash.h>

#include <cstdio>
#include <vector>

namespace mip {

namespace {

constexpr size_t chunk_bytes = size_t(1) << 20;

Digest fingerprint(const void* data, size_t bytes)
{
    const XXH128_hash_t h = XXH3_128bits(data, bytes);
    return {h.high64, h.low64};
}

}  // namespace

std::string Digest::hex() const
{
    char buf[33];
    std::snprintf(buf, sizeof buf, "%016llx%016llx", (unsigned long long)high, (unsigned long long)low);
    return buf;
}

Digest digest(const void* data, size_t bytes, int threads)
{
    const size_t chunks = bytes / chunk_bytes + 1;  // a last, possibly empty, chunk
    std::vector<uint64_t> parts(2 * chunks + 1);
    parallel_for(int64_t(chunks), threads, [&](int64_t begin, int64_t end) {
        for (int64_t k = begin; k < end; ++k) {
            const size_t offset = size_t(k) * chunk_bytes;
            const size_t n = std::min(chunk_bytes, bytes - offset);
            const Digest d = fingerprint(static_cast<const char*>(data) + offset, n);
            parts[2 * size_t(k)] = d.high;
            parts[2 * size_t(k) + 1] = d.low;
        }
    });
    parts.back() = uint64_t(bytes);
    return fingerprint(parts.data(), parts.size() * sizeof(uint64_t));
}

Digest digest(std::string_view text) { return fingerprint(text.data(), text.size()); }

}  // namespace mip
