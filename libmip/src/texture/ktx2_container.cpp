// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// KTX 2.0, as the Khronos specification lays it out: the identifier, the
// header (vkFormat, typeSize 1 for block formats, the size, one face, no
// layers, levelCount, the supercompression scheme), the index, the level
// index (level 0 first), the data format descriptor (one basic block: the
// format's colour model, BT.709 primaries or none for data, the sRGB or
// linear transfer, premultiplied alpha, its samples as libktx writes them),
// the key/value data sorted by key (KTXwriter, KTXorientation "rd", and
// mipkit's own keys), then the levels, the smallest first, each aligned to
// lcm(block bytes, 4) when not supercompressed. With zstd each level is
// compressed on its own (scheme 2), as the specification's
// uncompressedByteLength allows.

#include "core/temp_file.h"
#include "mip/core/error.h"
#include "texture/block_levels.h"
#include "texture/texture_container.h"

#include <zstd.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <numeric>

namespace mip::detail {

namespace {

constexpr uint8_t identifier[12] = {0xAB, 'K', 'T', 'X', ' ', '2', '0', 0xBB, '\r', '\n', 0x1A, '\n'};
constexpr uint32_t scheme_none = 0, scheme_zstd = 2;
constexpr int zstd_level = 9;

// KHR_DF_* values (the Khronos Data Format Specification 1.3).
constexpr uint32_t df_version = 2, primaries_unspecified = 0, primaries_bt709 = 1, transfer_linear = 1,
                   transfer_srgb = 2, flag_premultiplied = 1, sample_linear = 0x10, sample_float = 0x80,
                   channel_alpha = 15;

// The basic data format descriptor of a block format: one 64- or 128-bit
// sample per block half (BC3: alpha then colour; BC5: red then green).
std::vector<uint8_t> descriptor(const BlockFormatInfo& f, bool srgb, bool colour, bool premultiplied)
{
    struct Sample {
        uint32_t offset, channel;
    };
    std::vector<Sample> samples;
    switch (f.format) {
    case BlockFormat::BC1: samples = {{0, 0}}; break;
    case BlockFormat::BC3: samples = {{0, channel_alpha}, {64, 0}}; break;
    case BlockFormat::BC4: samples = {{0, 0}}; break;
    case BlockFormat::BC5: samples = {{0, 0}, {64, 1}}; break;
    case BlockFormat::BC6H:
    case BlockFormat::BC7:
    case BlockFormat::ASTC4x4:
    case BlockFormat::ASTC8x8: samples = {{0, 0}}; break;
    case BlockFormat::None:
    case BlockFormat::BC2: MIP_UNREACHABLE("a block format mipkit does not encode");
    }
    // Half floats (BC6H_UFLOAT): a float sample, from 0.0 to 1.0 as floats' bits.
    const bool floats = f.value_bytes == 2;
    const uint32_t bits = uint32_t(f.block_bytes * 8 / int(samples.size()));
    const uint32_t block_size = 24 + 16 * uint32_t(samples.size());
    std::vector<uint8_t> d;
    put32(d, 4 + block_size);  // dfdTotalSize
    put32(d, 0);               // vendor Khronos, basic descriptor type
    put32(d, df_version | block_size << 16);
    put32(d, uint32_t(f.df_model) | (colour ? primaries_bt709 : primaries_unspecified) << 8 |
                 (srgb ? transfer_srgb : transfer_linear) << 16 | (premultiplied ? flag_premultiplied : 0u) << 24);
    put32(d, uint32_t(f.block_width - 1) | uint32_t(f.block_height - 1) << 8);  // texelBlockDimension, minus one
    put32(d, uint32_t(f.block_bytes));
    put32(d, 0);
    for (const Sample& s : samples) {
        const uint32_t channel = s.channel | (srgb && s.channel == channel_alpha ? sample_linear : 0) |
                                 (floats ? sample_float : 0);
        put32(d, s.offset | (bits - 1) << 16 | channel << 24);
        put32(d, 0);                                // sample positions
        put32(d, 0);                                // sampleLower: 0, or 0.0f
        put32(d, floats ? 0x3F800000 : 0xFFFFFFFF);  // sampleUpper: all ones, or 1.0f
    }
    return d;
}

std::vector<uint8_t> key_values(const std::map<std::string, std::string>& entries)
{
    std::vector<uint8_t> out;
    for (const auto& [key, value] : entries) {
        const uint32_t length = uint32_t(key.size() + 1 + value.size() + 1);
        put32(out, length);
        out.insert(out.end(), key.begin(), key.end());
        out.push_back(0);
        out.insert(out.end(), value.begin(), value.end());
        out.push_back(0);
        while (out.size() % 4)
            out.push_back(0);
    }
    return out;
}

class Ktx2Container final : public TextureContainer {
public:
    Ktx2Container(const std::string& path, const std::string& shown, const ContainerOptions& o)
        : m_path(path), m_shown(shown), m_options(o), m_levels(o, shown), m_zstd(o.compression == "zstd")
    {
    }
    TileCodec codec() override { return m_levels.codec(); }
    void begin_level(int level, int64_t width, int64_t height) override
    {
        m_levels.begin_level(level, width, height);
    }
    void end_level(int level) override
    {
        m_levels.end_level(level);
        if (!m_zstd)
            return;
        const ByteBuffer& blocks = m_levels.levels().back().blocks;
        std::vector<uint8_t>& packed = m_packed.emplace_back(ZSTD_compressBound(blocks.size()));
        const size_t n = ZSTD_compress(packed.data(), packed.size(), blocks.data(), blocks.size(), zstd_level);
        if (ZSTD_isError(n))
            throw Error(m_shown + ": zstd: " + ZSTD_getErrorName(n));
        packed.resize(n);
    }
    void set_attributes(const Attributes& attributes) override { m_options.attributes = attributes; }
    std::vector<BlockLevelStats> block_stats() const override { return m_levels.stats(); }
    void close() override;

private:
    std::map<std::string, std::string> entries() const
    {
        std::map<std::string, std::string> kv{{"KTXwriter", m_options.software},
                                              {"KTXorientation", "rd"},
                                              {"wrapmodes", m_options.wrap_modes}};
        for (const auto& [key, value] : m_options.attributes)
            kv[key] = value;
        for (const auto& [key, value] : m_options.user_attributes)
            kv[key] = value;
        if (!m_options.date_time.empty())
            kv["DateTime"] = m_options.date_time;
        return kv;
    }

