// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// DDS, as Direct3D's "Programming Guide for DDS" lays it out: "DDS ", the
// 124-byte DDS_HEADER (its pixel format a FourCC), then DX10's 20-byte
// DDS_HEADER_DXT10 when the format needs it, then every level's blocks,
// level 0 first. The legacy FourCCs (DXT1, DXT5, ATI1, ATI2) name the UNORM
// formats, which every reader takes; sRGB formats and BC7 exist only as DXGI
// formats, so they get the DX10 header, whose alpha mode also says
// premultiplied.
// DDS has no place for metadata.

#include "mip/core/error.h"
#include "texture/block_levels.h"
#include "texture/texture_container.h"

namespace mip::detail {

namespace {

constexpr uint32_t caps = 0x1, height_flag = 0x2, width_flag = 0x4, pixelformat = 0x1000, mipmapcount = 0x20000,
                   linearsize = 0x80000;
constexpr uint32_t ddpf_fourcc = 0x4;
constexpr uint32_t caps_complex = 0x8, caps_texture = 0x1000, caps_mipmap = 0x400000;
constexpr uint32_t dimension_texture2d = 3;
constexpr uint32_t alpha_straight = 1, alpha_premultiplied = 2, alpha_opaque = 3;

uint32_t fourcc(std::string_view code)
{
    return uint32_t(uint8_t(code[0])) | uint32_t(uint8_t(code[1])) << 8 | uint32_t(uint8_t(code[2])) << 16 |
           uint32_t(uint8_t(code[3])) << 24;
}

class DdsContainer final : public TextureContainer {
public:
    DdsContainer(const std::string& path, const std::string& shown, const ContainerOptions& o)
        : m_path(path), m_shown(shown), m_options(o), m_levels(o, shown)
    {
    }
    static void check(const std::string& shown, const ContainerOptions& o)
    {
        if (o.block_format && is_astc(*o.block_format))
            throw UsageError(shown + ": DDS has no standard ASTC format (write .ktx2)");
    }
    TileCodec codec() override { return m_levels.codec(); }
    void begin_level(int level, int64_t width, int64_t height) override
    {
        m_levels.begin_level(level, width, height);
    }
    void end_level(int level) override { m_levels.end_level(level); }
    void set_attributes(const Attributes&) override {}
    std::vector<BlockLevelStats> block_stats() const override { return m_levels.stats(); }

    void close() override
    {
        const BlockFormatInfo& f = info(m_levels.format());
        const std::vector<BlockLevel>& levels = m_levels.levels();
        const bool srgb = m_options.srgb && f.colour;
        const bool dx10 = srgb || f.fourcc.empty();
        std::vector<uint8_t> h;
        put32(h, fourcc("DDS "));
        put32(h, 124);
        const bool mips = levels.size() > 1;
        put32(h, caps | height_flag | width_flag | pixelformat | linearsize | (mips ? mipmapcount : 0));
        put32(h, uint32_t(levels[0].height));
        put32(h, uint32_t(levels[0].width));
        put32(h, uint32_t(levels[0].blocks.size()));
        put32(h, 0);  // depth
        put32(h, uint32_t(levels.size()));
        for (int i = 0; i < 11; ++i)
            put32(h, 0);
        put32(h, 32);  // DDS_PIXELFORMAT
        put32(h, ddpf_fourcc);
        put32(h, fourcc(dx10 ? "DX10" : f.fourcc));
        for (int i = 0; i < 5; ++i)
            put32(h, 0);
        put32(h, caps_texture | (mips ? caps_complex | caps_mipmap : 0));
        for (int i = 0; i < 4; ++i)
            put32(h, 0);  // caps2, caps3, caps4, reserved2
        if (dx10) {
            put32(h, srgb ? f.dxgi_srgb : f.dxgi_unorm);
            put32(h, dimension_texture2d);
            put32(h, 0);  // miscFlag
            put32(h, 1);  // arraySize
            const uint32_t alpha = m_options.alpha_channel < 0 ? alpha_opaque
                                   : m_options.alpha_associated ? alpha_premultiplied
                                                                : alpha_straight;
            put32(h, alpha);
        }
        std::vector<std::pair<const uint8_t*, size_t>> parts{{h.data(), h.size()}};
        for (const BlockLevel& level : levels)
            parts.emplace_back(level.blocks.data(), level.blocks.size());
        write_parts(m_path, m_shown, parts);
    }

private:
    std::string m_path, m_shown;
    ContainerOptions m_options;
    BlockLevels m_levels;
};

}  // namespace

std::unique_ptr<TextureContainer> open_dds_container(const std::string& path, const std::string& shown_path,
                                                     const ContainerOptions& options, int64_t width, int64_t height)
{
    if (width > UINT32_MAX || height > UINT32_MAX)
        throw Error(shown_path + ": DDS cannot store " + std::to_string(width) + "x" + std::to_string(height));
    DdsContainer::check(shown_path, options);
    return std::make_unique<DdsContainer>(path, shown_path, options);
}

}  // namespace mip::detail
