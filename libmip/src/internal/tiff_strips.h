// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Reading a strip TIFF's pixels with libtiff on several threads: each thread
// opens the file with its own libtiff handle and decodes its own strips
// (libtiff does the decompression and the predictor). OpenImageIO 2.4 decodes a
// TIFF's strips one after another, so a large zip-compressed input was the
// serial half of a mkmip job. Only the plain layouts are taken (8- or 16-bit
// unsigned samples, one plane, grey or RGB plus extra channels, top-left
// orientation, any compression libtiff decodes but JPEG); the bytes are those
// OpenImageIO would give.

#include <cstdint>
#include <string>

namespace mip::detail {

// Fills dst (width x height x channels samples of bytes_per_sample each,
// interleaved) and returns true, or returns false having decided the file is not
// one it handles or a strip did not decode (the caller then reads it through
// OpenImageIO, which reports the problem).
bool read_tiff_strips(const std::string& path, int64_t width, int64_t height, int channels, int bytes_per_sample,
                      unsigned char* dst, int threads);

}  // namespace mip::detail
