// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "block/bc7_bits.h"

#include "mip/block/bc.h"

#include <algorithm>

namespace mip::detail {

namespace {

// A block's 128 bits as two little-endian words, a field at a time (fields
// are at most 8 bits, so none reaches past the second word).
class BitWriter {
public:
    explicit BitWriter(uint8_t* out) : m_out(out) {}
    ~BitWriter()
    {
        for (int i = 0; i < 8; ++i) {
            m_out[i] = uint8_t(m_word[0] >> (8 * i));
            m_out[8 + i] = uint8_t(m_word[1] >> (8 * i));
        }
    }
    BitWriter(const BitWriter&) = delete;
    BitWriter& operator=(const BitWriter&) = delete;
    void put(uint32_t value, int bits)
    {
        const uint64_t v = uint64_t(value) & ((uint64_t(1) << bits) - 1);
        if (m_pos < 64) {
            m_word[0] |= v << m_pos;
            if (m_pos + bits > 64)
                m_word[1] |= v >> (64 - m_pos);
        } else {
            m_word[1] |= v << (m_pos - 64);
        }
        m_pos += bits;
    }

private:
    uint8_t* m_out;
    uint64_t m_word[2] = {};
    int m_pos = 0;
};

class BitReader {
public:
    explicit BitReader(const uint8_t* in)
    {
        for (int i = 0; i < 8; ++i) {
            m_word[0] |= uint64_t(in[i]) << (8 * i);
            m_word[1] |= uint64_t(in[8 + i]) << (8 * i);
        }
    }
    uint32_t get(int bits)
    {
        uint64_t v;
        if (m_pos < 64) {
            v = m_word[0] >> m_pos;
            if (m_pos + bits > 64)
                v |= m_word[1] << (64 - m_pos);
        } else {
            v = m_word[1] >> (m_pos - 64);
        }
        m_pos += bits;
        return uint32_t(v & ((uint64_t(1) << bits) - 1));
    }

private:
    uint64_t m_word[2] = {};
    int m_pos = 0;
};

bool is_anchor(const Bc7Mode& m, int partition, int texel)
{
    const int s = bc7_subset(m.subsets, partition, texel);
    return texel == bc7_anchor(m.subsets, partition, s);
}

template <class Bits, class Field>
void each_field(const Bc7Mode& m, int partition, Bits&& bits, Field&& field)
{
    (void)bits;
    const int ends = 2 * m.subsets;
    for (int c = 0; c < 3; ++c)
        for (int e = 0; e < ends; ++e)
            field(0, e, c, m.colour_bits);
    for (int e = 0; m.alpha_bits && e < ends; ++e)
        field(0, e, 3, m.alpha_bits);
    for (int e = 0; m.endpoint_pbits && e < ends; ++e)
        field(1, e, 0, 1);
    for (int s = 0; m.shared_pbits && s < m.subsets; ++s)
        field(1, 2 * s, 0, 1);
    for (int t = 0; t < 16; ++t)
        field(2, t, 0, m.index_bits - (is_anchor(m, partition, t) ? 1 : 0));
    for (int t = 0; m.index2_bits && t < 16; ++t)
        field(3, t, 0, m.index2_bits - (t == 0 ? 1 : 0));
}

}  // namespace

void pack_bc7(const Bc7Fields& f, uint8_t block[16])
{
    const Bc7Mode& m = bc7_modes[f.mode];
    BitWriter w(block);  // writes the block when it goes
    w.put(1u << f.mode, f.mode + 1);
    w.put(uint32_t(f.partition), m.partition_bits);
    w.put(uint32_t(f.rotation), m.rotation_bits);
    w.put(uint32_t(f.index_selection), m.index_selection_bits);
    each_field(m, f.partition, w, [&](int kind, int i, int c, int bits) {
        const int v = kind == 0 ? f.endpoint[i][c] : kind == 1 ? f.pbit[i] : kind == 2 ? f.index[i] : f.index2[i];
        w.put(uint32_t(v), bits);
    });
}

bool unpack_bc7(const uint8_t block[16], Bc7Fields& f)
{
    BitReader r(block);
    f = Bc7Fields{};
    f.mode = 0;
    while (f.mode < 8 && r.get(1) == 0)
        ++f.mode;
    if (f.mode == 8)
        return false;
    const Bc7Mode& m = bc7_modes[f.mode];
    f.partition = int(r.get(m.partition_bits));
    f.rotation = int(r.get(m.rotation_bits));
    f.index_selection = int(r.get(m.index_selection_bits));
    each_field(m, f.partition, r, [&](int kind, int i, int c, int bits) {
        const int v = int(r.get(bits));
        if (kind == 0)
            f.endpoint[i][c] = v;
        else if (kind == 1)
            f.pbit[i] = v;
        else if (kind == 2)
            f.index[i] = uint8_t(v);
        else
            f.index2[i] = uint8_t(v);
    });
    if (m.shared_pbits)
        for (int s = 0; s < m.subsets; ++s)
            f.pbit[2 * s + 1] = f.pbit[2 * s];
    return true;
}

}  // namespace mip::detail

namespace mip {

void decode_bc7(const uint8_t block[16], uint8_t rgba[64])
{
    using namespace detail;
    Bc7Fields f;
    if (!unpack_bc7(block, f)) {
        std::fill(rgba, rgba + 64, uint8_t(0));  // the reserved mode decodes to transparent black
        return;
    }
    const Bc7Mode& m = bc7_modes[f.mode];
    const bool p = m.endpoint_pbits || m.shared_pbits;
    int e[6][4];
    for (int i = 0; i < 2 * m.subsets; ++i) {
        for (int c = 0; c < 3; ++c)
            e[i][c] = bc7_expand(f.endpoint[i][c], f.pbit[i], m.colour_bits, p);
        e[i][3] = m.alpha_bits ? bc7_expand(f.endpoint[i][3], f.pbit[i], m.alpha_bits, p) : 255;
    }
    const bool dual = m.index2_bits > 0, swap = dual && f.index_selection;
    const int colour_bits = swap ? m.index2_bits : m.index_bits;
    const int alpha_bits = dual ? (swap ? m.index_bits : m.index2_bits) : m.index_bits;
    for (int t = 0; t < 16; ++t) {
        const int s = bc7_subset(m.subsets, f.partition, t);
        const int ci = swap ? f.index2[t] : f.index[t];
        const int ai = dual ? (swap ? f.index[t] : f.index2[t]) : f.index[t];
        const int wc = bc7_weights(colour_bits)[ci], wa = bc7_weights(alpha_bits)[ai];
        int px[4];
        for (int c = 0; c < 4; ++c)
            px[c] = bc7_interpolate(e[2 * s][c], e[2 * s + 1][c], c < 3 ? wc : wa);
        if (f.rotation)
            std::swap(px[3], px[f.rotation - 1]);
        for (int c = 0; c < 4; ++c)
            rgba[4 * t + c] = uint8_t(px[c]);
    }
}

}  // namespace mip
