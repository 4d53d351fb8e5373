// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/texture/block_texture.h"

#include "mip/core/error.h"
#include "mip/io/memory_cap.h"
#include "mip/texture/pyramid.h"

#include <zstd.h>

#include <algorithm>
#include <cstring>
#include <fstream>

namespace mip {

namespace {

// The file read where asked, never past its end: the header a few bytes at a
// time, then each level once its place has been checked.
class Bytes {
public:
    explicit Bytes(const std::string& path) : m_path(path), m_in(path, std::ios::binary)
    {
        if (!m_in)
            fail("cannot open for reading");
        m_in.seekg(0, std::ios::end);
        m_size = uint64_t(m_in.tellg());
    }
    uint64_t size() const { return m_size; }
    // size bytes at offset; truncated unless the file holds them.
    std::vector<uint8_t> read(uint64_t offset, uint64_t size)
    {
        need(offset, size, "the header");
        std::vector<uint8_t> out(size);
        m_in.seekg(std::streamoff(offset));
        if (!m_in.read(reinterpret_cast<char*>(out.data()), std::streamsize(size)))
            fail("cannot read " + std::to_string(size) + " bytes at byte " + std::to_string(offset));
        return out;
    }
    uint32_t u32(uint64_t at)
    {
        const std::vector<uint8_t> b = read(at, 4);
        return uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24;
    }
    uint64_t u64(uint64_t at) { return uint64_t(u32(at)) | uint64_t(u32(at + 4)) << 32; }
    void need(uint64_t offset, uint64_t size, const std::string& what) const
    {
        if (offset > m_size || size > m_size - offset)
            fail("truncated: the file has " + std::to_string(m_size) + " bytes, " + what + " end at byte " +
                 (offset + size < offset ? std::string("past 2^64") : std::to_string(offset + size)));
    }
    [[noreturn]] void fail(const std::string& what) const { throw Error(m_path + ": " + what); }

private:
    std::string m_path;
    std::ifstream m_in;
    uint64_t m_size = 0;
};

std::string level_name(size_t l) { return "level " + std::to_string(l); }

// The level sizes from level 0 down, and each level's bytes as blocks.
void add_levels(BlockTexture& t, int64_t width, int64_t height, uint32_t count, const Bytes& b)
{
    if (width <= 0 || height <= 0)
        b.fail("empty image (" + std::to_string(width) + "x" + std::to_string(height) + ")");
    // So that every level's bytes are counted without overflow (2^48 at most).
    constexpr int64_t most_side = int64_t(1) << 24;
    if (width > most_side || height > most_side)
        b.fail(std::to_string(width) + "x" + std::to_string(height) + ": larger than mipkit reads (" +
               std::to_string(most_side) + " a side at most)");
    const uint32_t most = uint32_t(level_sizes(width, height).size());
    if (count == 0)
        count = 1;
    if (count > most)
        b.fail(std::to_string(count) + " levels; a " + std::to_string(width) + "x" + std::to_string(height) +
               " image has at most " + std::to_string(most));
    for (uint32_t l = 0; l < count; ++l) {
        StoredBlockLevel& level = t.levels.emplace_back();
        level.width = width;
        level.height = height;
        level.bytes = uint64_t(block_level_bytes(t.format, width, height));
        width = next_level_size(width);
        height = next_level_size(height);
    }
}

uint32_t fourcc(const char* code)
{
    return uint32_t(uint8_t(code[0])) | uint32_t(uint8_t(code[1])) << 8 | uint32_t(uint8_t(code[2])) << 16 |
           uint32_t(uint8_t(code[3])) << 24;
}

// The row whose container code (DXGI's or Vulkan's: its UNORM and sRGB
// columns) is `code`, into t's format and sRGB-ness; false when none is.
bool find_format(uint32_t code, uint32_t BlockFormatInfo::*unorm, uint32_t BlockFormatInfo::*srgb, BlockTexture& t)
{
    for (const BlockFormatInfo& f : block_format_table)
        if (f.block_bytes && code != 0 && (code == f.*unorm || code == f.*srgb)) {
            t.format = f.format;
            t.srgb = code == f.*srgb;
            return true;
        }
    return false;
}

BlockTexture read_dds(Bytes& b)
{
    BlockTexture t;
    t.container = FileFormat::Dds;
    if (b.u32(4) != 124 || b.u32(76) != 32)
        b.fail("not a DDS header");
    const uint32_t code = b.u32(84);
    uint64_t data = 128;
    bool found = false;
    if (code == fourcc("DX10")) {
        const uint32_t dxgi = b.u32(128);
        data = 148;
        if (!find_format(dxgi, &BlockFormatInfo::dxgi_unorm, &BlockFormatInfo::dxgi_srgb, t))
            b.fail("DXGI format " + std::to_string(dxgi) + " is not a block format mipkit reads");
        t.premultiplied = b.u32(144) == 2;
    } else {
        static const std::pair<const char*, BlockFormat> legacy[] = {
            {"DXT1", BlockFormat::BC1}, {"DXT2", BlockFormat::BC2}, {"DXT3", BlockFormat::BC2},
            {"DXT4", BlockFormat::BC3}, {"DXT5", BlockFormat::BC3}, {"ATI1", BlockFormat::BC4},
            {"BC4U", BlockFormat::BC4}, {"ATI2", BlockFormat::BC5}, {"BC5U", BlockFormat::BC5}};
        for (const auto& [name, format] : legacy)
            if (code == fourcc(name)) {
                t.format = format;
                t.premultiplied = code == fourcc("DXT2") || code == fourcc("DXT4");
                found = true;
            }
        if (!found)
            b.fail("not a block-compressed DDS (FourCC 0x" + std::to_string(code) + ")");
    }
    const uint32_t flags = b.u32(8);
    add_levels(t, b.u32(16), b.u32(12), (flags & 0x20000) ? b.u32(28) : 1, b);
    for (size_t l = 0; l < t.levels.size(); ++l) {
        StoredBlockLevel& level = t.levels[l];
        level.offset = data;
        level.length = level.bytes;
        b.need(data, level.length, level_name(l) + "'s blocks");
        data += level.length;
    }
    return t;
}

constexpr uint8_t ktx2_identifier[12] = {0xAB, 'K', 'T', 'X', ' ', '2', '0', 0xBB, '\r', '\n', 0x1A, '\n'};

void read_key_values(BlockTexture& t, Bytes& b, uint64_t offset, uint64_t length)
{
    const std::vector<uint8_t> bytes = b.read(offset, length);
    const uint8_t* kvd = bytes.data();
    for (uint64_t at = 0; at + 4 <= length;) {
        const uint32_t n = uint32_t(kvd[at]) | uint32_t(kvd[at + 1]) << 8 | uint32_t(kvd[at + 2]) << 16 |
                           uint32_t(kvd[at + 3]) << 24;
        if (n > length - at - 4)
            b.fail("a key/value entry runs past the key/value data");
        const std::string entry(reinterpret_cast<const char*>(kvd + at + 4), n);
        const size_t nul = entry.find('\0');
        if (nul == std::string::npos)
            b.fail("a key without its terminating NUL");
        std::string value = entry.substr(nul + 1);
        if (!value.empty() && value.back() == '\0')
            value.pop_back();
        t.metadata.emplace_back(entry.substr(0, nul), value);
        at += 4 + (uint64_t(n) + 3) / 4 * 4;
    }
}

// A zstd level's frame header: the size it says it decompresses to must be
// the level's (a frame that does not say is checked as it is decompressed).
void check_zstd_frame(Bytes& b, const StoredBlockLevel& level, size_t l)
{
    // A frame header is at most 18 bytes: magic, descriptor, window, a 4-byte
    // dictionary ID and an 8-byte content size (RFC 8878, 3.1.1.1).
    const std::vector<uint8_t> head = b.read(level.offset, std::min<uint64_t>(level.length, 18));
    const unsigned long long size = ZSTD_getFrameContentSize(head.data(), head.size());
    if (size == ZSTD_CONTENTSIZE_ERROR)
        b.fail(level_name(l) + " is not a zstd frame");
    if (size != ZSTD_CONTENTSIZE_UNKNOWN && size != level.bytes)
        b.fail(level_name(l) + "'s zstd frame holds " + std::to_string(size) + " bytes, not " +
               std::to_string(level.bytes));
}

BlockTexture read_ktx2(Bytes& b)
{
    BlockTexture t;
    t.container = FileFormat::Ktx2;
    const uint32_t vk = b.u32(12);
    if (!find_format(vk, &BlockFormatInfo::vk_unorm, &BlockFormatInfo::vk_srgb, t))
        b.fail("VkFormat " + std::to_string(vk) + " is not a block format mipkit reads");
    if (b.u32(28) > 1 || b.u32(32) > 0 || b.u32(36) != 1)
        b.fail("not a 2D texture (a 3D texture, an array or a cube map)");
    const uint32_t scheme = b.u32(44);
    if (scheme != 0 && scheme != 2)
        b.fail("supercompression scheme " + std::to_string(scheme) + " (mipkit reads none and zstd)");
    t.zstd = scheme == 2;
    add_levels(t, b.u32(20), b.u32(24), b.u32(40), b);
    const uint32_t dfd = b.u32(48);
    if (b.u32(52) >= 28)
        t.premultiplied = (b.u32(uint64_t(dfd) + 12) >> 24) & 1;
    read_key_values(t, b, b.u32(56), b.u32(60));
    for (size_t l = 0; l < t.levels.size(); ++l) {
        StoredBlockLevel& level = t.levels[l];
        level.offset = b.u64(80 + 24 * l);
        level.length = b.u64(88 + 24 * l);
        const uint64_t raw = b.u64(96 + 24 * l);
        if (raw != level.bytes)
            b.fail(level_name(l) + " holds " + std::to_string(raw) + " bytes, not " + std::to_string(level.bytes));
        if (!t.zstd && level.length != level.bytes)
            b.fail(level_name(l) + "'s byteLength is not its size");
        b.need(level.offset, level.length, level_name(l) + "'s blocks");
        if (t.zstd)
            check_zstd_frame(b, level, l);
    }
    return t;
}

BlockTexture read_header(Bytes& b)
{
    const std::vector<uint8_t> magic = b.read(0, std::min<uint64_t>(b.size(), 12));
    BlockTexture t;
    if (magic.size() == 12 && std::memcmp(magic.data(), ktx2_identifier, 12) == 0)
        t = read_ktx2(b);
    else if (magic.size() >= 4 && std::memcmp(magic.data(), "DDS ", 4) == 0)
        t = read_dds(b);
    else
        b.fail("neither DDS nor KTX2");
    t.file_bytes = b.size();
    return t;
}

}  // namespace

BlockTexture read_block_header(const std::string& path)
{
    Bytes b(path);
    return read_header(b);
}

BlockTexture read_block_texture(const std::string& path, int64_t max_bytes)
{
    Bytes b(path);
    BlockTexture t = read_header(b);
    check_memory_cap(path, t.levels[0].width, t.levels[0].height, info(t.format).channels, memory_cap(max_bytes));
    for (size_t l = 0; l < t.levels.size(); ++l) {
        StoredBlockLevel& level = t.levels[l];
        const std::vector<uint8_t> stored = b.read(level.offset, level.length);
        if (!t.zstd) {
            level.blocks = stored;
            continue;
        }
        level.blocks.resize(level.bytes);
        const size_t got = ZSTD_decompress(level.blocks.data(), level.bytes, stored.data(), stored.size());
        if (ZSTD_isError(got) || got != level.bytes)
            b.fail(level_name(l) + ": zstd data does not decompress to its size");
    }
    return t;
}

std::optional<TextureHeader> block_texture_header(const std::string& path, BlockFormat* format)
{
    const std::optional<FileFormat> f = format_for_path(path);
    if (!f || !info(*f).blocks)
        return std::nullopt;
    const BlockTexture t = read_block_header(path);
    const BlockFormatInfo& b = info(t.format);
    TextureHeader h;
    h.format_name = std::string(info(t.container).name) + " " + std::string(b.name) + (t.srgb ? " srgb" : "");
    h.channels = b.channels;
    h.data_type = std::string(b.name);
    for (const StoredBlockLevel& level : t.levels)
        h.level_sizes.emplace_back(uint64_t(level.width), uint64_t(level.height));
    h.file_bytes = t.file_bytes;
    if (format)
        *format = t.format;
    return h;
}

std::vector<uint8_t> decode_level(const BlockTexture& texture, size_t level)
{
    const StoredBlockLevel& l = texture.levels.at(level);
    const BlockFormatInfo& f = info(texture.format);
    if (!f.encoded)
        throw Error(std::string(f.name) + " blocks: mipkit has no decoder for them yet");
    std::vector<uint8_t> texels(size_t(l.width * l.height) * size_t(f.channels * f.value_bytes));
    decode_blocks(texture.format, l.blocks.data(), l.width, l.height, l.width * f.channels, texels.data(),
                  texture.srgb);
    return texels;
}

}  // namespace mip
