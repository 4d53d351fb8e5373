// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "read_blocks.h"

#include "fuzz_util.h"

#include "mip/block/bc.h"
#include "mip/strip/tile_cache.h"
#include "mip/texture/block_texture.h"

namespace fuzz {

namespace {

constexpr int64_t max_bytes = int64_t(64) << 20;

void check_levels(const mip::BlockTexture& t, uint64_t file_bytes)
{
    check(!t.levels.empty(), "no levels");
    check(t.file_bytes == file_bytes, "file size");
    for (size_t l = 0; l < t.levels.size(); ++l) {
        const mip::StoredBlockLevel& level = t.levels[l];
        check(level.width > 0 && level.height > 0, "empty level");
        check(level.bytes == uint64_t(mip::block_level_bytes(t.format, level.width, level.height)), "level bytes");
        check(level.offset <= file_bytes && level.length <= file_bytes - level.offset, "level past the file");
        if (l > 0)
            check(level.width == std::max<int64_t>(1, t.levels[l - 1].width / 2) &&
                      level.height == std::max<int64_t>(1, t.levels[l - 1].height / 2),
                  "a level that does not halve the one before");
    }
}

}  // namespace

void read_blocks(const std::string& name, const uint8_t* data, size_t size)
{
    const std::string path = put(name, data, size);
    clean(path, [&] {
        const mip::BlockTexture header = mip::read_block_header(path);
        check_levels(header, size);
        for (const mip::StoredBlockLevel& level : header.levels)
            check(level.blocks.empty(), "the header read a level");
        clean(path, [&] {
            const mip::BlockTexture t = mip::read_block_texture(path, max_bytes);
            check_levels(t, size);
            check(t.levels.size() == header.levels.size(), "levels differ from the header's");
            for (size_t l = 0; l < t.levels.size(); ++l) {
                check(t.levels[l].blocks.size() == t.levels[l].bytes, "a level of another size");
                if (t.levels[l].bytes <= (uint64_t(1) << 20) && mip::info(t.format).encoded)
                    (void)mip::decode_level(t, l);
            }
        });
        clean(path, [&] {
            mip::TileCache cache(path, colors(), 1 << 20, max_bytes);
            check(size_t(cache.levels()) == header.levels.size(), "the tile cache's levels differ");
            int reads = 0;
            for (int l = 0; l < cache.levels() && reads < 64; ++l) {
                for (int64_t y = 0; y < cache.height(l) && reads < 64; y += cache.tile_height())
                    for (int64_t x = 0; x < cache.width(l) && reads < 64; x += cache.tile_width(), ++reads)
                        (void)cache.texel(l, x, y);
                cache.collect();
            }
        });
    });
}

}  // namespace fuzz
