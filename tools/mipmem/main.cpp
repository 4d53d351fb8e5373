// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// mipmem: the exact memory cost of MIP pyramids, ripmaps, tiles and block
// formats, for a size or for existing texture files, and of the tiles a texstrip
// render touched. The accounting is in libmip (mip/memory.h).

#include "mip/core/error.h"
#include "mip/io/image_io.h"
#include "mip/jobs/udim_set.h"
#include "mip/core/json.h"
#include "mip/texture/block_texture.h"
#include "mip/texture/memory.h"
#include "mip/texture/touched_report.h"
#include "mip/core/pixel_type.h"
#include "mip/version.h"

#include "common/cli.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <optional>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Options {
    std::vector<std::string> files;
    std::string size;  // WxH
    int channels = 4;
    std::string data_type = "uint8";
    std::vector<int64_t> tile;
    bool ripmap = false;
    int levels = 0;
    std::string block = "none";
    std::string touched;
    bool json = false;
};

void add_options(CLI::App& app, Options& o)
{
    app.add_option("files", o.files, "Texture files to account for (headers only; pixels are not decoded)");
    app.add_option("--size", o.size, "Account for a WxH texture instead of files, e.g. 4096x4096");
    app.add_option("--channels", o.channels, "Channels per texel with --size (default 4)")
        ->check(mip::cli::positive());
    app.add_option("--data-type", o.data_type,
                   "Channel type with --size: " + mip::pixel_type_names() + " (default uint8)");
    app.add_option("--tile", o.tile, "Tile width and height (default: untiled for --size, the file's tiles for files)")
        ->expected(2);
    app.add_flag("--ripmap", o.ripmap, "Every pair of per-axis levels (w>>i, h>>j) instead of a MIP pyramid (--size only)");
    app.add_option("--levels", o.levels, "At most N levels (per axis for a ripmap; default: down to 1x1)")
        ->check(mip::cli::positive());
    std::string blocks;
    for (const mip::BlockFormatInfo& b : mip::block_format_table)
        blocks += std::string(blocks.empty() ? "" : ", ") + std::string(b.name) +
                  (b.block_bytes ? " (" + std::to_string(b.block_bytes) + " B/4x4)" : "");
    app.add_option("--block", o.block, "Block compression: " + blocks + " (default none)");
    app.add_option("--touched", o.touched,
                   "A texstrip --json report: print the tiles and bytes the render touched next to the full pyramid");
    app.add_flag("--json", o.json, "Print JSON on stdout instead of the table");
}

struct Size {
    uint64_t width, height;
};

uint64_t parse_count(const std::string& text, const std::string& what)
{
    if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos)
        throw mip::UsageError(what + " '" + text + "' is not a positive whole number");
    errno = 0;
    char* end = nullptr;
    const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
    if (errno == ERANGE)
        throw mip::Error(what + " '" + text + "' overflows 64 bits");
    if (v == 0)
        throw mip::UsageError(what + " '" + text + "' is zero");
    return v;
}

Size parse_size(const std::string& text)
{
    const size_t x = text.find_first_of("xX");
    if (x == std::string::npos)
        throw mip::UsageError("--size '" + text + "': expected WxH");
    return {parse_count(text.substr(0, x), "width"), parse_count(text.substr(x + 1), "height")};
}

mip::StorageOptions storage_for(const Options& o, uint64_t pixel_bytes, uint64_t tw, uint64_t th)
{
    mip::StorageOptions s;
    s.pixel_bytes = pixel_bytes;
    s.tile_width = tw;
    s.tile_height = th;
    s.block = *mip::parse_block_format(o.block);
    if (!o.tile.empty()) {
        if (o.tile[0] < 0 || o.tile[1] < 0)
            throw mip::UsageError("--tile " + std::to_string(o.tile[0]) + " " + std::to_string(o.tile[1]) +
                                  ": tile sizes must be positive (0 0 for untiled)");
        s.tile_width = uint64_t(o.tile[0]);
        s.tile_height = uint64_t(o.tile[1]);
    }
    return s;
}

