// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace fuzz {

// Writes the bytes to scratch_dir()/name (a .dds or .ktx2) and reads the
// file every way the tools do: the header alone (mipmem: every level's place
// within the file), the whole texture under a 64 MiB cap (every level the
// size its format says, each decoded), and texstrip's tile cache (a bounded
// number of tiles of every level). Each either fails by the error contract
// or agrees with the others.
void read_blocks(const std::string& name, const uint8_t* data, size_t size);

}  // namespace fuzz
