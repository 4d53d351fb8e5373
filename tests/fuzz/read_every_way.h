// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace fuzz {

// Writes the bytes to scratch_dir()/name and reads the file every way the
// tools do: as float (when float_read: mipkit's readers leave a float read of
// 8- and 16-bit PNG to OpenImageIO, which no tool asks for); keeping the stored values, with the content hash; lazily
// (a strip TIFF's rows read as asked for); in the background (a PNG decoding
// on its own thread), each decoded to linear rows a band at a time. Each read
// either fails by the error contract or yields a consistent image whose
// decoded values are finite where non-finite ones are replaced.
void read_every_way(const std::string& name, const uint8_t* data, size_t size, bool float_read = true);

// The same for mipkit's own decoders alone (detail::read_direct): what they
// decline is not read (OpenImageIO's readers are the oiio target's).
void read_direct_only(const std::string& name, const uint8_t* data, size_t size);

}  // namespace fuzz
