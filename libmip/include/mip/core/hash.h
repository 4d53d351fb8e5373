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
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace mip {

struct Digest {
    uint64_t high = 0;
    uint64_t low = 0;
    std::string hex() const;  // 32 lowercase hex digits
    bool operator==(const Digest&) const = default;
};

Digest digest(const void* data, size_t bytes, int threads = 1);
Digest digest(std::string_view text);

// SHA-1 of text (nettle), as 40 uppercase hex digits: the form maketx records
// as oiio:SHA-1.
std::string sha1_hex(std::string_view text);

// digest(data, bytes) of bytes that come in pieces, in order (a file's rows as
// they are read): the same value as the whole buffer at once.
class DigestStream {
public:
    DigestStream();
    ~DigestStream();
    DigestStream(const DigestStream&) = delete;
    DigestStream& operator=(const DigestStream&) = delete;
    void add(const void* data, size_t bytes);
    Digest finish();  // once; nothing added after

private:
    struct State;
    std::unique_ptr<State> m_state;  // the chunk being hashed
    size_t m_in_chunk = 0;           // its bytes so far
    uint64_t m_total = 0;
    std::vector<uint64_t> m_parts;   // the finished chunks' digests
};

}  // namespace mip
