// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "internal/png_reader.h"

#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <vector>

namespace mip::detail {

namespace {

struct PngHeader {
    int64_t width = 0, height = 0;
    int channels = 0;
    int bytes = 1;  // per sample after the expansions
    bool colour_chunks = false;  // gAMA, cHRM or iCCP
    bool srgb = false;
};

// libpng reports errors by longjmp: the calls that can fail live in these two
// functions, which hold nothing that needs destroying.
void ignore_warning(png_structp, png_const_charp) {}
void jump_on_error(png_structp png, png_const_charp) { png_longjmp(png, 1); }

bool read_header(png_structp png, png_infop info, PngHeader& h)
{
    if (setjmp(png_jmpbuf(png)))
        return false;
    png_read_info(png, info);
    const png_uint_32 w = png_get_image_width(png, info), ht = png_get_image_height(png, info);
    const int depth = png_get_bit_depth(png, info);
    const int type = png_get_color_type(png, info);
    // OIIO's expansions: palette to RGB, tRNS to alpha, low-bit grey to 8 bits;
    // 16-bit samples in the machine's byte order.
    if (type == PNG_COLOR_TYPE_PALETTE)
        png_set_palette_to_rgb(png);
    if (type == PNG_COLOR_TYPE_GRAY && depth < 8)
        png_set_expand_gray_1_2_4_to_8(png);
    if (png_get_valid(png, info, PNG_INFO_tRNS))
        png_set_tRNS_to_alpha(png);
    if (depth == 16)
        png_set_swap(png);
    png_set_interlace_handling(png);
    png_read_update_info(png, info);
    h.width = w;
    h.height = ht;
    h.channels = png_get_channels(png, info);
    h.bytes = png_get_bit_depth(png, info) == 16 ? 2 : 1;
    h.srgb = png_get_valid(png, info, PNG_INFO_sRGB) != 0;
    h.colour_chunks = png_get_valid(png, info, PNG_INFO_gAMA | PNG_INFO_cHRM | PNG_INFO_iCCP) != 0;
    return png_get_rowbytes(png, info) == size_t(w) * size_t(h.channels) * size_t(h.bytes);
}

bool read_rows(png_structp png, png_infop info, png_bytepp rows)
{
    if (setjmp(png_jmpbuf(png)))
        return false;
    png_read_image(png, rows);
    png_read_end(png, info);
    return true;
}

struct File {
    std::FILE* f;
    ~File()
    {
        if (f)
            std::fclose(f);
    }
};

struct Reader {
    png_structp png = nullptr;
    png_infop info = nullptr;
    ~Reader() { png_destroy_read_struct(&png, info ? &info : nullptr, nullptr); }
};

}  // namespace

std::optional<LoadedImage> read_png(const std::string& path, const ReadOptions& options)
{
    if (!options.keep_stored)
        return std::nullopt;
    const File file{std::fopen(path.c_str(), "rb")};
    if (!file.f)
        return std::nullopt;
    png_byte signature[8];
    if (std::fread(signature, 1, 8, file.f) != 8 || png_sig_cmp(signature, 0, 8) != 0)
        return std::nullopt;
    Reader r;
    r.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, jump_on_error, ignore_warning);
    if (!r.png)
        return std::nullopt;
    r.info = png_create_info_struct(r.png);
    if (!r.info)
        return std::nullopt;
    png_init_io(r.png, file.f);
    png_set_sig_bytes(r.png, 8);
    PngHeader h;
    if (!read_header(r.png, r.info, h) || h.width <= 0 || h.height <= 0 || h.channels < 1 || h.channels > 4 ||
        (h.colour_chunks && !h.srgb))
        return std::nullopt;

    LoadedImage out;
    out.stored_type = h.bytes == 2 ? PixelType::UInt16 : PixelType::UInt8;
    out.width = h.width;
    out.height = h.height;
    out.channels = h.channels;
    out.colorspace_tag = "sRGB";
    out.format_name = "png";
    out.alpha_channel = h.channels == 2 || h.channels == 4 ? h.channels - 1 : -1;
    out.alpha_associated = false;
    static const std::vector<std::string> names[] = {{"Y"}, {"Y", "A"}, {"R", "G", "B"}, {"R", "G", "B", "A"}};
    out.channel_names = names[h.channels - 1];
    const size_t row_bytes = size_t(h.width) * size_t(h.channels) * size_t(h.bytes);
    out.stored.resize(row_bytes * size_t(h.height));
    std::vector<png_bytep> rows(size_t(h.height));
    for (size_t y = 0; y < rows.size(); ++y)
        rows[y] = out.stored.data() + y * row_bytes;
    if (!read_rows(r.png, r.info, rows.data()))
        return std::nullopt;
    return out;
}

}  // namespace mip::detail
