// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Whether a TIFF or OpenEXR file holds everything its tables name, read from
// the tables alone (nothing decoded): for TIFF, every directory the chain
// names, every entry's value and every strip or tile (its offset and byte
// count); for OpenEXR, every chunk of every part (scanline blocks; tiles of
// every level), its offset and the byte count its chunk header gives. A file
// cut anywhere in its pixels, or in a later level or directory, is refused
// before its header is trusted (mipmem, texstrip) or its first level is
// read (mkmip, resample): libtiff would silently drop a tag whose value is
// past the end, and a MIP-mapped file cut after level 0 still reads level 0.

#include <string>

namespace mip::detail {

// Throws mip::Error("PATH: truncated: ...") for anything past the file's end,
// ("PATH: corrupt: ...") for tables that cannot be read. Files of other
// formats are not checked here.
void check_stored_extent(const std::string& path);

}  // namespace mip::detail
