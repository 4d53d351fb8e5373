// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "io/tiff_deflate.h"

#include <libdeflate.h>

#include <memory>
#include <new>

namespace mip::detail {

namespace {

// libdeflate level 4: blocks the size of maketx's zlib level 6 in less time
// than libdeflate's level 6 (the measurements: bench/README.md).
constexpr int deflate_level = 4;

// TIFF's horizontal predictor: each sample minus the same channel of the pixel
// before it in the row, modulo the sample size. Into a separate buffer, so the
// loop vectorises (in place it would have to run backwards, one sample at a time).
template <class T>
void horizontal_difference(const T* __restrict block, T* __restrict out, int64_t width, int64_t rows, int channels)
{
    for (int64_t y = 0; y < rows; ++y) {
        const T* row = block + y * width * channels;
        T* o = out + y * width * channels;
        for (int64_t i = 0; i < channels; ++i)
            o[i] = row[i];
        for (int64_t i = channels; i < width * channels; ++i)
            o[i] = T(row[i] - row[i - channels]);
    }
}

// Each thread's own compressor (libdeflate's are not shared between threads).
libdeflate_compressor* thread_compressor()
{
    struct Free {
        void operator()(libdeflate_compressor* c) const { libdeflate_free_compressor(c); }
    };
    thread_local std::unique_ptr<libdeflate_compressor, Free> compressor(libdeflate_alloc_compressor(deflate_level));
    return compressor.get();
}

}  // namespace

bool deflate_block(const unsigned char* pixels, int64_t width, int64_t rows, int channels, PixelType type,
                   ByteBuffer& out)
{
    const size_t bytes = size_t(width) * size_t(rows) * size_t(channels) * info(type).bytes;
    // The predicted block, in a buffer each compressing thread keeps.
    thread_local ByteBuffer predicted;
    const unsigned char* in = pixels;
    if (type == PixelType::UInt8 || type == PixelType::UInt16) {
        predicted.resize(bytes);
        if (type == PixelType::UInt8)
            horizontal_difference(pixels, predicted.data(), width, rows, channels);
        else
            horizontal_difference(reinterpret_cast<const uint16_t*>(pixels),
                                  reinterpret_cast<uint16_t*>(predicted.data()), width, rows, channels);
        in = predicted.data();
    }
    return zlib_block(in, bytes, out);
}

bool zlib_block(const unsigned char* data, size_t bytes, ByteBuffer& out)
{
    out.resize(libdeflate_zlib_compress_bound(nullptr, bytes));
    libdeflate_compressor* compressor = thread_compressor();
    if (!compressor)
        throw std::bad_alloc();
    const size_t n = libdeflate_zlib_compress(compressor, data, bytes, out.data(), out.size());
    out.resize(n);
    return n != 0;
}

}  // namespace mip::detail
