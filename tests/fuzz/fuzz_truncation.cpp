// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
// No reader invents pixels: a file that reads is cut at five points (a
// quarter, half, three quarters, the last byte, and one the bytes choose),
// and each cut either fails by the error contract or reads as exactly the
// whole file's image (what it lost was not pixels: a PNG's chunks after
// IEND, a BMP's last padding). The first byte picks the format, by name:
// every direct reader, two through OpenImageIO's module, DDS and KTX2.
#include "fuzz_util.h"

#include "io/loaded_image.h"
#include "mip/texture/block_texture.h"

#include <array>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

namespace {

constexpr int64_t max_bytes = int64_t(64) << 20;

// What a read gave, as bytes to compare.
std::optional<std::string> read(const std::string& path, bool blocks)
{
    std::optional<std::string> out;
    fuzz::clean(path, [&] {
        std::string got;
        if (blocks) {
            const mip::BlockTexture t = mip::read_block_texture(path, max_bytes);
            got = std::to_string(int(t.format)) + " " + std::to_string(t.srgb) + " ";
            for (const mip::StoredBlockLevel& l : t.levels)
                got += std::to_string(l.width) + "x" + std::to_string(l.height) + ":" +
                       std::string(l.blocks.begin(), l.blocks.end());
        } else {
            mip::LoadOptions o;
            o.threads = 1;
            o.max_bytes = max_bytes;
            mip::LoadedImage f = mip::load_stored(path, o, false);
            mip::finish_loading(f, 1);
            got = std::to_string(f.width) + "x" + std::to_string(f.height) + "x" + std::to_string(f.channels) + " " +
                  std::to_string(int(f.stored_type)) + " ";
            got.append(reinterpret_cast<const char*>(f.stored.data()), f.stored.size());
            got.append(reinterpret_cast<const char*>(f.pixels.data()), f.pixels.size() * sizeof(float));
        }
        out = std::move(got);
    });
    return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    static const std::array<const char*, 12> names = {"in.tga", "in.bmp", "in.psd", "in.hdr",
                                                      "in.png", "in.tif", "in.exr", "in.jpg",
                                                      "in.gif", "in.ppm", "in.dds", "in.ktx2"};
    if (size < 3)
        return 0;
    const std::string name = names[data[0] % names.size()];
    const bool blocks = name == "in.dds" || name == "in.ktx2";
    const size_t chosen = size_t(data[1]);
    const uint8_t* file = data + 2;
    const size_t n = size - 2;
    const std::string whole_path = fuzz::put(name, file, n);
    const std::optional<std::string> whole = read(whole_path, blocks);
    if (!whole || n < 2)
        return 0;
    for (const size_t at : {n / 4, n / 2, 3 * n / 4, n - 1, chosen * (n - 1) / 255}) {
        if (at == 0)
            continue;
        const std::string path = fuzz::put("cut_" + name, file, at);
        const std::optional<std::string> cut = read(path, blocks);
        fuzz::check(!cut || *cut == *whole, name + " cut at " + std::to_string(at) + " of " + std::to_string(n) +
                                                " read as another image");
    }
    return 0;
}
