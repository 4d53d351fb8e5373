// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// mip_limits: the parts a mkmip job cannot go below, timed alone.
//   mip_limits empty             returns at once: the start-up of a program linked
//                                like mkmip (libmip, OpenColorIO, libtiff, libpng,
//                                OpenEXR, libdeflate, libxxhash; not OpenImageIO, which libmip
//                                loads only when it needs it), measured by the caller
//   mip_limits decode FILE       decodes FILE as mkmip does (libmip's reader: its
//                                own type, all threads; TIFF, PNG and OpenEXR with
//                                their codecs directly), without hashing; prints
//                                seconds
//   mip_limits compress FILE.tx [THREADS]
//                                loads every level of a texture made by mkmip as
//                                its stored bytes (not timed), then compresses and
//                                writes them as mkmip's texture writer does; prints
//                                seconds
// In-process times exclude start-up, so a job's limit is the sum of the three.

#include "mip/color/color.h"
#include "mip/io/image_io.h"
#include "mip/texture/texture_writer.h"

#include <tiffio.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

int decode(const std::string& path)
{
    const auto start = Clock::now();
    try {
        const mip::StoredImage image = mip::read_stored(path);
        std::printf("%.4f\n", seconds_since(start));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "mip_limits: %s\n", e.what());
        return 1;
    }
    return 0;
}

struct Level {
    int64_t width = 0, height = 0;
    std::vector<unsigned char> pixels;
};

// Every directory of an 8-bit tiled TIFF, as stored (libtiff, not timed).
bool read_levels(const std::string& path, std::vector<Level>& levels, int& channels, int& tile)
{
    TIFF* tif = TIFFOpen(path.c_str(), "r");
    if (!tif)
        return false;
    bool ok = true;
    do {
        uint32_t w = 0, h = 0, tw = 0, th = 0;
        uint16_t spp = 1, bits = 8;
        TIFFGetField(tif, TIFFTAG_IMAGEWIDTH, &w);
        TIFFGetField(tif, TIFFTAG_IMAGELENGTH, &h);
        TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLESPERPIXEL, &spp);
        TIFFGetFieldDefaulted(tif, TIFFTAG_BITSPERSAMPLE, &bits);
        ok = TIFFIsTiled(tif) && TIFFGetField(tif, TIFFTAG_TILEWIDTH, &tw) && TIFFGetField(tif, TIFFTAG_TILELENGTH, &th) &&
             tw == th && bits == 8;
        if (!ok)
            break;
        channels = spp;
        tile = int(tw);
        Level l;
        l.width = w;
        l.height = h;
        l.pixels.resize(size_t(w) * size_t(h) * spp);
        std::vector<unsigned char> t(size_t(tw) * th * spp);
        for (uint32_t y0 = 0; ok && y0 < h; y0 += th)
            for (uint32_t x0 = 0; ok && x0 < w; x0 += tw) {
                ok = TIFFReadTile(tif, t.data(), x0, y0, 0, 0) >= 0;
                for (uint32_t y = y0; ok && y < std::min(h, y0 + th); ++y)
                    std::copy_n(&t[size_t(y - y0) * tw * spp], size_t(std::min(tw, w - x0)) * spp,
                                &l.pixels[(size_t(y) * w + x0) * spp]);
            }
        levels.push_back(std::move(l));
    } while (ok && TIFFReadDirectory(tif));
    TIFFClose(tif);
    return ok && !levels.empty();
}

int compress(const std::string& path, int threads)
{
    std::vector<Level> levels;
    int channels = 0, tile = 0;
    if (!read_levels(path, levels, channels, tile)) {
        std::fprintf(stderr, "mip_limits: %s: compress expects an 8-bit tiled TIFF texture\n", path.c_str());
        return 1;
    }
    const mip::ColorConfig colors = mip::ColorConfig::load("");
    mip::TextureWriteOptions o;
    o.colorspace = colors.resolve("srgb");
    o.alpha_channel = channels == 4 || channels == 2 ? channels - 1 : -1;
    o.tile_width = tile;
    o.tile_height = tile;
    o.threads = threads;
    const std::string out = path + ".limits.tx";
    std::vector<mip::EncodedLevel> encoded;
    for (const Level& l : levels)
        encoded.push_back({l.width, l.height, l.pixels.data()});
    const auto start = Clock::now();
    try {
        mip::write_encoded_texture(out, encoded, colors, o, std::vector<double>(size_t(channels), 0.5));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "mip_limits: %s\n", e.what());
        return 1;
    }
    std::printf("%.4f\n", seconds_since(start));
    std::remove(out.c_str());
    return 0;
}

}  // namespace

int main(int argc, char** argv)
{
    const std::string mode = argc > 1 ? argv[1] : "";
    if (mode == "empty" && argc == 2)
        return 0;
    if (mode == "decode" && argc == 3)
        return decode(argv[2]);
    if (mode == "compress" && (argc == 3 || argc == 4))
        return compress(argv[2], argc == 4 ? std::atoi(argv[3]) : 0);
    std::fprintf(stderr, "usage: mip_limits empty | decode FILE | compress FILE.tx [THREADS]\n");
    return 2;
}
