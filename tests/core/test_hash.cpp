// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// Content digests taken in pieces.

#include "mip/core/error.h"
#include "mip/core/hash.h"
#include "job_util.h"
#include "test_util.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

using namespace mip;
using namespace jobtest;

// The digest of bytes fed in pieces is the whole buffer's, whatever the pieces
// (lengths either side of the 1 MiB chunks, empty pieces, one byte at a time
// across a chunk boundary), and depends on every byte and the length.
TEST(Digest, DigestStreamMatchesTheWholeBuffer)
{
    std::mt19937 rng(11);
    constexpr size_t mib = size_t(1) << 20;
    for (size_t bytes : {size_t(0), size_t(1), mib - 1, mib, mib + 1, 3 * mib + mib / 2}) {
        std::vector<unsigned char> data(bytes);
        for (unsigned char& b : data)
            b = static_cast<unsigned char>(rng());
        const Digest whole = digest(data.data(), data.size(), 2);
        DigestStream stream;
        for (size_t at = 0; at < bytes;) {
            size_t n = std::min<size_t>(bytes - at, rng() % 300000);
            if (at + 8 > mib && at < mib + 8)
                n = std::min<size_t>(n, 1);  // byte by byte over the first boundary
            stream.add(data.data() + at, n);
            at += n;
        }
        EXPECT_EQ(stream.finish(), whole) << bytes << " bytes";
        if (bytes > 0) {
            DigestStream changed;
            data[bytes / 2] ^= 1;
            changed.add(data.data(), data.size());
            EXPECT_NE(changed.finish(), whole) << bytes << " bytes";
        }
    }
    DigestStream empty, zero;
    const unsigned char nul = 0;
    zero.add(&nul, 1);
    EXPECT_NE(empty.finish(), zero.finish());
}
