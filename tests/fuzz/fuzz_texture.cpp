// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
// The texture-file readers: the header behind `mipmem FILE` (levels, tiles,
// sizes) and texstrip's tile cache (level and tile tables, tile reads and
// decoding). The bytes are a .tx (TIFF) or, starting as OpenEXR does, an .exr;
// every tile of every level is read, a bounded number of them.
#include "fuzz_util.h"

#include "mip/io/image_io.h"
#include "mip/strip/tile_cache.h"
#include "mip/texture/memory.h"

#include <algorithm>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    const bool exr = size >= 4 && data[0] == 0x76 && data[1] == 0x2f && data[2] == 0x31 && data[3] == 0x01;
    const std::string path = fuzz::put(exr ? "in.exr" : "in.tx", data, size);
    fuzz::clean(path, [&] {
        const mip::TextureHeader h = mip::read_texture_header(path);
        fuzz::check(h.channels > 0 && !h.level_sizes.empty(), "header without channels or levels");
        std::vector<mip::LevelShape> shapes;
        for (size_t i = 0; i < h.level_sizes.size(); ++i)
            shapes.push_back({h.level_sizes[i].first, h.level_sizes[i].second, int(i), int(i)});
        mip::StorageOptions storage;
        storage.pixel_bytes = h.pixel_bytes;
        storage.tile_width = h.tile_width;
        storage.tile_height = h.tile_height;
        try {
            (void)mip::account(shapes, storage);
        } catch (const mip::Error& e) {
            // mipmem names the file in front of the accounting's own message.
            fuzz::check(std::string(e.what()).find('\n') == std::string::npos, "accounting error in two lines");
        }
    });
    fuzz::clean(path, [&] {
        mip::TileCache cache(path, fuzz::colors(), 1 << 20);
        int reads = 0;
        for (int l = 0; l < cache.levels() && reads < 256; ++l) {
            fuzz::check(cache.width(l) > 0 && cache.height(l) > 0, "empty level");
            for (int64_t y = 0; y < cache.height(l) && reads < 256; y += cache.tile_height())
                for (int64_t x = 0; x < cache.width(l) && reads < 256; x += cache.tile_width(), ++reads)
                    (void)cache.texel(l, x, y);
            cache.collect();
        }
    });
    return 0;
}
