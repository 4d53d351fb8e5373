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

std::string reason_text(const std::error_code& ec)
{
    std::string text = ec.message();
    if (!text.empty() && text[0] >= 'A' && text[0] <= 'Z' && !(text.size() > 1 && text[1] >= 'A' && text[1] <= 'Z'))
        text[0] = char(text[0] - 'A' + 'a');
    return text;
}

void prepare_output_directory(const std::string& path)
{
    namespace fs = std::filesystem;
    const fs::path parent = fs::path(path).parent_path();
    const fs::path dir = parent.empty() ? fs::path(".") : parent;
    std::error_code ec;
    const fs::file_status st = fs::status(dir, ec);
    if (ec && ec != std::errc::no_such_file_or_directory)
        throw Error(path + ": cannot write: " + reason_text(ec));
    if (!fs::exists(st)) {
        fs::create_directories(dir, ec);
        if (ec)
            throw Error(path + ": cannot create the directory " + dir.string() + ": " + reason_text(ec));
    } else if (!fs::is_directory(st)) {
        throw Error(path + ": cannot write: " + dir.string() + " is not a directory");
    }
    if (access(dir.c_str(), W_OK | X_OK) != 0)
        throw Error(path + ": cannot write: " + reason_text(std::error_code(errno, std::generic_category())));
    if (fs::is_directory(fs::status(path, ec)))
        throw Error(path + ": cannot write: is a directory");
}

void remove_quietly(const std::string& path)
{
    std::error_code ec;
    std::filesystem::remove(path, ec);
}

}  // namespace mip::detail
