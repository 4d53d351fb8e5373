// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// mip_limits: the parts a mkmip job cannot go below, timed alone.
//   mip_limits empty             returns at once: the start-up of a program linked
//                                like mkmip (libmip, OpenImageIO, OpenColorIO,
//                                libtiff, libdeflate), measured by the caller
//   mip_limits decode FILE       decodes FILE as mkmip does (libmip's reader: its
//                                own type, all threads; strip TIFFs through libtiff
//                                on every thread, the rest through OpenImageIO),
//                                without hashing; prints seconds
//   mip_limits compress FILE.tx [THREADS]
//                                loads every level of a texture made by mkmip as
//                                its stored bytes (not timed), then compresses and
//                                writes them as mkmip's TIFF writer does; prints
//                                seconds
// In-process times exclude start-up, so a job's limit is the sum of the three.

#include "internal/tiff_writer.h"
#include "mip/image_io.h"
#include "mip/parallel.h"

#include <OpenImageIO/imageio.h>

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
    mip::ReadOptions options;
    options.keep_stored = true;
    try {
        const mip::LoadedImage image = mip::load_stored(path, options, false);
        std::printf("%.4f\n", seconds_since(start));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "mip_limits: %s\n", e.what());
        return 1;
    }
    return 0;
}

int compress(const std::string& path, int threads)
{
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
        std::fprintf(stderr, "mip_limits: %s: %s\n", path.c_str(), OIIO::geterror().c_str());
        return 1;
    }
    std::vector<std::vector<unsigned char>> levels;
    std::vector<OIIO::ImageSpec> specs;
    for (int l = 0; in->seek_subimage(0, l); ++l) {
        specs.push_back(in->spec());
        levels.emplace_back(specs.back().image_bytes(true));
        if (!in->read_image(0, l, 0, specs.back().nchannels, specs.back().format, levels.back().data())) {
            std::fprintf(stderr, "mip_limits: %s: %s\n", path.c_str(), in->geterror().c_str());
            return 1;
        }
    }
    const OIIO::ImageSpec& s0 = specs.at(0);
    if (s0.format != OIIO::TypeDesc::UINT8) {
        std::fprintf(stderr, "mip_limits: %s: compress expects an 8-bit texture\n", path.c_str());
        return 1;
    }
    mip::detail::TiffTextureOptions o;
    o.channels = s0.nchannels;
    o.alpha_channel = s0.alpha_channel;
    o.tile_width = s0.tile_width;
    o.tile_height = s0.tile_height;
    o.threads = threads;
    const std::string out = path + ".limits.tx";
    const auto start = Clock::now();
    {
        mip::detail::TiffTextureWriter writer(out, out, o, false);
        for (size_t l = 0; l < levels.size(); ++l) {
            const int64_t w = specs[l].width, h = specs[l].height;
            writer.begin_level(w, h);
            const size_t row_bytes = size_t(w) * size_t(o.channels);
            for (int64_t y = 0; y < h; y += o.tile_height)
                writer.write_band(levels[l].data() + size_t(y) * row_bytes, y, std::min<int64_t>(o.tile_height, h - y));
            writer.end_level();
        }
        writer.close();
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
