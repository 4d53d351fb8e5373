// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// Tiled, MIP-mapped OpenEXR textures written with OpenEXRCore: the header
// first (so every attribute is known at the start), then each tile compressed
// on the queue's threads and written by the caller in increasing y, so the
// bytes do not depend on the thread count. Zip and zips (the same for a tile)
// are OpenEXR's byte split and predictor, then libdeflate, as TIFF tiles are;
// the other compressions are OpenEXR's own compressors (Imf), one tile at a
// time into memory (OpenEXRCore 3.1 has no DWA and mis-sizes a coarse level's
// edge tiles). Levels are rounded down. The header carries what OIIO's writer
// put there for a texture: channels, tiles, compression, "textureformat",
// "wrapmodes", Software and the given attributes.

#include "texture/texture_container.h"
#include "io/tiff_deflate.h"

#include "mip/core/error.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfTiledOutputFile.h>
#include <OpenEXR/openexr.h>

#include <algorithm>
#include <array>
#include <bit>
#include <exception>
#include <cstring>
#include <mutex>
#include <string_view>
#include <vector>

namespace mip::detail {

namespace {

static_assert(std::endian::native == std::endian::little, "OpenEXR's chunks are little-endian, as this host");

struct Compression {
    std::string_view name;
    exr_compression_t core;
    Imf::Compression imf;
};

constexpr std::array<Compression, 10> compressions{{
    {"none", EXR_COMPRESSION_NONE, Imf::NO_COMPRESSION},
    {"rle", EXR_COMPRESSION_RLE, Imf::RLE_COMPRESSION},
    {"zips", EXR_COMPRESSION_ZIPS, Imf::ZIPS_COMPRESSION},
    {"zip", EXR_COMPRESSION_ZIP, Imf::ZIP_COMPRESSION},
    {"piz", EXR_COMPRESSION_PIZ, Imf::PIZ_COMPRESSION},
    {"pxr24", EXR_COMPRESSION_PXR24, Imf::PXR24_COMPRESSION},
    {"b44", EXR_COMPRESSION_B44, Imf::B44_COMPRESSION},
    {"b44a", EXR_COMPRESSION_B44A, Imf::B44A_COMPRESSION},
    {"dwaa", EXR_COMPRESSION_DWAA, Imf::DWAA_COMPRESSION},
    {"dwab", EXR_COMPRESSION_DWAB, Imf::DWAB_COMPRESSION},
}};

// An OpenEXR file in memory, to take one compressed tile out of.
class MemoryStream final : public Imf::OStream {
public:
    MemoryStream() : Imf::OStream("memory") {}
    void write(const char c[], int n) override
    {
        if (m_pos + size_t(n) > m_data.size())
            m_data.resize(m_pos + size_t(n));
        std::memcpy(m_data.data() + m_pos, c, size_t(n));
        m_pos += size_t(n);
    }
    uint64_t tellp() override { return m_pos; }
    void seekp(uint64_t pos) override { m_pos = size_t(pos); }
    const ByteBuffer& data() const { return m_data; }

private:
    ByteBuffer m_data;
    size_t m_pos = 0;
};

// OpenEXR's zip of a chunk: the bytes split into even and odd halves, each
// byte replaced by its difference from the one before (plus 128), then a zlib
// stream; stored as packed when that is not smaller.
void zip_chunk(const unsigned char* packed, size_t bytes, ByteBuffer& out)
{
    thread_local ByteBuffer predicted;
    predicted.resize(bytes);
    unsigned char* even = predicted.data();
    unsigned char* odd = even + (bytes + 1) / 2;
    for (size_t i = 0; i < bytes; i += 2) {
        *even++ = packed[i];
        if (i + 1 < bytes)
            *odd++ = packed[i + 1];
    }
    for (size_t i = bytes; i-- > 1;)
        predicted[i] = uint8_t(int(predicted[i]) - int(predicted[i - 1]) + 128);
    if (!zlib_block(predicted.data(), bytes, out) || out.size() >= bytes) {
        out.resize(bytes);
        std::memcpy(out.data(), packed, bytes);
    }
}

class ExrContainer final : public TextureContainer {
public:
    ExrContainer(const std::string& path, const std::string& shown, const ContainerOptions& options, int64_t width,
                 int64_t height)
        : m_shown(shown), m_options(options)
    {
        try {
            create(path, width, height);
        } catch (...) {
            if (m_ctx)
                exr_finish(&m_ctx);  // closes the file; the caller removes it
            throw;
        }
    }

