// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "io/tiff_reader.h"
#include "mip/io/memory_cap.h"

#include "io/pending_rows.h"

#include "mip/core/error.h"
#include "mip/core/parallel.h"

#include <tiffio.h>

#include <algorithm>
#include <atomic>
#include <cstdarg>
#include <cstring>
#include <list>
#include <memory>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace mip::detail {

namespace {

int quiet_handler(TIFF*, void*, const char*, const char*, va_list) { return 1; }

}  // namespace

TIFF* open_tiff_quietly(const std::string& path)
{
    TIFFOpenOptions* options = TIFFOpenOptionsAlloc();
    TIFFOpenOptionsSetErrorHandlerExtR(options, quiet_handler, nullptr);
    TIFFOpenOptionsSetWarningHandlerExtR(options, quiet_handler, nullptr);
    TIFF* tif = TIFFOpenExt(path.c_str(), "r", options);
    TIFFOpenOptionsFree(options);
    return tif;
}

namespace {

struct Closer {
    TIFF* tif;
    ~Closer()
    {
        if (tif)
            TIFFClose(tif);
    }
};

template <class T>
T field(TIFF* tif, ttag_t tag, T fallback)
{
    T value = fallback;
    return TIFFGetFieldDefaulted(tif, tag, &value) ? value : fallback;
}

// What the first directory says, when it is a layout read here.
struct Layout {
    int64_t width = 0, height = 0;
    int channels = 0;
    PixelType type = PixelType::UInt8;
    int alpha_channel = -1;
    bool alpha_associated = false;
    bool srgb = false;  // Exif ColorSpace 1
    uint32_t rows_per_strip = 0;

