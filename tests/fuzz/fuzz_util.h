// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// What the fuzz targets share: a private scratch folder for the files they
// hand to path-based readers, the error contract every target checks, and a
// reader of choices from the fuzz bytes.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace mip {
class ColorConfig;
}

namespace fuzz {

// A folder of this process's own in /dev/shm (else /tmp), removed at exit.
const std::string& scratch_dir();
// Writes the bytes to scratch_dir()/name and returns the path.
std::string put(const std::string& name, const uint8_t* data, size_t size);
// The built-in colour configuration, loaded once.
const mip::ColorConfig& colors();

// Prints what broke and aborts: a finding for the fuzzer, a failure for the
// replay.
[[noreturn]] void fail(const std::string& what);
inline void check(bool ok, const std::string& what)
{
    if (!ok)
        fail(what);
}

// The one error contract: mip::Error whose message is one line starting with
// `name` and ": " (the file the job failed on), or mip::UsageError in one line
// for options the job cannot take. Runs f; returns whether it succeeded; any
// other exception, or an error message breaking the contract, is a finding.
template <class F>
bool clean(const std::string& name, F&& f);

// Choices taken from the fuzz bytes in order; zeros once they run out.
class Bytes {
public:
    Bytes(const uint8_t* data, size_t size) : m_data(data), m_size(size) {}
    uint8_t byte() { return m_pos < m_size ? m_data[m_pos++] : 0; }
    // 0 .. n-1
    uint32_t pick(uint32_t n)
    {
        const uint32_t v = uint32_t(byte()) | uint32_t(byte()) << 8;
        return n ? v % n : 0;
    }
    bool flag() { return byte() & 1; }
    float any_float()
    {
        uint32_t bits = 0;
        for (int i = 0; i < 4; ++i)
            bits |= uint32_t(byte()) << (8 * i);
        float f;
        std::memcpy(&f, &bits, sizeof f);
        return f;
    }
    // A pixel value: mostly ordinary, sometimes an extreme (NaN, +-Inf,
    // denormals, +-65504, 1e30, any bit pattern).
    float value();
    size_t left() const { return m_size - m_pos; }

private:
    const uint8_t* m_data;
    size_t m_size;
    size_t m_pos = 0;
};

bool message_keeps_contract(const std::string& name, const std::string& what);

}  // namespace fuzz

#include "mip/core/error.h"

#include <exception>

template <class F>
bool fuzz::clean(const std::string& name, F&& f)
{
    try {
        f();
        return true;
    } catch (const mip::UsageError& e) {
        // Options the job cannot take: the tool prints "tool: message".
        const std::string what = e.what();
        if (what.empty() || what.find('\n') != std::string::npos)
            fail("usage error message not one line: " + what);
        return false;
    } catch (const mip::Error& e) {
        if (!message_keeps_contract(name, e.what()))
            fail("error message breaks the contract (one line, \"" + name + ": ...\"): " + e.what());
        return false;
    } catch (const std::exception& e) {
        fail(std::string("an exception other than mip::Error escaped: ") + e.what());
    }
}