    ~ExrContainer() override
    {
        if (m_ctx)
            exr_finish(&m_ctx);
    }

    TileCodec codec() override
    {
        TileCodec c;
        c.compress = [this](TileJob& job) { encode(job); };
        c.write = [this](const TileJob& job) {
            check(exr_write_tile_chunk(m_ctx, 0, int(job.x0 / m_options.tile_width),
                                       int(job.y0 / m_options.tile_height), job.level, job.level,
                                       job.compressed.data(), job.compressed.size()),
                  "cannot write MIP level " + std::to_string(job.level));
        };
        return c;
    }

    void begin_level(int, int64_t, int64_t) override {}
    void end_level(int) override {}
    void set_attributes(const Attributes&) override { MIP_UNREACHABLE("OpenEXR's attributes go in its header"); }

    void close() override
    {
        const exr_result_t r = exr_finish(&m_ctx);
        m_ctx = nullptr;
        check(r, "cannot finish writing");
    }

private:
    // The context, the part, its channels and attributes, and the header.
    void create(const std::string& path, int64_t width, int64_t height)
    {
        const ContainerOptions& options = m_options;
        const auto* c = std::find_if(compressions.begin(), compressions.end(),
                                     [&](const Compression& row) { return row.name == options.compression; });
        MIP_ASSERT(c != compressions.end());
        m_compression = *c;
        exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
        init.user_data = this;
        init.error_handler_fn = &ExrContainer::record_error;
        check(exr_start_write(&m_ctx, path.c_str(), EXR_WRITE_FILE_DIRECTLY, &init), "cannot create output");
        const exr_pixel_type_t type = options.data_type == PixelType::Float ? EXR_PIXEL_FLOAT : EXR_PIXEL_HALF;
        int part = 0;
        check(exr_add_part(m_ctx, nullptr, EXR_STORAGE_TILED, &part), "cannot create output");
        check(exr_initialize_required_attr_simple(m_ctx, 0, int32_t(width), int32_t(height), m_compression.core),
              "cannot create output");
        check(exr_set_tile_descriptor(m_ctx, 0, uint32_t(options.tile_width), uint32_t(options.tile_height),
                                      options.mipmapped ? EXR_TILE_MIPMAP_LEVELS : EXR_TILE_ONE_LEVEL,
                                      EXR_TILE_ROUND_DOWN),
              "cannot create output");
        for (const std::string& name : options.channel_names)
            check(exr_add_channel(m_ctx, 0, name.c_str(), type, EXR_PERCEPTUALLY_LOGARITHMIC, 1, 1),
                  "cannot create output");
        set_string("textureformat", options.texture_format);
        set_string("wrapmodes", options.wrap_modes);
        if (!options.date_time.empty())
            set_string("capDate", options.date_time);
        for (const auto& [key, value] : options.attributes)
            set_string(key, value);
        for (const auto& [key, value] : options.user_attributes)
            set_string(key, value);
        set_string("Software", options.software);
        check(exr_write_header(m_ctx), "cannot write the header");
        // Chunks hold the channels in the header's order (sorted by name).
        const exr_attr_chlist_t* list = nullptr;
        check(exr_get_channels(m_ctx, 0, &list), "cannot write the header");
        for (int k = 0; k < list->num_channels; ++k) {
            const std::string name(list->entries[k].name.str, size_t(list->entries[k].name.length));
            const auto at = std::find(options.channel_names.begin(), options.channel_names.end(), name);
            MIP_ASSERT(at != options.channel_names.end());
            m_order.push_back(int(at - options.channel_names.begin()));
        }
    }

    static void record_error(exr_const_context_t ctx, exr_result_t, const char* message)
    {
        void* user = nullptr;
        if (exr_get_user_data(ctx, &user) == EXR_ERR_SUCCESS && user) {
            auto* self = static_cast<ExrContainer*>(user);
            std::lock_guard lock(self->m_error_mutex);
            if (self->m_error.empty())
                self->m_error = message ? message : "";
        }
    }

    void check(exr_result_t r, const std::string& what)
    {
        if (r == EXR_ERR_SUCCESS)
            return;
        std::string why;
        {
            std::lock_guard lock(m_error_mutex);
            why = m_error.empty() ? exr_get_default_error_message(r) : m_error;
        }
        throw Error(m_shown + ": " + what + ": " + why);
    }

