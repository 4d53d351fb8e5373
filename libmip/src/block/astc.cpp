// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "block/astc.h"

#include "mip/core/error.h"

#include <astcenc.h>

#include <algorithm>
#include <map>
#include <memory>
#include <tuple>
#include <vector>

namespace mip::detail {

namespace {

struct ContextFree {
    void operator()(astcenc_context* c) const { astcenc_context_free(c); }
};
using Context = std::unique_ptr<astcenc_context, ContextFree>;

// This thread's context for the settings, made once.
astcenc_context* context(BlockFormat format, int effort, bool srgb)
{
    thread_local std::map<std::tuple<BlockFormat, int, bool>, Context> contexts;
    Context& c = contexts[{format, effort, srgb}];
    if (!c) {
        astcenc_config config{};
        const BlockFormatInfo& f = info(format);
        astcenc_error e = astcenc_config_init(srgb ? ASTCENC_PRF_LDR_SRGB : ASTCENC_PRF_LDR,
                                              unsigned(f.block_width), unsigned(f.block_height), 1,
                                              float(effort), 0, &config);
        astcenc_context* made = nullptr;
        if (e == ASTCENC_SUCCESS)
            e = astcenc_context_alloc(&config, 1, &made);
        if (e != ASTCENC_SUCCESS)
            throw Error(std::string("astcenc: ") + astcenc_get_error_string(e));
        c.reset(made);
    }
    return c.get();
}

// The texels as astcenc takes them: one packed RGBA slice.
astcenc_image image_of(uint8_t* packed, int64_t cols, int64_t rows, void** slice)
{
    *slice = packed;
    return astcenc_image{unsigned(cols), unsigned(rows), 1, ASTCENC_TYPE_U8, slice};
}

constexpr astcenc_swizzle rgba{ASTCENC_SWZ_R, ASTCENC_SWZ_G, ASTCENC_SWZ_B, ASTCENC_SWZ_A};

}  // namespace

void encode_astc(BlockFormat format, const uint8_t* texels, int64_t cols, int64_t rows, int64_t row_stride,
                 int effort, uint8_t* out, bool srgb)
{
    thread_local std::vector<uint8_t> packed;
    packed.resize(size_t(cols * rows * 4));
    for (int64_t y = 0; y < rows; ++y)
        std::copy_n(texels + y * row_stride, size_t(cols * 4), packed.data() + y * cols * 4);
    void* slice = nullptr;
    astcenc_image image = image_of(packed.data(), cols, rows, &slice);
    astcenc_context* c = context(format, effort, srgb);
    const size_t bytes = size_t(block_level_bytes(format, cols, rows));
    astcenc_error e = astcenc_compress_image(c, &image, &rgba, out, bytes, 0);
    astcenc_compress_reset(c);
    if (e != ASTCENC_SUCCESS)
        throw Error(std::string("astcenc: ") + astcenc_get_error_string(e));
}

void decode_astc(BlockFormat format, const uint8_t* blocks, int64_t cols, int64_t rows, int64_t row_stride,
                 uint8_t* texels, bool srgb)
{
    thread_local std::vector<uint8_t> packed;
    packed.resize(size_t(cols * rows * 4));
    void* slice = nullptr;
    astcenc_image image = image_of(packed.data(), cols, rows, &slice);
    astcenc_context* c = context(format, 0, srgb);
    const size_t bytes = size_t(block_level_bytes(format, cols, rows));
    astcenc_error e = astcenc_decompress_image(c, blocks, bytes, &image, &rgba, 0);
    astcenc_decompress_reset(c);
    if (e != ASTCENC_SUCCESS)
        throw Error(std::string("astcenc: ") + astcenc_get_error_string(e));
    for (int64_t y = 0; y < rows; ++y)
        std::copy_n(packed.data() + y * cols * 4, size_t(cols * 4), texels + y * row_stride);
}

}  // namespace mip::detail
