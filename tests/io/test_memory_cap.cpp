// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/core/error.h"
#include "mip/io/memory_cap.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <string>

using namespace mip;

TEST(MemoryCap, SizesParseInBinaryUnits)
{
    EXPECT_EQ(parse_byte_size("1000000"), 1000000);
    EXPECT_EQ(parse_byte_size("64K"), 65536);
    EXPECT_EQ(parse_byte_size("512M"), int64_t(512) << 20);
    EXPECT_EQ(parse_byte_size("8G"), int64_t(8) << 30);
    EXPECT_EQ(parse_byte_size("8g"), int64_t(8) << 30);
    EXPECT_EQ(parse_byte_size("8GB"), int64_t(8) << 30);
    EXPECT_EQ(parse_byte_size("8GiB"), int64_t(8) << 30);
    EXPECT_EQ(parse_byte_size("1.5T"), int64_t(3) << 39);
    EXPECT_EQ(parse_byte_size("2P"), int64_t(2) << 50);
    for (const char* bad : {"", "0", "-1G", "G", "12x", "8 G", "8GG", "1e30", "nan", "inf", "0.0001"})
        EXPECT_FALSE(parse_byte_size(bad)) << bad;
}

TEST(MemoryCap, SizesPrintInBinaryUnits)
{
    EXPECT_EQ(byte_size_text(1023), "1023 bytes");
    EXPECT_EQ(byte_size_text(1024), "1 KiB");
    EXPECT_EQ(byte_size_text(1536), "1.5 KiB");
    EXPECT_EQ(byte_size_text(int64_t(20000) * 20000 * 3 * 4), "4.5 GiB");
    EXPECT_EQ(byte_size_text(int64_t(112) << 30), "112 GiB");
}

// Set, the variable is the default cap; unset, a quarter of physical memory;
// not a size, a usage error naming it.
TEST(MemoryCap, DefaultComesFromTheEnvironmentOrTheMachine)
{
    const char* before = std::getenv(memory_cap_variable);
    const std::string saved = before ? before : "";
    setenv(memory_cap_variable, "3M", 1);
    EXPECT_EQ(default_memory_cap(), 3 << 20);
    EXPECT_EQ(memory_cap(0), 3 << 20);
    EXPECT_EQ(memory_cap(5), 5);
    setenv(memory_cap_variable, "lots", 1);
    try {
        default_memory_cap();
        ADD_FAILURE() << "no usage error";
    } catch (const UsageError& e) {
        EXPECT_EQ(std::string(e.what()), "MIPKIT_MAX_MEMORY: not a size: 'lots' (such as 8G or 512M)");
    }
    unsetenv(memory_cap_variable);
    EXPECT_EQ(default_memory_cap(), int64_t(sysconf(_SC_PHYS_PAGES)) * sysconf(_SC_PAGESIZE) / 4);
    if (before)
        setenv(memory_cap_variable, saved.c_str(), 1);
}

TEST(MemoryCap, CheckNamesBothSizesAndTheWayToRaiseIt)
{
    EXPECT_NO_THROW(check_memory_cap("a.png", 100, 100, 4, 160000));
    EXPECT_NO_THROW(check_memory_cap("a.png", int64_t(1) << 40, int64_t(1) << 40, 4, 0));
    try {
        check_memory_cap("a.png", 20000, 20000, 3, int64_t(1) << 30);
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), "a.png: 20000x20000 with 3 channels is 4.5 GiB at float, more than the "
                                         "memory cap of 1 GiB (raise it with --max-memory or MIPKIT_MAX_MEMORY)");
    }
    // Past int64: still a size, not an overflow.
    try {
        check_memory_cap("b.exr", int64_t(1) << 40, int64_t(1) << 40, 4, int64_t(1) << 30);
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("is more than 8 EiB at float"), std::string::npos) << e.what();
    }
}
