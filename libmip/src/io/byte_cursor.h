// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// A whole file's bytes read through a cursor that never reads past the end:
// every read first checks that the bytes are there, and throws
// mip::Error("PATH: truncated: ...") when they are not, so a decoder built on
// it cannot fill missing pixels with zeros or loop on an exhausted input
// (each read advances, or throws). The readers of mipkit's own decoders
// (Targa, BMP, Photoshop, Radiance HDR) share it.

#include "mip/core/error.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace mip::detail {

class ByteCursor {
public:
    explicit ByteCursor(const std::string& path) : m_path(path)
    {
        std::ifstream in(path, std::ios::binary);
        if (!in)
            throw Error(path + ": cannot open for reading");
        m_bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }

    size_t size() const { return m_bytes.size(); }
    size_t pos() const { return m_pos; }
    size_t left() const { return m_bytes.size() - m_pos; }
    const std::string& path() const { return m_path; }
    void seek(size_t at, const char* where = "the header")
    {
        if (at > m_bytes.size())
            truncated(where);
        m_pos = at;
    }
    // The byte at `at` of the file (0 past its end: for sniffing headers only).
    uint8_t peek_at(size_t at) const { return at < m_bytes.size() ? m_bytes[at] : 0; }

    // n bytes at the cursor, which moves past them; `where` names what they
    // belong to in the error ("row 12 of 512").
    const uint8_t* take(size_t n, const char* where = "the header")
    {
        if (n > left())
            truncated(where);
        const uint8_t* p = m_bytes.data() + m_pos;
        m_pos += n;
        return p;
    }
    uint8_t u8(const char* where = "the header") { return *take(1, where); }
    uint32_t le(int bytes, const char* where = "the header")
    {
        const uint8_t* p = take(size_t(bytes), where);
        uint32_t v = 0;
        for (int i = bytes - 1; i >= 0; --i)
            v = v << 8 | p[i];
        return v;
    }
    uint32_t be(int bytes, const char* where = "the header")
    {
        const uint8_t* p = take(size_t(bytes), where);
        uint32_t v = 0;
        for (int i = 0; i < bytes; ++i)
            v = v << 8 | p[i];
        return v;
    }

    [[noreturn]] void truncated(const char* where) const
    {
        throw Error(m_path + ": truncated: the file ends at byte " + std::to_string(m_bytes.size()) + ", in " + where);
    }
    // For layouts whose size the header fixes: checked before decoding.
    void require_end(uint64_t end, const std::string& what) const
    {
        if (end > m_bytes.size())
            throw Error(m_path + ": truncated: the file has " + std::to_string(m_bytes.size()) + " bytes, " + what +
                        " end at byte " + std::to_string(end));
    }
    [[noreturn]] void corrupt(const std::string& what) const { throw Error(m_path + ": corrupt: " + what); }

private:
    std::string m_path;
    std::vector<uint8_t> m_bytes;
    size_t m_pos = 0;
};

}  // namespace mip::detail
