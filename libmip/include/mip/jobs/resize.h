// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// The resample tool's job as a library call: read (image_io) -> decode to linear
// and premultiply (color) -> resample with a kernel, point sampling or
// supersampling (resample) -> clamp colour after negative lobes -> restore the
// input's alpha convention -> encode and write (image_io). Colour handling is
// mkmip's: same decode, same premultiplication in linear light, same rounding.

#include "mip/color/color.h"
#include "mip/core/image.h"
#include "mip/core/pixel_type.h"
#include "mip/io/image_io.h"
#include "mip/resample/resample.h"

#include <cstdint>
#include <optional>
#include <string>

namespace mip {

// The requested output size; exactly one way of giving it.
struct SizeRequest {
    int64_t width = 0;   // with height: exact size; alone: keep the aspect
    int64_t height = 0;  // alone: keep the aspect
    double scale_x = 0;  // with scale_y: output = round(input x scale)
    double scale_y = 0;
};

// Throws mip::UsageError for a size that is zero, negative, rounds to zero or is
// not representable.
std::pair<int64_t, int64_t> target_size(int64_t in_width, int64_t in_height, const SizeRequest& request);

struct ResizeOptions {
    std::string input;   // "-": standard input
    std::string output;  // "-": standard output (format required)
    SizeRequest size;
    ResampleOptions resample{FilterKind::Lanczos3};  // the resample tool's default filter
    std::string colorspace;   // of the input; empty: its tag, else by type
    std::string colorconfig;  // empty: $OCIO, else built-in
    std::optional<PixelType> data_type;  // empty: the input's, if the format stores it
    std::string format;       // output format name; empty: from the output's extension
    std::string compression;  // TIFF or OpenEXR compression; empty: the format's default
    // The cap on the input's and the output's size at float, in bytes
    // (mip/io/memory_cap.h); 0: MIPKIT_MAX_MEMORY, else a quarter of physical memory.
    int64_t max_memory = 0;
};

struct ResizeResult {
    int64_t in_width = 0, in_height = 0, out_width = 0, out_height = 0;
    int channels = 0;
    PixelType data_type = PixelType::UInt8;
    std::string colorspace;
    uint64_t clamped = 0;  // values clamped into range after filtering
};

// The resampling step alone, on linear premultiplied pixels: resample, then (unless
// `data`) clamp colour to >= 0 and alpha to [0, 1]. Returns the clamped count.
uint64_t resample_linear(ConstImageView linear, ImageView out, int alpha_channel, bool data,
                         const ResampleOptions& options);

// The resampling job on an image already decoded (load_linear, or values in
// memory): the output size from `size`, checked against the memory cap
// (max_memory as ResizeOptions has it), resampled and clamped as resize_file
// does, left linear and premultiplied (resize_file's values before encoding).
Image resample_image(const LinearImage& image, const SizeRequest& size, const ResampleOptions& options,
                     int64_t max_memory = 0);
// The same for values in memory (decode_linear's), read in place when
// decoding would leave them as they are (decodes_to_itself): nothing copied.
Image resample_image(const PixelsInMemory& pixels, const ColorConfig& colors, const std::string& colorspace,
                     const SizeRequest& size, const ResampleOptions& options, int64_t max_memory = 0);

ResizeResult resize_file(const ResizeOptions& options);

}  // namespace mip
