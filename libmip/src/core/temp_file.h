// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Temporary files for all-or-nothing output: write under a temporary name, then
// rename into place (same directory, so the rename is atomic) or stream out.

#include <string>

namespace mip::detail {

// ".NAME.mipkit-PID-N.tmp" beside path.
std::string sibling_temp_path(const std::string& path);

// Whether a file name is one sibling_temp_path gives for path (by any process).
bool is_sibling_temp_of(const std::string& name, const std::string& path);

// A new empty file in $TMPDIR (or /tmp) ending in suffix; throws mip::Error.
std::string private_temp_file(const std::string& suffix);

// Moves temp onto path; on failure removes temp and throws mip::Error naming path.
void commit_temp(const std::string& temp, const std::string& path);

// Removes the file if it exists; never throws.
void remove_quietly(const std::string& path);

}  // namespace mip::detail
