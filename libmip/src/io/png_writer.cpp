// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "io/png_writer.h"

#include "io/png_errors.h"

#include <png.h>

#include <algorithm>
#include <csetjmp>
#include <cstdio>
#include <vector>

namespace mip::detail {

namespace {

// Every libpng call that can fail, in one function holding nothing to destroy.
bool write_rows(png_structp png, png_infop info, const PlainImageSpec& spec, png_bytepp rows, int color_type)
{
    if (setjmp(png_jmpbuf(png)))
        return false;
    png_set_IHDR(png, info, png_uint_32(spec.width), png_uint_32(spec.height),
                 spec.data_type == PixelType::UInt16 ? 16 : 8, color_type, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_ABSOLUTE);
    png_write_info(png, info);
    if (spec.data_type == PixelType::UInt16)
        png_set_swap(png);  // samples are in the machine's order, PNG's are big-endian
    // A band at a time, as the rows arrive (the same stream as png_write_image).
    constexpr int64_t band = 64;
    for (int64_t y = 0; y < spec.height; y += band) {
        const int64_t n = std::min(band, spec.height - y);
        if (!spec.ready(y + n))
            return false;
        png_write_rows(png, rows + y, png_uint_32(n));
    }
    png_write_end(png, nullptr);
    return true;
}

}  // namespace

std::optional<std::string> write_png_image(const std::string& path, const PlainImageSpec& spec,
                                           const unsigned char* pixels)
{
    static const int color_types[] = {PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA, PNG_COLOR_TYPE_RGB,
                                      PNG_COLOR_TYPE_RGB_ALPHA};
    const bool alpha_last = spec.alpha_channel < 0 || spec.alpha_channel == spec.channels - 1;
    const bool alpha_expected = spec.channels == 2 || spec.channels == 4;
    if (spec.colorspace_tag != "sRGB" || spec.channels < 1 || spec.channels > 4 || !alpha_last ||
        (spec.alpha_channel >= 0) != alpha_expected ||
        (spec.data_type != PixelType::UInt8 && spec.data_type != PixelType::UInt16))
        return std::nullopt;
    std::FILE* file = std::fopen(path.c_str(), "wb");
    if (!file)
        return std::string("cannot create the file");
    char error[png_error_size] = {};
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, error, png_jump_on_error, png_ignore_warning);
    png_infop header = png ? png_create_info_struct(png) : nullptr;
    bool ok = png && header;
    if (ok) {
        png_init_io(png, file);
        const size_t row_bytes = size_t(spec.width) * size_t(spec.channels) * info(spec.data_type).bytes;
        std::vector<png_bytep> rows(size_t(spec.height));
        for (size_t y = 0; y < rows.size(); ++y)
            rows[y] = const_cast<png_bytep>(pixels) + y * row_bytes;
        ok = write_rows(png, header, spec, rows.data(), color_types[spec.channels - 1]);
    }
    png_destroy_write_struct(&png, header ? &header : nullptr);
    ok = std::fclose(file) == 0 && ok;
    if (!ok)
        return std::string(error[0] ? error : "cannot write");
    return std::string();
}

}  // namespace mip::detail
