// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

#include <string>

namespace mip {

// Writes text to path all or nothing: under a temporary name beside it, renamed
// into place when complete. Throws mip::Error("PATH: cannot write ...").
void write_text_file(const std::string& path, const std::string& text, const std::string& what = "file");

}  // namespace mip