    std::string m_path, m_shown;
    ContainerOptions m_options;
    BlockLevels m_levels;
    bool m_zstd;
    std::vector<std::vector<uint8_t>> m_packed;  // zstd: each level's
};

void Ktx2Container::close()
{
    const BlockFormatInfo& f = info(m_levels.format());
    const std::vector<BlockLevel>& levels = m_levels.levels();
    const bool srgb = m_options.srgb && f.colour;
    const std::vector<uint8_t> dfd =
        descriptor(f, srgb, f.colour && m_options.colorspace_tag != "raw" && !m_options.normal_map,
                   m_options.alpha_channel >= 0 && m_options.alpha_associated);
    const std::vector<uint8_t> kvd = key_values(entries());
    const size_t n = levels.size();
    const uint64_t dfd_offset = 80 + 24 * n, kvd_offset = dfd_offset + dfd.size();
    const uint64_t align = m_zstd ? 1 : std::lcm(uint64_t(f.block_bytes), uint64_t(4));
    // Level data from the smallest level up, each aligned.
    std::vector<uint64_t> offset(n), length(n);
    uint64_t at = kvd_offset + kvd.size();
    for (size_t l = n; l-- > 0;) {
        at = (at + align - 1) / align * align;
        offset[l] = at;
        length[l] = m_zstd ? m_packed[l].size() : levels[l].blocks.size();
        at += length[l];
    }
    std::vector<uint8_t> h(identifier, identifier + 12);
    put32(h, srgb ? f.vk_srgb : f.vk_unorm);
    put32(h, 1);  // typeSize
    put32(h, uint32_t(levels[0].width));
    put32(h, uint32_t(levels[0].height));
    put32(h, 0);  // pixelDepth
    put32(h, 0);  // layerCount
    put32(h, 1);  // faceCount
    put32(h, uint32_t(n));
    put32(h, m_zstd ? scheme_zstd : scheme_none);
    put32(h, uint32_t(dfd_offset));
    put32(h, uint32_t(dfd.size()));
    put32(h, uint32_t(kvd_offset));
    put32(h, uint32_t(kvd.size()));
    put64(h, 0);  // no supercompression global data
    put64(h, 0);
    for (size_t l = 0; l < n; ++l) {
        put64(h, offset[l]);
        put64(h, length[l]);
        put64(h, levels[l].blocks.size());
    }
    h.insert(h.end(), dfd.begin(), dfd.end());
    h.insert(h.end(), kvd.begin(), kvd.end());
    static const uint8_t zeros[16] = {};
    std::vector<std::pair<const uint8_t*, size_t>> parts{{h.data(), h.size()}};
    uint64_t written = h.size();
    for (size_t l = n; l-- > 0;) {
        parts.emplace_back(zeros, size_t(offset[l] - written));
        parts.emplace_back(m_zstd ? m_packed[l].data() : levels[l].blocks.data(), size_t(length[l]));
        written = offset[l] + length[l];
    }
    write_parts(m_path, m_shown, parts);
}

}  // namespace

std::unique_ptr<TextureContainer> open_ktx2_container(const std::string& path, const std::string& shown_path,
                                                      const ContainerOptions& options, int64_t width,
                                                      int64_t height)
{
    if (width > UINT32_MAX || height > UINT32_MAX)
        throw Error(shown_path + ": KTX2 cannot store " + std::to_string(width) + "x" + std::to_string(height));
    return std::make_unique<Ktx2Container>(path, shown_path, options);
}

}  // namespace mip::detail
