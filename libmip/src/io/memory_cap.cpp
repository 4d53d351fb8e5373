// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/io/memory_cap.h"

#include "mip/core/error.h"

#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace mip {

std::optional<int64_t> parse_byte_size(std::string_view text)
{
    const std::string s(text);
    if (s.empty() || !(std::isdigit(static_cast<unsigned char>(s[0])) || s[0] == '.'))
        return std::nullopt;
    char* end = nullptr;
    const double number = std::strtod(s.c_str(), &end);
    std::string unit(end);
    if (unit.size() >= 2 && unit.substr(unit.size() - 2) == "iB")
        unit.resize(unit.size() - 2);
    else if (!unit.empty() && unit.back() == 'B')
        unit.pop_back();
    double scale = 1;
    if (!unit.empty()) {
        const size_t power = std::string("KMGTP").find(char(std::toupper(static_cast<unsigned char>(unit[0]))));
        if (unit.size() != 1 || power == std::string::npos)
            return std::nullopt;
        scale = std::ldexp(1.0, 10 * int(power + 1));
    }
    const double bytes = std::floor(number * scale);
    if (!std::isfinite(bytes) || bytes < 1 || bytes > 9.0e18)
        return std::nullopt;
    return int64_t(bytes);
}

std::string byte_size_text(int64_t bytes)
{
    if (bytes < 1024)
        return std::to_string(bytes) + " bytes";
    static const char* names[] = {"KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
    double v = double(bytes);
    int unit = -1;
    while (v >= 1024 && unit < 5) {
        v /= 1024;
        ++unit;
    }
    char text[32];
    const bool whole = v == std::floor(v) || v >= 10;
    std::snprintf(text, sizeof text, whole ? "%.0f %s" : "%.1f %s", v, names[unit]);
    return text;
}

int64_t default_memory_cap()
{
    if (const char* env = std::getenv(memory_cap_variable); env && *env) {
        if (const std::optional<int64_t> bytes = parse_byte_size(env))
            return *bytes;
        throw UsageError(std::string(memory_cap_variable) + ": not a size: '" + env + "' (such as 8G or 512M)");
    }
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    if (pages <= 0 || page <= 0)
        return int64_t(4) << 30;
    return int64_t(pages) * int64_t(page) / 4;
}

std::string memory_cap_help()
{
    return "Refuse an image larger than SIZE at float (width x height x channels x 4 bytes), checked from its "
           "header, such as 8G or 512M (default: $MIPKIT_MAX_MEMORY, else a quarter of physical memory)";
}

int64_t memory_cap(int64_t requested)
{
    return requested > 0 ? requested : default_memory_cap();
}

void check_memory_cap(const std::string& path, int64_t width, int64_t height, int64_t channels, int64_t cap)
{
    const double bytes = double(width) * double(height) * double(channels) * 4.0;
    if (cap <= 0 || bytes <= double(cap))
        return;
    std::string size = bytes < 9.0e18 ? byte_size_text(int64_t(bytes)) : "more than 8 EiB", limit = byte_size_text(cap);
    if (size == limit) {
        size = std::to_string(int64_t(bytes)) + " bytes";
        limit = std::to_string(cap) + " bytes";
    }
    throw Error(path + ": " + std::to_string(width) + "x" + std::to_string(height) + " with " +
                std::to_string(channels) + " channels is " + size + " at float, more than the memory cap of " + limit +
                " (raise it with --max-memory or " + memory_cap_variable + ")");
}

}  // namespace mip