    size_t row_bytes() const { return size_t(width) * size_t(channels) * info(type).bytes; }
    int64_t strips() const { return (height + rows_per_strip - 1) / rows_per_strip; }
    int64_t strip_first_row(int64_t s) const { return s * rows_per_strip; }
    int64_t strip_rows(int64_t s) const { return std::min<int64_t>(rows_per_strip, height - strip_first_row(s)); }
    // Strip s into dst (strip_rows(s) rows); false when it does not decode.
    bool read_strip(TIFF* tif, int64_t s, unsigned char* dst) const
    {
        const tmsize_t want = tmsize_t(size_t(strip_rows(s)) * row_bytes());
        return TIFFReadEncodedStrip(tif, uint32_t(s), dst, want) == want;
    }
    // The error for strip s of the file at path.
    Error strip_error(const std::string& path, int64_t s) const
    {
        return Error(path + ": strip " + std::to_string(s) + " (rows " + std::to_string(strip_first_row(s)) + "-" +
                     std::to_string(strip_first_row(s) + strip_rows(s) - 1) + ") does not decode");
    }
};

std::optional<PixelType> sample_type(uint16_t bits, uint16_t format)
{
    if (format == SAMPLEFORMAT_UINT && bits == 8)
        return PixelType::UInt8;
    if (format == SAMPLEFORMAT_UINT && bits == 16)
        return PixelType::UInt16;
    if (format == SAMPLEFORMAT_IEEEFP && bits == 16)
        return PixelType::Half;
    if (format == SAMPLEFORMAT_IEEEFP && bits == 32)
        return PixelType::Float;
    return std::nullopt;
}

// OIIO reads Exif ColorSpace 1 as "sRGB" and nothing else as a colour space;
// other values, and oiio:ColorSpace hints in the description, are left to it.
bool colour_space(TIFF* tif, bool& srgb)
{
    srgb = false;
    const char* description = nullptr;
    if (TIFFGetField(tif, TIFFTAG_IMAGEDESCRIPTION, &description) && description &&
        std::strstr(description, "oiio:ColorSpace"))
        return false;
    uint64_t exif = 0;
    if (!TIFFGetField(tif, TIFFTAG_EXIFIFD, &exif))
        return true;
    if (!TIFFReadEXIFDirectory(tif, toff_t(exif)))
        return false;
    uint16_t space = 0;
    const bool has = TIFFGetField(tif, EXIFTAG_COLORSPACE, &space) != 0;
    srgb = has && space == 1;
    return !has || space == 1;
}

std::optional<Layout> plain_layout(TIFF* tif)
{
    Layout l;
    uint32_t w = 0, h = 0;
    if (!TIFFGetField(tif, TIFFTAG_IMAGEWIDTH, &w) || !TIFFGetField(tif, TIFFTAG_IMAGELENGTH, &h) || w == 0 || h == 0)
        return std::nullopt;
    l.width = w;
    l.height = h;
    l.channels = field<uint16_t>(tif, TIFFTAG_SAMPLESPERPIXEL, 1);
    const std::optional<PixelType> type = sample_type(field<uint16_t>(tif, TIFFTAG_BITSPERSAMPLE, 1),
                                                      field<uint16_t>(tif, TIFFTAG_SAMPLEFORMAT, SAMPLEFORMAT_UINT));
    const uint16_t photometric = field<uint16_t>(tif, TIFFTAG_PHOTOMETRIC, 0xffff);
    const uint16_t compression = field<uint16_t>(tif, TIFFTAG_COMPRESSION, COMPRESSION_NONE);
    if (!type || TIFFIsTiled(tif) || field<uint16_t>(tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG) != PLANARCONFIG_CONTIG ||
        field<uint16_t>(tif, TIFFTAG_ORIENTATION, ORIENTATION_TOPLEFT) != ORIENTATION_TOPLEFT ||
        compression == COMPRESSION_JPEG || compression == COMPRESSION_OJPEG || !TIFFIsCODECConfigured(compression))
        return std::nullopt;
    l.type = *type;
    const int colour = photometric == PHOTOMETRIC_RGB ? 3 : photometric == PHOTOMETRIC_MINISBLACK ? 1 : 0;
    if (colour == 0 || l.channels < colour || l.channels > colour + 1)
        return std::nullopt;
    // The extra channel, if any: alpha as the ExtraSamples tag says. Without the
    // tag OIIO takes the fourth of four channels as associated alpha; an
    // unspecified extra sample, or a grey file's second channel without the tag,
    // it names otherwise: left to it.
    uint16_t extras = 0;
    uint16_t* kinds = nullptr;
    const bool tagged = TIFFGetField(tif, TIFFTAG_EXTRASAMPLES, &extras, &kinds) != 0;
    if (l.channels == colour + 1) {
        if (tagged && extras == 1 && kinds[0] == EXTRASAMPLE_ASSOCALPHA)
            l.alpha_associated = true;
        else if (tagged && extras == 1 && kinds[0] == EXTRASAMPLE_UNASSALPHA)
            l.alpha_associated = false;
        else if (!tagged && l.channels == 4)
            l.alpha_associated = true;
        else
            return std::nullopt;
        l.alpha_channel = colour;
    } else if (tagged && extras != 0) {
        return std::nullopt;
    }
    if (TIFFScanlineSize64(tif) != uint64_t(l.row_bytes()))
        return std::nullopt;
    l.rows_per_strip = std::min<uint32_t>(field<uint32_t>(tif, TIFFTAG_ROWSPERSTRIP, h), h);
    if (l.rows_per_strip == 0 || int64_t(TIFFNumberOfStrips(tif)) != l.strips())
        return std::nullopt;
    if (!colour_space(tif, l.srgb))
        return std::nullopt;
    return l;
}

// Strips taken in turn by the threads, each with its own handle: strips need
// not cost the same to decode, so fixed halves need not balance. A strip that
// does not decode is an error (libtiff said why; OIIO's reader would go on
// with what it got), the first one reached named.
void read_strips(const std::string& path, const Layout& l, unsigned char* dst, int threads)
{
    const int64_t strips = l.strips();
    std::atomic<int64_t> failed{strips};  // the lowest strip that did not decode
    std::atomic<int64_t> next{0};
    const int64_t workers = std::min<int64_t>(resolve_threads(threads), strips);
    parallel_for(workers, int(workers), [&](int64_t, int64_t) {
        TIFF* tif = open_tiff_quietly(path);
        if (!tif)
            throw Error(path + ": cannot open it again to read its strips");
        const Closer close{tif};
        for (int64_t s; failed == strips && (s = next.fetch_add(1)) < strips;) {
            if (!l.read_strip(tif, s, dst + size_t(l.strip_first_row(s)) * l.row_bytes())) {
                int64_t seen = failed;
                while (s < seen && !failed.compare_exchange_weak(seen, s)) {
                }
            }
        }
    });
    if (failed < strips)
        throw l.strip_error(path, failed);
}

// ReadOptions::lazy: strips decoded when RowDecoder asks for their rows, by
// the thread that asks, with its own handle and its last strip kept (a worker
// moving down reads each strip once).
class StripRows final : public StoredRows {
public:
    StripRows(std::string path, const Layout& layout) : m_path(std::move(path)), m_layout(layout) {}