    void set_string(const std::string& key, const std::string& value)
    {
        check(exr_attr_set_string(m_ctx, 0, key.c_str(), value.c_str()), "cannot write the attribute " + key);
    }

    // A tile's channels as a chunk holds them: each row, each channel in the
    // header's order, its samples.
    void pack(const TileJob& job, ByteBuffer& out) const
    {
        const size_t sample = info(m_options.data_type).bytes;
        const size_t pixel = sample * size_t(m_options.channels);
        const size_t stride = pixel * size_t(m_options.tile_width);
        out.resize(size_t(job.cols * job.rows) * pixel);
        unsigned char* o = out.data();
        for (int64_t y = 0; y < job.rows; ++y)
            for (int c : m_order) {
                const unsigned char* p = job.pixels.data() + size_t(y) * stride + size_t(c) * sample;
                for (int64_t x = 0; x < job.cols; ++x, p += pixel, o += sample)
                    std::memcpy(o, p, sample);
            }
    }

    void encode(TileJob& job) const
    {
        const exr_compression_t c = m_compression.core;
        if (c == EXR_COMPRESSION_NONE) {
            pack(job, job.compressed);
        } else if (c == EXR_COMPRESSION_ZIP || c == EXR_COMPRESSION_ZIPS) {
            thread_local ByteBuffer packed;
            pack(job, packed);
            zip_chunk(packed.data(), packed.size(), job.compressed);
        } else {
            imf_compress(job);
        }
    }

    // OpenEXR's own compressor, by writing the tile as the one tile of a file
    // in memory of the tile's size (what these compressors make of a tile
    // depends only on its pixels and size) and taking its chunk out.
    void imf_compress(TileJob& job) const
    {
        const ContainerOptions& o = m_options;
        const Imf::PixelType type = o.data_type == PixelType::Float ? Imf::FLOAT : Imf::HALF;
        try {
            Imf::Header header(int(job.cols), int(job.rows));
            header.compression() = m_compression.imf;
            header.setTileDescription(
                Imf::TileDescription(unsigned(o.tile_width), unsigned(o.tile_height), Imf::ONE_LEVEL));
            for (const std::string& name : o.channel_names)
                header.channels().insert(name, Imf::Channel(type));
            MemoryStream stream;
            uint64_t chunk = 0;
            {
                Imf::TiledOutputFile file(stream, header, 0);
                chunk = stream.tellp();  // after the header and the one-entry offset table
                const size_t sample = info(o.data_type).bytes, pixel = sample * size_t(o.channels);
                Imf::FrameBuffer frame;
                for (size_t c = 0; c < o.channel_names.size(); ++c)
                    frame.insert(o.channel_names[c],
                                 Imf::Slice(type, reinterpret_cast<char*>(job.pixels.data()) + c * sample, pixel,
                                            pixel * size_t(o.tile_width)));
                file.setFrameBuffer(frame);
                file.writeTile(0, 0);
            }
            // The chunk: tile x, tile y, level x, level y, size, then its bytes.
            const ByteBuffer& bytes = stream.data();
            int32_t size = 0;
            MIP_ASSERT(chunk + 20 <= bytes.size());
            std::memcpy(&size, bytes.data() + chunk + 16, 4);
            MIP_ASSERT(size > 0 && chunk + 20 + uint64_t(size) == bytes.size());
            job.compressed.resize(size_t(size));
            std::memcpy(job.compressed.data(), bytes.data() + chunk + 20, size_t(size));
        } catch (const std::exception& e) {
            throw Error(m_shown + ": cannot compress a tile of MIP level " + std::to_string(job.level) + ": " +
                        e.what());
        }
    }

    std::string m_shown;
    ContainerOptions m_options;
    Compression m_compression = compressions[3];
    std::vector<int> m_order;  // our channel of each of the chunk's, in order
    exr_context_t m_ctx = nullptr;
    std::mutex m_error_mutex;
    std::string m_error;
};

}  // namespace

std::unique_ptr<TextureContainer> open_exr_container(const std::string& path, const std::string& shown_path,
                                                     const ContainerOptions& options, int64_t width,
                                                     int64_t height)
{
    return std::make_unique<ExrContainer>(path, shown_path, options, width, height);
}

}  // namespace mip::detail
