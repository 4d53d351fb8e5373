// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// mkmip: image in, tiled MIP-mapped texture out. All the work is in libmip
// (mip/make_texture.h); this file is the command line.

#include "mip/error.h"
#include "mip/filter.h"
#include "mip/make_texture.h"
#include "mip/pixel_type.h"
#include "mip/texture_writer.h"
#include "mip/version.h"
#include "mip/wrap.h"

#include "common/cli.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>
#include <vector>

namespace {

struct Options {
    std::string input;
    std::string output;
    std::string filter = "box";
    std::string wrap;  // both axes; --swrap/--twrap override
    std::string swrap;
    std::string twrap;
    std::vector<int> tile{64, 64};
    std::string data_type;  // empty: the input's
    std::string compression = "zip";
    std::string colorspace;
    std::string colorconfig;
    bool nomipmap = false;
    int threads = 0;
    bool verbose = false;
};


std::string filter_help()
{
    std::string text = "Downsampling filter (default box):" + mip::filter_list_text();
    return text;
}

void add_options(CLI::App& app, Options& o)
{
    const auto wraps = mip::cli::table_check(mip::parse_wrap, mip::wrap_names(), "wrap mode");
    app.add_option("input", o.input, "Input image (any format OpenImageIO reads)")->required();
    app.add_option("-o,--output", o.output,
                   "Output texture: .tx/.tif/.tiff (tiled TIFF) or .exr (tiled OpenEXR)")
        ->required();
    app.add_option("--filter", o.filter, filter_help())
        ->check(mip::cli::table_check(mip::parse_filter, mip::filter_names(), "filter"));
    app.add_option("--wrap", o.wrap,
                   "Wrap mode of both axes, used when filtering and recorded in the file: " +
                       mip::wrap_names() + " (default clamp)")
        ->check(wraps);
    app.add_option("--swrap", o.swrap, "Wrap mode of the horizontal axis (default: --wrap)")
        ->check(wraps);
    app.add_option("--twrap", o.twrap, "Wrap mode of the vertical axis (default: --wrap)")
        ->check(wraps);
    app.add_option("--tile", o.tile, "Tile width and height (default 64 64)")
        ->expected(2)
        ->check(CLI::PositiveNumber);
    app.add_option("-d,--data-type", o.data_type,
                   "Output data type: " + mip::pixel_type_names() +
                       " (default: the input's; half for .exr from 8/16-bit input)")
        ->check(mip::cli::table_check(mip::parse_pixel_type, mip::pixel_type_names(), "data type"));
    std::string compressions;
    for (const mip::FileFormatInfo& f : mip::file_format_table)
        compressions += "\n  " + std::string(f.name) + ": " + std::string(f.compressions);
    app.add_option("--compression", o.compression, "Tile compression (default zip):" + compressions);
    app.add_option("--colorspace", o.colorspace,
                   "Colour space of the input: srgb, linear, raw, or a name in the OCIO config "
                   "(default: the file's tag; else srgb for 8/16-bit, linear for half/float)");
    app.add_option("--colorconfig", o.colorconfig,
                   "OpenColorIO config file (default: $OCIO, else mipkit's built-in config)");
    app.add_flag("--nomipmap", o.nomipmap, "Write level 0 only (tiled, no MIP levels)");
    app.add_option("--threads", o.threads, "Worker threads, 0 = all cores (default 0)")
        ->check(CLI::NonNegativeNumber);
    app.add_flag("-v,--verbose", o.verbose, "Say what was written");
}

mip::WrapMode wrap_of(const std::string& axis, const std::string& both)
{
    const std::string& name = !axis.empty() ? axis : both;
    return name.empty() ? mip::WrapMode::Clamp : *mip::parse_wrap(name);
}

int run(const Options& o)
{
    mip::MakeTextureOptions job;
    job.input = o.input;
    job.output = o.output;
    job.filter = *mip::parse_filter(o.filter);
    job.wrap_s = wrap_of(o.swrap, o.wrap);
    job.wrap_t = wrap_of(o.twrap, o.wrap);
    job.tile_width = o.tile[0];
    job.tile_height = o.tile[1];
    if (!o.data_type.empty())
        job.data_type = mip::parse_pixel_type(o.data_type);
    job.compression = o.compression;
    job.colorspace = o.colorspace;
    job.colorconfig = o.colorconfig;
    job.mipmap = !o.nomipmap;
    job.threads = o.threads;
    job.silence_codec_messages = true;  // errors are ours to report, in one line

    const mip::MakeTextureResult r = mip::make_texture(job);
    if (o.verbose) {
        const auto& [w, h] = r.level_sizes.front();
        std::fprintf(stderr, "mkmip: wrote %s: %lldx%lld, %zu level%s, %d channel%s, %s, %s, %s filter\n",
                     o.output.c_str(), (long long)w, (long long)h, r.level_sizes.size(),
                     r.level_sizes.size() == 1 ? "" : "s", r.channels, r.channels == 1 ? "" : "s",
                     std::string(mip::to_string(r.data_type)).c_str(), r.colorspace.c_str(),
                     o.filter.c_str());
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv)
{
    CLI::App app("mkmip: make a tiled, MIP-mapped texture (TIFF or OpenEXR) from an image, "
                 "filtering in linear light.",
                 "mkmip");
    app.set_version_flag("--version", "mkmip (mipkit) " MIP_VERSION_STRING);
    Options options;
    add_options(app, options);
    return mip::cli::main(app, argc, argv, [&] { return run(options); });
}
