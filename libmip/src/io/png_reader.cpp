// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "io/png_reader.h"

#include "io/channel_names.h"
#include "mip/io/memory_cap.h"

#include "io/pending_rows.h"

#include "io/png_errors.h"

#include <png.h>

#include "mip/core/error.h"
#include "mip/core/parallel.h"

#include <atomic>
#include <condition_variable>
#include <csetjmp>
#include <cstdio>
#include <memory>
#include <mutex>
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

// libpng reports errors by longjmp (png_errors.h): the calls that can fail live
// in read_header and read_rows, which hold nothing that needs destroying.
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

// Every row in order, reporting progress every 16 rows, then the chunks after
// the image data; false on a libpng error or when told to stop.
using RowProgress = void (*)(void* user, int64_t rows);
bool read_rows(png_structp png, png_infop info, png_bytepp rows, int64_t count, RowProgress progress, void* user,
               const std::atomic<bool>* stop)
{
    if (setjmp(png_jmpbuf(png)))
        return false;
    if (!progress) {
        png_read_image(png, rows);
    } else {
        for (int64_t y = 0; y < count; ++y) {
            if (stop->load(std::memory_order_relaxed))
                return false;
            png_read_row(png, rows[y], nullptr);
            if (y % 16 == 15)
                progress(user, y + 1);
        }
    }
    png_read_end(png, info);
    return true;
}

// An open file and libpng's state for it, released together.
struct Reader {
    std::FILE* file = nullptr;
    png_structp png = nullptr;
    png_infop info = nullptr;
    char error[png_error_size] = {};
    Reader() = default;
    Reader(const Reader&) = delete;
    Reader& operator=(const Reader&) = delete;
    ~Reader()
    {
        if (png)
            png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
        if (file)
            std::fclose(file);
    }
};

// The rows of one file decoded on a thread of their own (ReadOptions::background).
class BackgroundRows final : public RowArrival {
public:
    BackgroundRows(std::unique_ptr<Reader> reader, std::vector<png_bytep> rows, std::string path)
        : m_reader(std::move(reader)), m_rows(std::move(rows)), m_path(std::move(path))
    {
        m_task = Task([this] {
            const bool ok = read_rows(m_reader->png, m_reader->info, m_rows.data(), int64_t(m_rows.size()),
                                      &BackgroundRows::progress, this, &m_stop);
            std::lock_guard lock(m_mutex);
            (ok ? m_complete : m_failed) = true;
            if (ok)
                m_ready = int64_t(m_rows.size());
            m_changed.notify_all();
        });
    }
    ~BackgroundRows() override
    {
        m_stop = true;
        m_task.wait();
    }
    void wait(int64_t rows) const override
    {
        std::unique_lock lock(m_mutex);
        // All rows also means the chunks after them were read.
        const auto arrived = [&] { return rows < int64_t(m_rows.size()) ? m_ready >= rows : m_complete; };
        m_changed.wait(lock, [&] { return arrived() || m_failed; });
        if (!arrived())
            throw Error(m_path + ": cannot read pixels (truncated or corrupt?)" +
                        (m_reader->error[0] ? ": " + std::string(m_reader->error) : std::string()));
    }

private:
    static void progress(void* user, int64_t rows)
    {
        auto* self = static_cast<BackgroundRows*>(user);
        std::lock_guard lock(self->m_mutex);
        self->m_ready = rows;
        self->m_changed.notify_all();
    }

    std::unique_ptr<Reader> m_reader;
    std::vector<png_bytep> m_rows;
    std::string m_path;
    mutable std::mutex m_mutex;
    mutable std::condition_variable m_changed;
    int64_t m_ready = 0;
    bool m_complete = false;
    bool m_failed = false;
    std::atomic<bool> m_stop{false};
    Task m_task;
};

}  // namespace