    ~StripRows() override
    {
        for (Reader& r : m_readers)
            if (r.tif)
                TIFFClose(r.tif);
    }

    void read(int64_t y0, int64_t rows, unsigned char* dst) const override
    {
        const Layout& l = m_layout;
        const size_t row_bytes = l.row_bytes();
        Reader& r = reader();
        for (int64_t y = y0; y < y0 + rows;) {
            const int64_t s = y / l.rows_per_strip;
            const int64_t first = l.strip_first_row(s), count = l.strip_rows(s);
            if (r.strip != s) {
                r.strip = -1;
                if (r.rows.size() < size_t(count) * row_bytes)
                    r.rows.resize(size_t(count) * row_bytes);
                if (!l.read_strip(r.tif, s, r.rows.data()))
                    throw l.strip_error(m_path, s);
                r.strip = s;
            }
            const int64_t n = std::min(y0 + rows, first + count) - y;
            std::memcpy(dst + size_t(y - y0) * row_bytes, r.rows.data() + size_t(y - first) * row_bytes,
                        size_t(n) * row_bytes);
            y += n;
        }
    }

private:
    struct Reader {
        std::thread::id thread;
        TIFF* tif = nullptr;
        int64_t strip = -1;
        ByteBuffer rows;
    };

    // The calling thread's reader, opened on its first call.
    Reader& reader() const
    {
        const std::thread::id me = std::this_thread::get_id();
        std::lock_guard lock(m_mutex);
        for (Reader& r : m_readers)
            if (r.thread == me)
                return r;
        TIFF* tif = open_tiff_quietly(m_path);
        if (!tif)
            throw Error(m_path + ": cannot open it again to read its strips");
        m_readers.push_back(Reader{me, tif, -1, {}});
        return m_readers.back();
    }

    std::string m_path;
    Layout m_layout;
    mutable std::mutex m_mutex;
    // A list: references handed out stay valid as readers are added.
    mutable std::list<Reader> m_readers;
};

}  // namespace

std::optional<LoadedImage> read_tiff(const std::string& path, const LoadOptions& options)
{
    std::optional<Layout> layout;
    {
        TIFF* tif = open_tiff_quietly(path);
        if (!tif)
            return std::nullopt;
        const Closer close{tif};
        layout = plain_layout(tif);
    }
    if (!layout)
        return std::nullopt;
    const Layout& l = *layout;
    check_memory_cap(path, l.width, l.height, l.channels, options.max_bytes);
    LoadedImage out;
    out.stored_type = l.type;
    out.width = l.width;
    out.height = l.height;
    out.channels = l.channels;
    out.alpha_channel = l.alpha_channel;
    out.alpha_associated = l.alpha_associated;
    out.colorspace_tag = l.srgb ? "sRGB" : "";
    out.format_name = "tiff";
    if (l.channels == 1)
        out.channel_names = {"Y"};
    else if (l.channels == 2)
        out.channel_names = {"Y", "A"};
    else if (l.channels == 3)
        out.channel_names = {"R", "G", "B"};
    else
        out.channel_names = {"R", "G", "B", "A"};
    if (options.lazy && l.type != PixelType::Float) {
        out.lazy = std::make_shared<StripRows>(path, l);
        return out;
    }
    unsigned char* dst = nullptr;
    if (l.type == PixelType::Float) {
        out.pixels = Image::uninitialized(l.width, l.height, l.channels);
        dst = reinterpret_cast<unsigned char*>(out.pixels.data());
    } else {
        out.stored.resize(l.row_bytes() * size_t(l.height));
        dst = out.stored.data();
    }
    read_strips(path, l, dst, resolve_threads(options.threads));
    return out;
}

std::optional<std::string> read_tiff_description(const std::string& path)
{
    TIFF* tif = open_tiff_quietly(path);
    if (!tif)
        return std::nullopt;
    const Closer close{tif};
    const char* text = nullptr;
    return std::string(TIFFGetField(tif, TIFFTAG_IMAGEDESCRIPTION, &text) && text ? text : "");
}

}  // namespace mip::detail
