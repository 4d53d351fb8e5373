// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/core/hash.h"

#include "mip/core/parallel.h"

#include <nettle/sha1.h>
#include <xxhash.h>

#include <algorithm>
#include <cstdio>
#include <new>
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

std::string sha1_hex(std::string_view text)
{
    sha1_ctx ctx;
    sha1_init(&ctx);
    sha1_update(&ctx, text.size(), reinterpret_cast<const uint8_t*>(text.data()));
    uint8_t sum[SHA1_DIGEST_SIZE];
    sha1_digest(&ctx, SHA1_DIGEST_SIZE, sum);
    static const char hex[] = "0123456789ABCDEF";
    std::string out;
    for (uint8_t b : sum) {
        out += hex[b >> 4];
        out += hex[b & 15];
    }
    return out;
}

// XXH3's streaming form gives the one-shot value, so each chunk is hashed as
// its bytes come.
struct DigestStream::State {
    XXH3_state_t* xxh = XXH3_createState();
    State()
    {
        if (!xxh)
            throw std::bad_alloc();
        XXH3_128bits_reset(xxh);
    }
    ~State() { XXH3_freeState(xxh); }
};

DigestStream::DigestStream() : m_state(std::make_unique<State>()) {}
DigestStream::~DigestStream() = default;

void DigestStream::add(const void* data, size_t bytes)
{
    const char* p = static_cast<const char*>(data);
    m_total += bytes;
    while (bytes > 0) {
        const size_t n = std::min(bytes, chunk_bytes - m_in_chunk);
        XXH3_128bits_update(m_state->xxh, p, n);
        m_in_chunk += n;
        p += n;
        bytes -= n;
        if (m_in_chunk == chunk_bytes) {
            const XXH128_hash_t h = XXH3_128bits_digest(m_state->xxh);
            m_parts.push_back(h.high64);
            m_parts.push_back(h.low64);
            XXH3_128bits_reset(m_state->xxh);
            m_in_chunk = 0;
        }
    }
}

Digest DigestStream::finish()
{
    // The last chunk, possibly empty, then the length, as digest() has them.
    const XXH128_hash_t h = XXH3_128bits_digest(m_state->xxh);
    m_parts.push_back(h.high64);
    m_parts.push_back(h.low64);
    m_parts.push_back(m_total);
    return fingerprint(m_parts.data(), m_parts.size() * sizeof(uint64_t));
}

}  // namespace mip
