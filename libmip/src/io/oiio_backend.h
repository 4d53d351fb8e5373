// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// What libmip does through OpenImageIO, behind one interface implemented in a
// module (mip_oiio.so, src/oiio_module.cpp) that is loaded on first use.
//
// Linking libOpenImageIO costs a process a quarter of a second before main:
// Debian's library pulls in some 260 shared libraries, and the dynamic loader
// relocates each of them (bench/limits.sh measures it). mkmip and resample read and
// write TIFF, PNG and OpenEXR with those codecs directly (direct_read.h and the
// writers) and load the module only for other formats, for files the direct
// readers decline, and to report errors in OIIO's words.

#include "io/plain_image.h"
#include "io/loaded_image.h"

#include <string>
#include <vector>

namespace mip::detail {

class OiioBackend {
public:
    virtual ~OiioBackend() = default;
    // As mip::read_image for a file that exists and is not empty (check_readable
    // has run); throws mip::Error("PATH: ...").
    virtual LoadedImage read_image(const std::string& path, const ReadOptions& options) const = 0;
    // As mip::read_texture_header.
    virtual TextureHeader read_texture_header(const std::string& path) const = 0;
    // The value of an attribute, or of KEY=VALUE in the ImageDescription; "" when
    // absent or the file cannot be read.
    virtual std::string read_recorded(const std::string& path, const std::string& key) const = 0;
    // Writes `pixels` (encoded, interleaved) to `path`; returns "" or the reason it
    // could not ("unknown format" included).
    virtual std::string write_image(const std::string& path, const PlainImageSpec& spec,
                                    const unsigned char* pixels) const = 0;
};

// The module, loaded once per process (thread-safe). Throws mip::Error naming
// the places it looked when it cannot be loaded.
const OiioBackend& oiio_backend();

}  // namespace mip::detail

// The module's one exported symbol; its name carries the interface version.
extern "C" const mip::detail::OiioBackend* mip_oiio_backend_v1();
