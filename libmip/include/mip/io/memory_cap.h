// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// The cap on what one job may allocate for its pixels, checked from a file's
// header before any pixel memory is taken (a few hundred bytes of PNG, TIFF or
// OpenEXR header can claim 60000x60000). The measure is the image at float:
// width x height x channels x 4 bytes, the working copy a texture is built
// from; a job's peak is between a third of that (a streamed 8-bit file) and
// about twice it (detection, normal maps, in-memory levels).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace mip {

// Where the cap can be raised, named in the error that refuses a file.
inline constexpr const char* memory_cap_variable = "MIPKIT_MAX_MEMORY";

// "8G", "512M", "64K", "1.5T", "1000000" (bytes), with an optional "B" or
// "iB" after the unit; the units are binary (1K = 1024). Empty for anything
// else, zero or negative.
std::optional<int64_t> parse_byte_size(std::string_view text);

// 4831838208 -> "4.5 GiB"; below 1 KiB, "N bytes".
std::string byte_size_text(int64_t bytes);

// MIPKIT_MAX_MEMORY when it is set; else a quarter of the machine's physical
// memory (6 GiB on a 24 GiB machine: a 20000x20000 RGB image at 4.5 GiB
// passes, RGBA at 6 GiB does not). Throws UsageError when the variable is set
// to something parse_byte_size refuses.
int64_t default_memory_cap();

// What --max-memory and max_memory do, for the tools' --help and the docstrings.
std::string memory_cap_help();

// `requested` when positive, else default_memory_cap().
int64_t memory_cap(int64_t requested);

// Throws mip::Error("PATH: WxH with C channels is N GiB at float, more than
// the memory cap of M GiB (...)") when the image would exceed `cap` bytes at
// float; a cap of 0 or less is none.
void check_memory_cap(const std::string& path, int64_t width, int64_t height, int64_t channels, int64_t cap);

}  // namespace mip
