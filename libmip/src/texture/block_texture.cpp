// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/texture/block_texture.h"

#include "mip/core/error.h"
#include "mip/texture/pyramid.h"

#include <zstd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace mip {

namespace {

class Bytes {
public:
    Bytes(const std::string& path, std::vector<uint8_t> data) : m_path(path), m_data(std::move(data)) {}
    uint32_t u32(uint64_t at) const
    {
        need(at, 4);
        return uint32_t(m_data[at]) | uint32_t(m_data[at + 1]) << 8 | uint32_t(m_data[at + 2]) << 16 |
               uint32_t(m_data[at + 3]) << 24;
    }
    uint64_t u64(uint64_t at) const { return uint64_t(u32(at)) | uint64_t(u32(at + 4)) << 32; }
    const uint8_t* at(uint64_t offset, uint64_t size) const
    {
        need(offset, size);
        return m_data.data() + offset;
    }
    [[noreturn]] void fail(const std::string& what) const { throw Error(m_path + ": " + what); }
    size_t size() const { return m_data.size(); }

private:
    void need(uint64_t offset, uint64_t size) const
    {
        if (offset > m_data.size() || size > m_data.size() - offset)
            fail("truncated (" + std::to_string(m_data.size()) + " bytes)");
    }
    std::string m_path;
    std::vector<uint8_t> m_data;
};

std::vector<uint8_t> whole_file(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw Error(path + ": cannot open");
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The level sizes from level 0 down, and each level's expected bytes.
void add_levels(BlockTexture& t, int64_t width, int64_t height, uint32_t count, const Bytes& b)
{
    if (width <= 0 || height <= 0)
        b.fail("empty image (" + std::to_string(width) + "x" + std::to_string(height) + ")");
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

BlockTexture read_dds(const Bytes& b)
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
    for (StoredBlockLevel& level : t.levels) {
        const uint64_t n = uint64_t(block_level_bytes(t.format, level.width, level.height));
        const uint8_t* p = b.at(data, n);
        level.blocks.assign(p, p + n);
        data += n;
    }
    return t;
}

constexpr uint8_t ktx2_identifier[12] = {0xAB, 'K', 'T', 'X', ' ', '2', '0', 0xBB, '\r', '\n', 0x1A, '\n'};

void read_key_values(BlockTexture& t, const Bytes& b, uint64_t offset, uint64_t length)
{
    const uint8_t* kvd = b.at(offset, length);
    for (uint64_t at = 0; at + 4 <= length;) {
        const uint32_t n = b.u32(offset + at);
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

BlockTexture read_ktx2(const Bytes& b)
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
    add_levels(t, b.u32(20), b.u32(24), b.u32(40), b);
    const uint32_t dfd = b.u32(48);
    if (b.u32(52) >= 28)
        t.premultiplied = (b.u32(dfd + 12) >> 24) & 1;
    read_key_values(t, b, b.u32(56), b.u32(60));
    for (size_t l = 0; l < t.levels.size(); ++l) {
        StoredBlockLevel& level = t.levels[l];
        const uint64_t offset = b.u64(80 + 24 * l), length = b.u64(88 + 24 * l), raw = b.u64(96 + 24 * l);
        const uint64_t n = uint64_t(block_level_bytes(t.format, level.width, level.height));
        if (raw != n)
            b.fail("level " + std::to_string(l) + " holds " + std::to_string(raw) + " bytes, not " +
                   std::to_string(n));
        const uint8_t* p = b.at(offset, length);
        if (scheme == 0) {
            if (length != n)
                b.fail("level " + std::to_string(l) + "'s byteLength is not its size");
            level.blocks.assign(p, p + n);
            continue;
        }
        level.blocks.resize(n);
        const size_t got = ZSTD_decompress(level.blocks.data(), n, p, length);
        if (ZSTD_isError(got) || got != n)
            b.fail("level " + std::to_string(l) + ": zstd data does not decompress to its size");
    }
    return t;
}

}  // namespace

BlockTexture read_block_texture(const std::string& path)
{
    const Bytes b(path, whole_file(path));
    if (b.size() >= 12 && std::memcmp(b.at(0, 12), ktx2_identifier, 12) == 0)
        return read_ktx2(b);
    if (b.size() >= 4 && std::memcmp(b.at(0, 4), "DDS ", 4) == 0)
        return read_dds(b);
    b.fail("neither DDS nor KTX2");
}

std::optional<TextureHeader> block_texture_header(const std::string& path, BlockFormat* format)
{
    const std::optional<FileFormat> f = format_for_path(path);
    if (!f || !info(*f).blocks)
        return std::nullopt;
    const BlockTexture t = read_block_texture(path);
    const BlockFormatInfo& b = info(t.format);
    TextureHeader h;
    h.format_name = std::string(info(t.container).name) + " " + std::string(b.name) + (t.srgb ? " srgb" : "");
    h.channels = b.channels;
    h.data_type = std::string(b.name);
    for (const StoredBlockLevel& level : t.levels)
        h.level_sizes.emplace_back(uint64_t(level.width), uint64_t(level.height));
    std::error_code ec;
    h.file_bytes = std::filesystem::file_size(path, ec);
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
