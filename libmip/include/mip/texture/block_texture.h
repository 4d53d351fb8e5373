// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// A DDS or KTX2 file of block-compressed levels read back: its block format,
// whether the format is sRGB, each level's place in the file and its blocks
// (KTX2's zstd levels decompressed) and, for KTX2, its key/value data. What mkmip writes and what
// other tools write in the same formats (DDS: the legacy FourCCs DXT1, DXT3,
// DXT5, ATI1/BC4U, ATI2/BC5U and DX10's DXGI formats; KTX2: the VkFormats of
// block_format_table) read alike; anything else is refused in one line.

#include "mip/block/block_format.h"
#include "mip/io/image_io.h"
#include "mip/texture/texture_writer.h"

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace mip {

struct StoredBlockLevel {
    int64_t width = 0, height = 0;
    uint64_t bytes = 0;               // its blocks': block_level_bytes(format, width, height)
    uint64_t offset = 0, length = 0;  // where the file stores it (zstd-compressed or not)
    std::vector<uint8_t> blocks;      // `bytes` of them; empty from read_block_header
};

struct BlockTexture {
    FileFormat container = FileFormat::Dds;
    BlockFormat format = BlockFormat::BC1;
    bool srgb = false;
    bool premultiplied = false;  // the file says its colour is premultiplied by alpha
    bool zstd = false;           // KTX2 levels supercompressed with zstd
    uint64_t file_bytes = 0;
    std::vector<StoredBlockLevel> levels;
    std::vector<std::pair<std::string, std::string>> metadata;  // KTX2's key/value data
};

// The header alone, no level read (their `blocks` empty): every level's place
// checked against the file's length, and a zstd level's frame header against
// the level's size. Throws mip::Error "PATH: what is wrong".
BlockTexture read_block_header(const std::string& path);

// The header and every level's blocks. Refused before anything is allocated
// when level 0 at float (width x height x the format's channels x 4 bytes,
// the measure of check_memory_cap) is over max_bytes (0 or less: the default
// cap, memory_cap()).
BlockTexture read_block_texture(const std::string& path, int64_t max_bytes = 0);

// What read_texture_header says of other files, for a path whose extension
// names DDS or KTX2 (format_name "ktx2 bc7 srgb", data_type the block
// format, untiled); nullopt for any other path. Throws mip::Error as
// read_block_texture does.
std::optional<TextureHeader> block_texture_header(const std::string& path, BlockFormat* format = nullptr);

// A level's texels, info(texture.format).channels values each, row by row:
// 8-bit codes, or for bc6h half floats' bits in native order (two bytes).
std::vector<uint8_t> decode_level(const BlockTexture& texture, size_t level);

}  // namespace mip
