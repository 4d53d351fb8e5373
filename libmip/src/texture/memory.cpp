// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/texture/memory.h"
#include "mip/texture/pyramid.h"

#include "core/enum_table.h"

#include <cstdio>
#include <string>

namespace mip {

uint64_t checked_add(uint64_t a, uint64_t b)
{
    uint64_t r;
    if (__builtin_add_overflow(a, b, &r))
        throw Error("sum " + std::to_string(a) + " + " + std::to_string(b) + " overflows 64 bits");
    return r;
}

uint64_t checked_mul(uint64_t a, uint64_t b)
{
    uint64_t r;
    if (__builtin_mul_overflow(a, b, &r))
        throw Error("product " + std::to_string(a) + " x " + std::to_string(b) + " overflows 64 bits");
    return r;
}

namespace {

std::vector<uint64_t> axis_sizes(uint64_t n, int max_levels)
{
    std::vector<uint64_t> sizes{n};
    while (sizes.back() > 1 && (max_levels <= 0 || int(sizes.size()) < max_levels))
        sizes.push_back(uint64_t(next_level_size(int64_t(sizes.back()))));
    return sizes;
}

uint64_t ceil_div(uint64_t a, uint64_t b) { return a / b + (a % b != 0); }

}  // namespace

std::vector<LevelShape> pyramid_shapes(uint64_t width, uint64_t height, bool ripmap, int max_levels)
{
    if (width == 0 || height == 0)
        throw UsageError("size " + std::to_string(width) + "x" + std::to_string(height) + " is empty");
    std::vector<LevelShape> shapes;
    if (ripmap) {
        const std::vector<uint64_t> xs = axis_sizes(width, max_levels), ys = axis_sizes(height, max_levels);
        for (size_t j = 0; j < ys.size(); ++j)
            for (size_t i = 0; i < xs.size(); ++i)
                shapes.push_back({xs[i], ys[j], int(i), int(j)});
        return shapes;
    }
    for (int level = 0;; ++level) {
        shapes.push_back({width, height, level, level});
        if ((width == 1 && height == 1) || (max_levels > 0 && int(shapes.size()) >= max_levels))
            break;
        width = uint64_t(next_level_size(int64_t(width)));
        height = uint64_t(next_level_size(int64_t(height)));
    }
    return shapes;
}

MemoryReport account(const std::vector<LevelShape>& levels, const StorageOptions& storage)
{
    const bool tiled = storage.tile_width > 0 && storage.tile_height > 0;
    const BlockFormatInfo& f = info(storage.block);
    const uint64_t block_bytes = uint64_t(f.block_bytes), bw = uint64_t(f.block_width),
                   bh = uint64_t(f.block_height);
    if (block_bytes && tiled && (storage.tile_width % bw || storage.tile_height % bh))
        throw UsageError("tiles of " + std::to_string(storage.tile_width) + "x" +
                         std::to_string(storage.tile_height) + " do not hold whole " + std::to_string(bw) + "x" +
                         std::to_string(bh) + " blocks");
    MemoryReport r;
    for (const LevelShape& s : levels) {
        LevelCost c;
        c.shape = s;
        c.texels = checked_mul(s.width, s.height);
        if (block_bytes) {
            // Nominal bytes at the format's rate (block_bytes per block of
            // texels), rounded up to a whole byte; the real cost is whole blocks.
            c.bytes = ceil_div(checked_mul(c.texels, block_bytes), bw * bh);
            const uint64_t blocks = checked_mul(ceil_div(s.width, bw), ceil_div(s.height, bh));
            c.padded_bytes = checked_mul(blocks, block_bytes);
        } else {
            c.bytes = checked_mul(c.texels, storage.pixel_bytes);
            c.padded_bytes = c.bytes;
        }
        if (tiled) {
            c.tiles = checked_mul(ceil_div(s.width, storage.tile_width), ceil_div(s.height, storage.tile_height));
            const uint64_t tile_texels = checked_mul(storage.tile_width, storage.tile_height);
            const uint64_t tile_bytes = block_bytes ? tile_texels / (bw * bh) * block_bytes
                                                    : checked_mul(tile_texels, storage.pixel_bytes);
            c.padded_bytes = checked_mul(c.tiles, tile_bytes);
        }
        r.total_texels = checked_add(r.total_texels, c.texels);
        r.total_bytes = checked_add(r.total_bytes, c.bytes);
        r.total_tiles = checked_add(r.total_tiles, c.tiles);
        r.total_padded_bytes = checked_add(r.total_padded_bytes, c.padded_bytes);
        r.levels.push_back(c);
    }
    if (!r.levels.empty())
        r.level0_bytes = r.levels.front().bytes;
    r.overhead = r.level0_bytes ? double(r.total_bytes) / double(r.level0_bytes) - 1.0 : 0.0;
    return r;
}

MemoryReport account(const TextureShape& t, StorageOptions storage)
{
    if (t.channels <= 0)
        throw UsageError("channels must be positive");
    try {
        storage.pixel_bytes = checked_mul(uint64_t(t.channels), info(t.data_type).bytes);
        return account(pyramid_shapes(t.width, t.height, t.ripmap, t.max_levels), storage);
    } catch (const UsageError&) {
        throw;
    } catch (const Error& e) {
        throw Error(std::to_string(t.width) + "x" + std::to_string(t.height) + ": " + e.what());
    }
}

Json to_json(const MemoryReport& report, bool ripmap)
{
    Json levels = Json::array();
    for (size_t i = 0; i < report.levels.size(); ++i) {
        const LevelCost& c = report.levels[i];
        Json l = Json::object();
        l["level"] = int64_t(i);
        if (ripmap) {
            l["level_x"] = c.shape.level_x;
            l["level_y"] = c.shape.level_y;
        }
        l["width"] = c.shape.width;
        l["height"] = c.shape.height;
        l["texels"] = c.texels;
        l["bytes"] = c.bytes;
        l["tiles"] = c.tiles;
        l["padded_bytes"] = c.padded_bytes;
        levels.push_back(std::move(l));
    }
    Json out = Json::object();
    out["levels"] = std::move(levels);
    out["level0_bytes"] = report.level0_bytes;
    out["total_texels"] = report.total_texels;
    out["total_bytes"] = report.total_bytes;
    out["total_tiles"] = report.total_tiles;
    out["total_padded_bytes"] = report.total_padded_bytes;
    out["overhead"] = report.overhead;
    return out;
}

std::string format_table(const MemoryReport& report, bool ripmap)
{
    std::string out;
    char line[256];
    std::snprintf(line, sizeof line, "%-9s %13s %15s %17s %10s %17s %7s\n", ripmap ? "level x,y" : "level",
                  "size", "texels", "bytes", "tiles", "padded_bytes", "cumul");
    out += line;
    uint64_t running = 0;
    for (size_t i = 0; i < report.levels.size(); ++i) {
        const LevelCost& c = report.levels[i];
        running += c.bytes;  // cannot overflow: bounded by total_bytes
        const std::string level = ripmap ? std::to_string(c.shape.level_x) + "," + std::to_string(c.shape.level_y)
                                         : std::to_string(i);
        const std::string size = std::to_string(c.shape.width) + "x" + std::to_string(c.shape.height);
        std::snprintf(line, sizeof line, "%-9s %13s %15llu %17llu %10llu %17llu %6.2f%%\n", level.c_str(),
                      size.c_str(), (unsigned long long)c.texels, (unsigned long long)c.bytes,
                      (unsigned long long)c.tiles, (unsigned long long)c.padded_bytes,
                      report.total_bytes ? 100.0 * double(running) / double(report.total_bytes) : 100.0);
        out += line;
    }
    std::snprintf(line, sizeof line, "%-9s %13s %15llu %17llu %10llu %17llu\n", "total", "",
                  (unsigned long long)report.total_texels, (unsigned long long)report.total_bytes,
                  (unsigned long long)report.total_tiles, (unsigned long long)report.total_padded_bytes);
    out += line;
    const double padded_overhead =
        report.level0_bytes ? double(report.total_padded_bytes) / double(report.level0_bytes) - 1.0 : 0.0;
    std::snprintf(line, sizeof line,
                  "level 0: %llu bytes; overhead %.4f%% (total / level 0 - 1); padded: %.4f%%\n",
                  (unsigned long long)report.level0_bytes, 100.0 * report.overhead, 100.0 * padded_overhead);
    out += line;
    return out;
}

}  // namespace mip
