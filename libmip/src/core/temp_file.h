// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Temporary files for all-or-nothing output: write under a temporary name, then
// rename into place (same directory, so the rename is atomic) or stream out.

#include <string>
#include <system_error>

namespace mip::detail {

// ".NAME.mipkit-PID-N.tmp" beside path.
std::string sibling_temp_path(const std::string& path);

// Whether a file name is one sibling_temp_path gives for path (by any process).
bool is_sibling_temp_of(const std::string& name, const std::string& path);

// A new empty file in $TMPDIR (or /tmp) ending in suffix; throws mip::Error.
std::string private_temp_file(const std::string& suffix);

// Moves temp onto path; on failure removes temp and throws mip::Error naming path.
void commit_temp(const std::string& temp, const std::string& path);

// Makes ready the directory an output file goes to: creates it (parents too)
// when missing and checks that this process may create files in it. Throws
// mip::Error "PATH: cannot write: REASON" or "PATH: cannot create the
// directory DIR: REASON", naming the output, never a temporary.
void prepare_output_directory(const std::string& path);

// An OS error's reason as mipkit's messages give it: "permission denied".
std::string reason_text(const std::error_code& ec);

// Removes the file if it exists; never throws.
void remove_quietly(const std::string& path);

}  // namespace mip::detail
