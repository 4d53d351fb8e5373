// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "io/oiio_backend.h"

#include "mip/core/error.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace mip::detail {

namespace {

// Where the module may be: $MIPKIT_OIIO_MODULE alone when set; else, in
// order, beside the shared object this library is linked into when that is
// not the program (the Python package's extension, which has the module in
// its own directory), beside an installed program (its lib directory, found
// from the executable's own path, so an installed tree can move), the build
// tree this library was built in, the install prefix it was configured with.
std::vector<std::string> module_candidates()
{
    if (const char* env = std::getenv("MIPKIT_OIIO_MODULE"); env && *env)
        return {env};
    std::vector<std::string> paths;
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    Dl_info self{};
    if (dladdr(reinterpret_cast<void*>(&module_candidates), &self) && self.dli_fname && *self.dli_fname) {
        std::error_code object_ec;
        const std::filesystem::path object = std::filesystem::absolute(self.dli_fname, object_ec);
        if (!object_ec && object != exe)
            paths.push_back((object.parent_path() / "mip_oiio.so").string());
    }
    if (!ec)
        paths.push_back((exe.parent_path() / MIP_OIIO_MODULE_FROM_BINDIR).lexically_normal().string());
    paths.emplace_back(MIP_OIIO_MODULE_BUILD_PATH);
    paths.emplace_back(MIP_OIIO_MODULE_INSTALL_PATH);
    return paths;
}

const OiioBackend* load()
{
    std::string tried;
    for (const std::string& path : module_candidates()) {
        std::error_code ec;
        if (!std::filesystem::exists(path, ec)) {
            tried += (tried.empty() ? "" : "; ") + path + ": no such file";
            continue;
        }
        // Never unloaded: OIIO keeps threads and caches until exit.
        void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!handle) {
            const char* why = dlerror();
            tried += (tried.empty() ? "" : "; ") + std::string(why ? why : path);
            continue;
        }
        using Entry = const OiioBackend* (*)();
        if (auto entry = reinterpret_cast<Entry>(dlsym(handle, "mip_oiio_backend_v1")))
            return entry();
        tried += (tried.empty() ? "" : "; ") + path + ": not a mipkit OIIO module of this version";
    }
    throw Error("this file needs OpenImageIO, and mipkit's module for it cannot be loaded (" + tried +
                "; set MIPKIT_OIIO_MODULE to mip_oiio.so)");
}

}  // namespace

const OiioBackend& oiio_backend()
{
    static const OiioBackend* backend = load();
    return *backend;
}

}  // namespace mip::detail
