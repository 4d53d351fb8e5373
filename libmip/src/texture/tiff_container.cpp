// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// Tiled TIFF textures written with libtiff directly, so that tiles are
// compressed on the queue's threads (libdeflate, zlib-wrapped "Adobe Deflate"
// with the horizontal predictor for integer samples, as OIIO writes them) and
// handed to libtiff as raw tiles in a fixed order. One directory per level. The
// tags are those OIIO's TIFF writer uses for a texture (textureformat and
// wrapmodes in the Pixar tags, hints in ImageDescription as space-separated
// key=value words, where OIIO's reader looks for its oiio:* hints), so OIIO's
// reader and TextureSystem see the same file.

#include "texture/texture_container.h"
#include "io/tiff_deflate.h"
#include "io/tiff_tags.h"

#include "mip/core/error.h"

#include <tiffio.h>

#include <cerrno>
#include <cstring>

namespace mip::detail {

namespace {

// The tag of one of tiff_attribute_tags.
uint32_t attribute_tag(const std::string& name)
{
    static const std::pair<std::string_view, uint32_t> tags[] = {
        {"Artist", TIFFTAG_ARTIST},       {"Copyright", TIFFTAG_COPYRIGHT}, {"DocumentName", TIFFTAG_DOCUMENTNAME},
        {"HostComputer", TIFFTAG_HOSTCOMPUTER}, {"Make", TIFFTAG_MAKE},    {"Model", TIFFTAG_MODEL}};
    for (const auto& [tag_name, tag] : tags)
        if (tag_name == name)
            return tag;
    MIP_UNREACHABLE("not a TIFF attribute tag");
}

std::string description(const Attributes& attributes)
{
    std::string text;
    for (const auto& [key, value] : attributes)
        text += (text.empty() ? "" : " ") + key + "=" + value;
    return text;
}

class TiffContainer final : public TextureContainer {
public:
    TiffContainer(const std::string& path, const std::string& shown, const ContainerOptions& options, int64_t width,
                  int64_t height)
        : m_shown(shown), m_options(options), m_description(description(options.attributes))
    {
        m_compression = *tiff_compression(options.compression);
        // BigTIFF only when classic TIFF's 4 GiB of offsets might not do: the
        // pyramid uncompressed, padded to tiles, with room to spare.
        const double raw = 1.5 * double(width + options.tile_width) * double(height + options.tile_height) *
                           double(options.channels) * double(info(options.data_type).bytes);
        TIFFOpenOptions* open = TIFFOpenOptionsAlloc();
        TIFFOpenOptionsSetErrorHandlerExtR(open, record_tiff_error, &m_error);
        TIFFOpenOptionsSetWarningHandlerExtR(open, ignore_tiff_warning, nullptr);
        m_tif = TIFFOpenExt(path.c_str(), raw > 3.5e9 ? "w8" : "w", open);
        TIFFOpenOptionsFree(open);
        if (!m_tif)
            fail("cannot create output");
    }

    ~TiffContainer() override
    {
        if (m_tif)
            TIFFClose(m_tif);
    }

    TileCodec codec() override
    {
        const ContainerOptions& o = m_options;
        TileCodec c;
        // Uncompressed, or compressed by libtiff when written (LZW, PackBits).
        c.compress = [this, &o](TileJob& job) {
            if (m_compression != COMPRESSION_ADOBE_DEFLATE) {
                std::swap(job.compressed, job.pixels);
                return;
            }
            if (!deflate_block(job.pixels.data(), o.tile_width, o.tile_height, o.channels, o.data_type,
                               job.compressed))
                throw Error(m_shown + ": cannot compress a tile");
        };
        c.write = [this](const TileJob& job) {
            const uint32_t index = TIFFComputeTile(m_tif, uint32_t(job.x0), uint32_t(job.y0), 0, 0);
            const tmsize_t n = tmsize_t(job.compressed.size());
            unsigned char* data = const_cast<unsigned char*>(job.compressed.data());
            errno = 0;
            const bool raw = m_compression == COMPRESSION_ADOBE_DEFLATE || m_compression == COMPRESSION_NONE;
            if ((raw ? TIFFWriteRawTile(m_tif, index, data, n) : TIFFWriteEncodedTile(m_tif, index, data, n)) < 0)
                fail_write("cannot write a tile", errno);
        };
        return c;
    }

    void begin_level(int level, int64_t width, int64_t height) override
    {
        const ContainerOptions& o = m_options;
        TIFF* tif = m_tif;
        // As OIIO's own writer does: sRGB is Exif ColorSpace 1 (OIIO's TIFF
        // files record no other colour space; the description names it).
        if (level == 0 && o.colorspace_tag == "sRGB" && !write_exif_srgb(tif))
            fail("cannot write the Exif colour space");
        set_tiff_layout(tif, width, height, o.data_type, o.channels, o.alpha_channel, o.alpha_associated,
                        m_compression);
        TIFFSetField(tif, TIFFTAG_TILEWIDTH, uint32_t(o.tile_width));
        TIFFSetField(tif, TIFFTAG_TILELENGTH, uint32_t(o.tile_height));
        set_description();
        if (!o.date_time.empty())
            TIFFSetField(tif, TIFFTAG_DATETIME, o.date_time.c_str());
        if (!o.software.empty())
            TIFFSetField(tif, TIFFTAG_SOFTWARE, o.software.c_str());
        if (level == 0)
            for (const auto& [name, value] : o.user_attributes)
                TIFFSetField(tif, attribute_tag(name), value.c_str());
        TIFFSetField(tif, TIFFTAG_PIXAR_TEXTUREFORMAT, o.texture_format.c_str());
        TIFFSetField(tif, TIFFTAG_PIXAR_WRAPMODES, o.wrap_modes.c_str());
    }

    void end_level(int) override
    {
        if (!TIFFWriteDirectory(m_tif))
            fail("cannot finish a MIP level");
    }

    // Replaces the ImageDescription of the level being written and those after.
    void set_attributes(const Attributes& attributes) override
    {
        m_description = description(attributes);
        set_description();
    }

    void close() override
    {
        TIFF* tif = m_tif;
        m_tif = nullptr;
        TIFFClose(tif);
        if (!m_error.empty())
            fail("cannot finish writing");
    }

private:
    void set_description()
    {
        if (!m_description.empty())
            TIFFSetField(m_tif, TIFFTAG_IMAGEDESCRIPTION, m_description.c_str());
    }

    [[noreturn]] void fail(const std::string& what) const
    {
        throw Error(m_shown + ": " + what + (m_error.empty() ? "" : ": " + m_error));
    }

    // A write the system refused says why (libtiff's own text for it names a
    // scanline of a tiled file: "Write error at scanline 4294967295").
    [[noreturn]] void fail_write(const std::string& what, int errno_value) const
    {
        if (errno_value == 0)
            fail(what);
        throw Error(m_shown + ": " + what + ": " + std::strerror(errno_value));
    }

    std::string m_shown;
    ContainerOptions m_options;
    std::string m_description;
    uint16_t m_compression = COMPRESSION_ADOBE_DEFLATE;
    std::string m_error;
    TIFF* m_tif = nullptr;
};

}  // namespace

std::unique_ptr<TextureContainer> open_tiff_container(const std::string& path, const std::string& shown_path,
                                                      const ContainerOptions& options, int64_t width,
                                                      int64_t height)
{
    return std::make_unique<TiffContainer>(path, shown_path, options, width, height);
}

}  // namespace mip::detail
