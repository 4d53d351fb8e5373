// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "core/temp_file.h"

#include "mip/core/error.h"

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <system_error>
#include <unistd.h>
#include <vector>

namespace mip::detail {

std::string sibling_temp_path(const std::string& path)
{
    namespace fs = std::filesystem;
    static std::atomic<unsigned> counter{0};
    const fs::path p(path);
    const std::string name = "." + p.filename().string() + ".mipkit-" + std::to_string(getpid()) + "-" +
                             std::to_string(counter++) + ".tmp";
    return (p.parent_path() / name).string();
}

bool is_sibling_temp_of(const std::string& name, const std::string& path)
{
    const std::string prefix = "." + std::filesystem::path(path).filename().string() + ".mipkit-";
    const std::string suffix = ".tmp";
    return name.size() > prefix.size() + suffix.size() && name.compare(0, prefix.size(), prefix) == 0 &&
           name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string private_temp_file(const std::string& suffix)
{
    const char* dir = std::getenv("TMPDIR");
    std::string pattern = std::string(dir && *dir ? dir : "/tmp") + "/mipkit-XXXXXX" + suffix;
    std::vector<char> buf(pattern.begin(), pattern.end());
    buf.push_back('\0');
    const int fd = mkstemps(buf.data(), int(suffix.size()));
    if (fd < 0)
        throw Error(pattern + ": cannot create a temporary file: " + std::strerror(errno));
    close(fd);
    return buf.data();
}

void commit_temp(const std::string& temp, const std::string& path)
{
    std::error_code ec;
    std::filesystem::rename(temp, path, ec);
    if (ec) {
        remove_quietly(temp);
        throw Error(path + ": cannot move the finished file into place: " + ec.message());
    }
}

void remove_quietly(const std::string& path)
{
    std::error_code ec;
    std::filesystem::remove(path, ec);
}

}  // namespace mip::detail