std::string read_text(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw mip::Error(path + ": cannot open");
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

std::vector<mip::LevelShape> shapes_of(const mip::TextureHeader& h)
{
    std::vector<mip::LevelShape> shapes;
    for (size_t i = 0; i < h.level_sizes.size(); ++i)
        shapes.push_back({h.level_sizes[i].first, h.level_sizes[i].second, int(i), int(i)});
    return shapes;
}

int run_size(const Options& o)
{
    const Size size = parse_size(o.size);
    const auto type = mip::parse_pixel_type(o.data_type);
    if (!type)
        throw mip::UsageError("unknown data type '" + o.data_type + "' (" + mip::pixel_type_names() + ")");
    const mip::TextureShape shape{size.width, size.height, o.channels, *type, o.ripmap, o.levels};
    const mip::MemoryReport r = mip::account(shape, storage_for(o, 0, 0, 0));
    if (o.json)
        std::printf("%s\n", mip::to_json(r, o.ripmap).dump(2).c_str());
    else
        std::printf("%s", mip::format_table(r, o.ripmap).c_str());
    return 0;
}

// The files named, a UDIM pattern's tiles (tex.<UDIM>.tx) in their place.
std::vector<std::string> expanded(const std::vector<std::string>& files)
{
    std::vector<std::string> out;
    for (const std::string& file : files) {
        if (!mip::names_udim_set(file)) {
            out.push_back(file);
            continue;
        }
        for (std::string& tile : mip::expand_udim_pattern(file))
            out.push_back(std::move(tile));
    }
    return out;
}

int run_files(const Options& o)
{
    mip::Json all = mip::Json::array();
    uint64_t set_bytes = 0, set_padded = 0, set_disk = 0;
    const std::vector<std::string> files = expanded(o.files);
    for (const std::string& file : files) {
        mip::BlockFormat format = mip::BlockFormat::None;
        const std::optional<mip::TextureHeader> block_header = mip::block_texture_header(file, &format);
        const bool blocks = block_header.has_value();
        const mip::TextureHeader h = blocks ? *block_header : mip::read_texture_header(file);
        std::vector<mip::LevelShape> shapes = shapes_of(h);
        if (o.levels > 0 && shapes.size() > size_t(o.levels))
            shapes.resize(size_t(o.levels));
        mip::MemoryReport r;
        try {
            mip::StorageOptions storage = storage_for(o, h.pixel_bytes, h.tile_width, h.tile_height);
            if (blocks && o.block == "none")
                storage.block = format;
            r = mip::account(shapes, storage);
        } catch (const mip::UsageError& e) {
            throw mip::UsageError(file + ": " + e.what());
        } catch (const mip::Error& e) {
            throw mip::Error(file + ": " + e.what());
        }
        if (o.json) {
            mip::Json j = mip::to_json(r, false);
            mip::Json entry = mip::Json::object();
            entry["file"] = file;
            entry["file_bytes"] = h.file_bytes;
            entry["channels"] = h.channels;
            entry["data_type"] = h.data_type;
            entry["tile_width"] = h.tile_width;
            entry["tile_height"] = h.tile_height;
            for (auto it = j.begin(); it != j.end(); ++it)
                entry[it.key()] = it.value();
            all.push_back(std::move(entry));
        } else {
            std::printf("%s: %s, %d channel%s %s, %zu level%s, %s; %llu bytes on disk\n", file.c_str(),
                        h.format_name.c_str(), h.channels, h.channels == 1 ? "" : "s", h.data_type.c_str(),
                        h.level_sizes.size(), h.level_sizes.size() == 1 ? "" : "s",
                        h.tile_width ? (std::to_string(h.tile_width) + "x" + std::to_string(h.tile_height) + " tiles").c_str()
                        : blocks     ? "whole blocks"
                                     : "scanlines",
                        (unsigned long long)h.file_bytes);
            std::printf("%s\n", mip::format_table(r, false).c_str());
        }
        if (set_padded + r.total_padded_bytes < set_padded || set_disk + h.file_bytes < set_disk)
            throw mip::Error("the files' total overflows 64 bits");
        set_bytes += r.total_bytes;
        set_padded += r.total_padded_bytes;
        set_disk += h.file_bytes;
    }
    if (!o.json && files.size() > 1)
        std::printf("all %zu files: %llu bytes, %llu padded; %llu bytes on disk\n", files.size(),
                    (unsigned long long)set_bytes, (unsigned long long)set_padded, (unsigned long long)set_disk);
    if (o.json)
        std::printf("%s\n", all.dump(2).c_str());
    return 0;
}

// texstrip --json carries {"tile_cache": {"file", "tiles_read", "tiles_in_file",
// "bytes_read", "tile_bytes"}}: the working set the render needed resident.
int run_touched(const Options& o)
{
    const mip::TouchedTiles touched = mip::parse_touched_report(read_text(o.touched), o.touched);
    const std::string& file = touched.file;
    const uint64_t tiles_read = touched.tiles_read, tiles_in_file = touched.tiles_in_file;
    const uint64_t bytes_read = touched.bytes_read;
    // The full pyramid, from the texture's own header when it is at hand.
    mip::Json out = mip::Json::object();
    out["file"] = file;
    out["tiles_read"] = tiles_read;
    out["tiles_in_file"] = tiles_in_file;
    out["bytes_read"] = bytes_read;
    out["tile_fraction"] = tiles_in_file ? double(tiles_read) / double(tiles_in_file) : 0.0;
    if (!touched.levels.empty()) {
        mip::Json levels = mip::Json::array();
        for (const mip::TouchedLevel& l : touched.levels)
            levels.push_back({{"level", l.level}, {"tiles", l.tiles}, {"tiles_touched", l.touched},
                              {"share", l.tiles ? double(l.touched) / double(l.tiles) : 0.0}});
        out["levels"] = std::move(levels);
    }
    uint64_t resident = 0, full = 0, file_bytes = 0;
    bool have_header = false;
    try {
        const mip::TextureHeader h = mip::read_texture_header(file);
        const mip::MemoryReport r = mip::account(shapes_of(h), storage_for(o, h.pixel_bytes, h.tile_width, h.tile_height));
        if (h.tile_width && h.tile_height)
            resident = mip::checked_mul(tiles_read, mip::checked_mul(mip::checked_mul(h.tile_width, h.tile_height), h.pixel_bytes));
        full = r.total_padded_bytes;
        file_bytes = h.file_bytes;
        have_header = true;
        out["resident_bytes"] = resident;
        out["full_pyramid_bytes"] = full;
        out["file_bytes"] = file_bytes;
    } catch (const mip::Error&) {
        // The texture is not at hand (another machine's report): tiles and bytes read only.
    }
    if (o.json) {
        std::printf("%s\n", out.dump(2).c_str());
        return 0;
    }
    std::printf("%s\n", file.c_str());
    std::printf("  tiles touched   %llu of %llu (%.2f%%)\n", (unsigned long long)tiles_read,
                (unsigned long long)tiles_in_file, tiles_in_file ? 100.0 * double(tiles_read) / double(tiles_in_file) : 0.0);
    std::printf("  bytes read      %llu (from disk, as stored)\n", (unsigned long long)bytes_read);
    for (const mip::TouchedLevel& l : touched.levels)
        std::printf("  level %-2d        %llu of %llu tiles (%.1f%%)\n", l.level, (unsigned long long)l.touched,
                    (unsigned long long)l.tiles, l.tiles ? 100.0 * double(l.touched) / double(l.tiles) : 0.0);
    if (have_header) {
        std::printf("  working set     %llu bytes decoded (touched tiles)\n", (unsigned long long)resident);
        std::printf("  full pyramid    %llu bytes decoded (every tile of every level); %llu on disk\n",
                    (unsigned long long)full, (unsigned long long)file_bytes);
        std::printf("  resident share  %.2f%%\n", full ? 100.0 * double(resident) / double(full) : 0.0);
    } else {
        std::printf("  (texture file not found here: no full-pyramid figures)\n");
    }
    return 0;
}

int run(const Options& o)
{
    if (!mip::parse_block_format(o.block))
        throw mip::UsageError("unknown block format '" + o.block + "'");
    if (!o.tile.empty() && o.tile.size() != 2)
        throw mip::UsageError("--tile takes a width and a height");
    const int modes = int(!o.size.empty()) + int(!o.files.empty()) + int(!o.touched.empty());
    if (modes != 1)
        throw mip::UsageError("give exactly one of --size WxH, texture files, or --touched STRIP.json");
    if (o.ripmap && o.size.empty())
        throw mip::UsageError("--ripmap goes with --size (files have the levels they have)");
    if (!o.size.empty())
        return run_size(o);
    if (!o.touched.empty())
        return run_touched(o);
    return run_files(o);
}

}  // namespace

int main(int argc, char** argv)
{
    CLI::App app("mipmem: the exact memory cost of MIP pyramids, ripmaps, tiles and block formats.", "mipmem");
    app.set_version_flag("--version", "mipmem (mipkit) " MIP_VERSION_STRING);
    Options options;
    add_options(app, options);
    return mip::cli::main(app, argc, argv, [&] { return run(options); });
}