namespace {

// The file opened and its header read, or nullptr when it cannot be opened.
// Throws mip::Error("PATH: ...") for a file that starts as a PNG does (the
// only ones asked) and that libpng cannot read.
std::unique_ptr<Reader> open_png(const std::string& path, PngHeader& h)
{
    auto r = std::make_unique<Reader>();
    r->file = std::fopen(path.c_str(), "rb");
    if (!r->file)
        return nullptr;
    // A file that starts as a PNG does and is not one stays mipkit's to
    // refuse: OpenImageIO's plugins would let libpng print its complaint.
    png_byte signature[8];
    if (std::fread(signature, 1, 8, r->file) != 8)
        throw Error(path + ": truncated: the file ends in its PNG signature");
    if (png_sig_cmp(signature, 0, 8) != 0)
        throw Error(path + ": not a PNG file: bytes 4-7 of its signature are altered (as by a text-mode copy)");
    r->png = png_create_read_struct(PNG_LIBPNG_VER_STRING, r->error, png_jump_on_error, png_ignore_warning);
    if (!r->png)
        return nullptr;
    r->info = png_create_info_struct(r->png);
    if (!r->info)
        return nullptr;
    png_init_io(r->png, r->file);
    png_set_sig_bytes(r->png, 8);
    // Only the chunks the reader needs: libpng reads a text chunk whole into
    // memory, and a 500-byte file whose tEXt says it is a gigabyte long made it
    // allocate and fault in a gigabyte (a fuzz finding; Debian's libpng does
    // not apply png_set_chunk_malloc_max to it). Every other ancillary chunk
    // is skipped without being read into memory.
    static const png_byte needed[] = "tRNS\0sRGB\0gAMA\0cHRM\0iCCP";
    png_set_keep_unknown_chunks(r->png, PNG_HANDLE_CHUNK_NEVER, nullptr, -1);
    png_set_keep_unknown_chunks(r->png, PNG_HANDLE_CHUNK_AS_DEFAULT, needed, 5);
    // A file libpng cannot read would fail in OIIO's reader (libpng too) after
    // libpng printed its complaint: it fails here, in one line.
    if (!read_header(r->png, r->info, h))
        throw Error(path + ": not a readable PNG" + (r->error[0] ? ": " + std::string(r->error) : std::string()));
    return r;
}

}  // namespace

std::optional<TextureHeader> read_png_header(const std::string& path)
{
    PngHeader h;
    if (!open_png(path, h) || h.width <= 0 || h.height <= 0 || h.channels < 1 || h.channels > 4)
        return std::nullopt;
    TextureHeader t;
    t.format_name = "png";
    t.channels = h.channels;
    t.pixel_bytes = uint64_t(h.channels) * uint64_t(h.bytes);
    t.data_type = h.bytes == 2 ? "uint16" : "uint8";
    t.level_sizes.emplace_back(uint64_t(h.width), uint64_t(h.height));
    return t;
}

std::optional<LoadedImage> read_png(const std::string& path, const LoadOptions& options)
{
    PngHeader h;
    std::unique_ptr<Reader> r = open_png(path, h);
    if (!r)
        return std::nullopt;
    if (h.width <= 0 || h.height <= 0 || h.channels < 1 || h.channels > 4)
        return std::nullopt;
    // Colour chunks without sRGB are OIIO's to interpret, but its libpng has no
    // handlers of ours and prints what fails: such a file is decoded here
    // first, so a damaged one fails in one line and OIIO reads only sound ones.
    const bool declined = h.colour_chunks && !h.srgb;
    check_memory_cap(path, h.width, h.height, h.channels, options.max_bytes);

    LoadedImage out;
    out.stored_type = h.bytes == 2 ? PixelType::UInt16 : PixelType::UInt8;
    out.width = h.width;
    out.height = h.height;
    out.channels = h.channels;
    out.colorspace_tag = "sRGB";
    out.format_name = "png";
    out.alpha_channel = h.channels == 2 || h.channels == 4 ? h.channels - 1 : -1;
    out.alpha_associated = false;
    out.channel_names = default_channel_names(h.channels, out.alpha_channel);
    const size_t row_bytes = size_t(h.width) * size_t(h.channels) * size_t(h.bytes);
    out.stored.resize(row_bytes * size_t(h.height));
    std::vector<png_bytep> rows(size_t(h.height));
    for (size_t y = 0; y < rows.size(); ++y)
        rows[y] = out.stored.data() + y * row_bytes;
    // Interlaced files fill every row in each of their passes: read at once.
    if (!declined && options.background && png_get_interlace_type(r->png, r->info) == PNG_INTERLACE_NONE) {
        out.arrival = std::make_shared<BackgroundRows>(std::move(r), std::move(rows), path);
        return out;
    }
    if (!read_rows(r->png, r->info, rows.data(), int64_t(rows.size()), nullptr, nullptr, nullptr))
        throw Error(path + ": cannot read pixels (truncated or corrupt?)" +
                    (r->error[0] ? ": " + std::string(r->error) : std::string()));
    if (declined)
        return std::nullopt;
    return out;
}

}  // namespace mip::detail
