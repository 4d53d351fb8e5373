// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// A look at an OpenEXR file's headers before OpenEXR reads them: OpenEXR
// allocates each attribute's value at the size the file claims, so a 2 KB
// file claiming a 1.7 GB attribute made it allocate 1.7 GB before finding the
// file short. Called by every path that hands a file to OpenEXR (mipkit's
// reader, and the OIIO module's reads of headers and tiles).

#include <string>

namespace mip::detail {

// Throws mip::Error("PATH: ...") when an attribute of a header runs past the
// end of the file, or a header is malformed. Files that are not OpenEXR pass.
void check_exr_headers(const std::string& path);

}  // namespace mip::detail
