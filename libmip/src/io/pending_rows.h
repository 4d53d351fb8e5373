// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// The rows of a LoadedImage that are not in it yet (ReadOptions::background
// and ::lazy): what the readers hand back and the streamed passes read from.
// Users of the library wait for them with finish_loading.

#include <cstdint>

namespace mip::detail {

// Rows of a file still being decoded on a thread of their own
// (ReadOptions::background): the caller starts on the first rows while the
// rest arrive.
class RowArrival {
public:
    virtual ~RowArrival() = default;  // stops the decoding and waits for it
    // Blocks until rows [0, rows) are decoded. Throws mip::Error("PATH: ...")
    // when decoding failed.
    virtual void wait(int64_t rows) const = 0;
};

// Stored rows still in the file, read on demand: from any number of threads at
// once (each has its own handle and its last strip). Throws mip::Error("PATH:
// ...") when the rows do not decode.
class StoredRows {
public:
    virtual ~StoredRows() = default;
    // Rows [y0, y0 + rows) as the file stores them, interleaved, into dst.
    virtual void read(int64_t y0, int64_t rows, unsigned char* dst) const = 0;
};

}  // namespace mip::detail
