// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/core/text_file.h"

#include "core/temp_file.h"
#include "mip/core/error.h"

#include <fstream>

namespace mip {

void write_text_file(const std::string& path, const std::string& text, const std::string& what)
{
    const std::string temp = detail::sibling_temp_path(path);
    {
        std::ofstream out(temp, std::ios::binary);
        out << text;
        out.flush();
        if (!out) {
            detail::remove_quietly(temp);
            throw Error(path + ": cannot write the " + what);
        }
    }
    detail::commit_temp(temp, path);
}

}  // namespace mip
