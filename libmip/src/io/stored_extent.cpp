// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "io/stored_extent.h"

#include "io/file_magic.h"
#include "mip/core/error.h"

#include <OpenEXR/openexr.h>

#include <filesystem>
#include <fstream>
#include <unordered_set>
#include <vector>

namespace mip::detail {

namespace {

[[noreturn]] void past_end(const std::string& path, uint64_t size, const std::string& what, uint64_t end)
{
    throw Error(path + ": truncated: the file has " + std::to_string(size) + " bytes, " + what + " ends at byte " +
                (end < size ? std::string("past 2^64") : std::to_string(end)));
}

// A TIFF or BigTIFF file's directory chain as TIFF 6.0 (section 2) and
// BigTIFF lay it out: a directory is an entry count, entries of tag, type,
// count and a value (inline when it fits, else its offset), then the next
// directory's offset.
class TiffTables {
public:
    TiffTables(const std::string& path, uint64_t size) : m_path(path), m_size(size), m_in(path, std::ios::binary)
    {
        const std::vector<uint8_t> h = read(0, 8, "the header");
        m_big_endian = h[0] == 'M';
        m_big = number(h.data() + 2, 2) == 43;
        m_word = m_big ? 8 : 4;
    }

    void check()
    {
        std::unordered_set<uint64_t> seen;
        uint64_t at = m_big ? number(read(8, 8, "the header").data(), 8) : number(read(4, 4, "the header").data(), 4);
        for (int d = 0; at != 0; ++d) {
            if (!seen.insert(at).second)
                throw Error(m_path + ": corrupt: the directory chain loops back to directory at byte " +
                            std::to_string(at));
            at = check_directory(at, d);
        }
    }

private:
    // The directory at `at`: every entry's value, and every strip or tile,
    // within the file; returns the next directory's offset.
    uint64_t check_directory(uint64_t at, int d)
    {
        const std::string where = "directory " + std::to_string(d);
        const uint64_t count = number(read(at, m_big ? 8 : 2, where.c_str()).data(), m_big ? 8 : 2);
        const uint64_t entry = m_big ? 20 : 12, first = at + (m_big ? 8 : 2);
        if (count > m_size / entry)
            past_end(m_path, m_size, where, first + count * entry);
        const std::vector<uint8_t> entries = read(first, count * entry + m_word, where.c_str());
        std::vector<uint64_t> offsets, counts;
        for (uint64_t e = 0; e < count; ++e) {
            const uint8_t* p = entries.data() + e * entry;
            const uint32_t tag = uint32_t(number(p, 2)), type = uint32_t(number(p + 2, 2));
            const uint64_t n = number(p + 4, m_word);
            const uint8_t* value = p + 4 + m_word;
            if (n > m_size)  // more values than the file has bytes
                throw Error(m_path + ": corrupt: " + where + " tag " + std::to_string(tag) + " claims " +
                            std::to_string(n) + " values");
            const uint64_t bytes = n * type_bytes(type);
            const bool inline_value = bytes <= m_word;
            const uint64_t offset = inline_value ? 0 : number(value, m_word);
            if (!inline_value && (offset > m_size || bytes > m_size - offset))
                past_end(m_path, m_size, "tag " + std::to_string(tag) + " of " + where, offset + bytes);
            if (tag == 273 || tag == 324)  // StripOffsets, TileOffsets
                offsets = values(inline_value ? nullptr : &offset, value, type, n, where);
            if (tag == 279 || tag == 325)  // StripByteCounts, TileByteCounts
                counts = values(inline_value ? nullptr : &offset, value, type, n, where);
        }
        if (offsets.size() != counts.size())
            throw Error(m_path + ": corrupt: " + where + " has " + std::to_string(offsets.size()) + " offsets and " +
                        std::to_string(counts.size()) + " byte counts");
        for (size_t i = 0; i < offsets.size(); ++i)
            if (offsets[i] > m_size || counts[i] > m_size - offsets[i])
                past_end(m_path, m_size, "strip or tile " + std::to_string(i) + " of " + where,
                         offsets[i] + counts[i]);
        return number(entries.data() + count * entry, m_word);
    }

    // An entry's n values of SHORT, LONG or LONG8, inline or at *offset.
    std::vector<uint64_t> values(const uint64_t* offset, const uint8_t* inline_value, uint32_t type, uint64_t n,
                                 const std::string& where)
    {
        const uint64_t b = type_bytes(type);
        if (b != 2 && b != 4 && b != 8)
            throw Error(m_path + ": corrupt: " + where + " stores its offsets as type " + std::to_string(type));
        const std::vector<uint8_t> raw = offset ? read(*offset, n * b, where.c_str())
                                                : std::vector<uint8_t>(inline_value, inline_value + n * b);
        std::vector<uint64_t> out(n);
        for (uint64_t i = 0; i < n; ++i)
            out[i] = number(raw.data() + i * b, b);
        return out;
    }

    static uint64_t type_bytes(uint32_t type)
    {
        switch (type) {
        case 1: case 2: case 6: case 7: return 1;  // BYTE, ASCII, SBYTE, UNDEFINED
        case 3: case 8: return 2;                  // SHORT, SSHORT
        case 4: case 9: case 11: case 13: return 4;  // LONG, SLONG, FLOAT, IFD
        case 5: case 10: case 12: case 16: case 17: case 18: return 8;  // RATIONAL, SRATIONAL, DOUBLE, LONG8, SLONG8, IFD8
        default: return 0;  // unknown types: readers skip them
        }
    }

