// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// A BC7 block as its fields (bc7_tables.h's modes), and the 128 bits they
// pack into, least significant bit first: the mode's unary prefix, the
// partition, rotation and index selection, each channel's endpoints (R of
// every endpoint, then G, B, A), the p-bits, then the indices (an anchor
// texel's without its top bit), then modes 4 and 5's second index set.

#include "block/bc7_tables.h"

#include <cstdint>

namespace mip::detail {

struct Bc7Fields {
    int mode = 6;
    int partition = 0, rotation = 0, index_selection = 0;
    int endpoint[6][4] = {};  // quantised codes, before the p-bit; endpoints 2s and 2s+1 of subset s
    int pbit[6] = {};         // per endpoint (a shared bit is written to both of its subset's)
    uint8_t index[16] = {}, index2[16] = {};
};

void pack_bc7(const Bc7Fields& f, uint8_t block[16]);
// False for the reserved mode (a block of eight zero bits first).
bool unpack_bc7(const uint8_t block[16], Bc7Fields& f);

// A quantised endpoint channel of `bits` (with its p-bit when the mode has
// them) widened to 8 bits as the decoder does.
inline int bc7_expand(int code, int pbit, int bits, bool has_pbit)
{
    const int v = has_pbit ? (code << 1) | pbit : code;
    const int n = bits + (has_pbit ? 1 : 0);
    return n >= 8 ? v : (v << (8 - n)) | (v >> (2 * n - 8));
}

inline int bc7_interpolate(int a, int b, int weight) { return ((64 - weight) * a + weight * b + 32) >> 6; }

}  // namespace mip::detail