    uint64_t number(const uint8_t* p, uint64_t bytes) const
    {
        uint64_t v = 0;
        for (uint64_t i = 0; i < bytes; ++i)
            v |= uint64_t(p[m_big_endian ? bytes - 1 - i : i]) << (8 * i);
        return v;
    }

    std::vector<uint8_t> read(uint64_t offset, uint64_t n, const char* what)
    {
        if (offset > m_size || n > m_size - offset)
            past_end(m_path, m_size, what, offset + n);
        std::vector<uint8_t> out(n);
        m_in.seekg(std::streamoff(offset));
        if (!m_in.read(reinterpret_cast<char*>(out.data()), std::streamsize(n)))
            throw Error(m_path + ": cannot read " + what);
        return out;
    }

    std::string m_path;
    uint64_t m_size;
    std::ifstream m_in;
    bool m_big_endian = false, m_big = false;
    uint64_t m_word = 4;
};

void quiet(exr_const_context_t, exr_result_t, const char*) {}

// One chunk's header read (OpenEXR finds it from the offset table) and its
// data within the file.
void check_chunk(const std::string& path, uint64_t size, exr_result_t read, const exr_chunk_info_t& chunk,
                 const std::string& what)
{
    if (read != EXR_ERR_SUCCESS)
        throw Error(path + ": truncated or corrupt: " + what + " is not in the file");
    if (chunk.data_offset > size || chunk.packed_size > size - chunk.data_offset)
        past_end(path, size, what, chunk.data_offset + chunk.packed_size);
}

void check_exr_tiles(const std::string& path, uint64_t size, exr_context_t ctx, int p)
{
    int32_t levels_x = 0, levels_y = 0;
    uint32_t tile_w = 0, tile_h = 0;
    exr_tile_level_mode_t mode{};
    exr_tile_round_mode_t round{};
    if (exr_get_tile_levels(ctx, p, &levels_x, &levels_y) != EXR_ERR_SUCCESS ||
        exr_get_tile_descriptor(ctx, p, &tile_w, &tile_h, &mode, &round) != EXR_ERR_SUCCESS)
        throw Error(path + ": corrupt: part " + std::to_string(p) + "'s tiles cannot be counted");
    for (int ly = 0; ly < levels_y; ++ly)
        for (int lx = 0; lx < levels_x; ++lx) {
            if (mode != EXR_TILE_RIPMAP_LEVELS && lx != ly)
                continue;
            int32_t w = 0, h = 0, tw = 0, th = 0;
            if (exr_get_level_sizes(ctx, p, lx, ly, &w, &h) != EXR_ERR_SUCCESS ||
                exr_get_tile_sizes(ctx, p, lx, ly, &tw, &th) != EXR_ERR_SUCCESS || tw <= 0 || th <= 0)
                throw Error(path + ": corrupt: part " + std::to_string(p) + " has a level it cannot size");
            for (int ty = 0; ty < (h + th - 1) / th; ++ty)
                for (int tx = 0; tx < (w + tw - 1) / tw; ++tx) {
                    exr_chunk_info_t chunk{};
                    const exr_result_t r = exr_read_tile_chunk_info(ctx, p, tx, ty, lx, ly, &chunk);
                    check_chunk(path, size, r, chunk,
                                "tile " + std::to_string(tx) + "," + std::to_string(ty) + " of level " +
                                    std::to_string(lx) + "," + std::to_string(ly));
                }
        }
}

void check_exr_scanlines(const std::string& path, uint64_t size, exr_context_t ctx, int p)
{
    exr_attr_box2i_t window{};
    int32_t lines = 0;
    if (exr_get_data_window(ctx, p, &window) != EXR_ERR_SUCCESS ||
        exr_get_scanlines_per_chunk(ctx, p, &lines) != EXR_ERR_SUCCESS || lines <= 0)
        throw Error(path + ": corrupt: part " + std::to_string(p) + "'s scanlines cannot be counted");
    for (int64_t y = window.min.y; y <= window.max.y; y += lines) {
        exr_chunk_info_t chunk{};
        const exr_result_t r = exr_read_scanline_chunk_info(ctx, p, int(y), &chunk);
        check_chunk(path, size, r, chunk, "the scanlines from " + std::to_string(y));
    }
}

void check_exr(const std::string& path, uint64_t size)
{
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.error_handler_fn = quiet;  // OpenEXRCore prints to stderr by default
    exr_context_t ctx = nullptr;
    struct Finish {
        exr_context_t* ctx;
        ~Finish() { exr_finish(ctx); }
    } finish{&ctx};
    if (exr_start_read(&ctx, path.c_str(), &init) != EXR_ERR_SUCCESS)
        throw Error(path + ": cannot read as OpenEXR");
    int parts = 0;
    exr_get_count(ctx, &parts);
    for (int p = 0; p < parts; ++p) {
        exr_storage_t storage{};
        exr_get_storage(ctx, p, &storage);
        if (storage == EXR_STORAGE_TILED)
            check_exr_tiles(path, size, ctx, p);
        else if (storage == EXR_STORAGE_SCANLINE)
            check_exr_scanlines(path, size, ctx, p);
    }
}

}  // namespace

void check_stored_extent(const std::string& path)
{
    std::error_code ec;
    const uint64_t size = std::filesystem::file_size(path, ec);
    if (ec)
        throw Error(path + ": cannot read its size");
    const Magic kind = sniff_format(path);
    if (kind == Magic::Tiff)
        TiffTables(path, size).check();
    else if (kind == Magic::OpenExr)
        check_exr(path, size);
}

}  // namespace mip::detail
