// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// texstrip: minification test strips. Renders a scene once per texture
// filtering (or line antialiasing) method, beside a reference, and measures
// each method's error and cost. The work is in libmip (mip/strip.h,
// mip/strip_report.h); this file is the command line.

#include "mip/color/color.h"
#include "mip/core/error.h"
#include "mip/io/image_io.h"
#include "mip/texture/block_texture.h"
#include "mip/core/pixel_type.h"
#include "mip/io/memory_cap.h"
#include "mip/strip/footprints.h"
#include "mip/strip/sample_pattern.h"
#include "mip/strip/sampler.h"
#include "mip/strip/strip.h"
#include "mip/strip/strip_report.h"
#include "mip/core/text_file.h"
#include "mip/version.h"

#include "common/cli.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <unistd.h>
#include <sstream>
#include <string>

namespace {

struct Options {
    std::string texture;
    std::string output;
    std::string scene = "plane";
    std::string methods;
    std::string size = "1024x192";
    double camera_height = 1.0;
    double pitch = 3.0;
    double fov = 60.0;
    double repeat = 1.0;
    std::vector<double> origin{0.0, 0.0};
    std::string lod = "max";
    std::string wrap;  // empty: the texture's own
    int reference_spp = 1024;
    bool error_bands = false;
    bool no_labels = false;
    std::string json;
    std::string plot;
    int threads = 0;
    int64_t cache_mb = 256;
    double time_budget = 2.0;
    mip::ErrorTarget target;
    std::string footprints;
    std::string write_footprints;
    int64_t max_memory = 0;
    bool quiet = false;
    bool convergence = false;
    uint64_t seed = mip::default_pattern_seed;
};

std::string methods_help()
{
    return "Comma-separated methods, one band each, in this order (default: the scene's lookups and ss4, ss16, "
           "ss64).\n"
           "  plane: " + mip::strip_method_names(mip::StripScene::Plane) + "\n"
           "  lines: " + mip::strip_method_names(mip::StripScene::Lines) + "\n"
           "ssN: a regular grid (N square), jitterN: one random point per grid cell (N square), randomN: N uniform "
           "points; N up to " + std::to_string(mip::max_pattern_samples) + ". oiio-*: OpenImageIO's "
           "TextureSystem::texture(), a texture file only";
}

void add_options(CLI::App& app, Options& o)
{
    app.add_option("texture", o.texture,
                   "A tiled MIP-mapped texture (made by mkmip: .tx, .exr, or .dds/.ktx2 blocks, decoded as a GPU "
                   "does) for the plane; without one, a procedural checkerboard with an exact reference");
    app.add_option("-o,--output", o.output, "The strip image (PNG, TIFF, EXR...); without it, only the measures");
    app.add_option("--scene", o.scene, "Scene: " + mip::strip_scene_names() + " (default plane)")
        ->check(mip::cli::table_check(mip::parse_strip_scene, mip::strip_scene_names(), "scene"));
    app.add_option("--methods", o.methods, methods_help());
    app.add_flag("--convergence", o.convergence,
                 "Also render each sampling pattern (ss, jitter, random) at 1, 4, 9, 16, 64 and 256 samples per "
                 "pixel, and report how its error falls: the fitted slope of log rmse against log N and log time "
                 "(in the table, the JSON, and a second chart in --plot)");
    app.add_option("--seed", o.seed, "Seed of the jitterN and randomN points (default 1): the same seed, the same "
                                     "points, for any thread count");
    app.add_option("--size", o.size, "Size of each band, WxH (default 1024x192)");
    app.add_option("--camera-height", o.camera_height, "Plane: camera height above the plane (default 1)");
    app.add_option("--pitch", o.pitch, "Plane: camera pitch below the horizontal, degrees (default 3)");
    app.add_option("--fov", o.fov, "Plane: horizontal field of view, degrees (default 60)");
    app.add_option("--repeat", o.repeat, "Plane: texture repeats per unit of the plane (default 1)");
    app.add_option("--origin", o.origin,
                   "Plane: S,T added to every texture coordinate, moving the texture (default 0,0); whole numbers "
                   "move a periodic texture by whole periods and leave the table as it is")
        ->expected(2)
        ->delimiter(',')
        ->type_name("S,T");
    app.add_option("--wrap", o.wrap,
                   "Plane with a texture file: the wrap mode of both axes instead of the file's: " +
                       mip::wrap_names() + " (a clamp or black texture is warned of: the plane runs far past it)")
        ->check(mip::cli::table_check(mip::parse_wrap, mip::wrap_names(), "wrap mode"));
    app.add_option("--lod", o.lod, "Level of detail from the derivatives: max or length (default max)")
        ->check(mip::cli::table_check(mip::parse_lod_formula, "max, length", "lod formula"));
    app.add_option("--reference-spp", o.reference_spp,
                   "Plane with a texture file: samples per pixel of the ssN reference, a square (default 1024)");
    app.add_flag("--error-bands", o.error_bands, "Add a heat map of |method - reference| under each method's band");
    app.add_flag("--no-labels", o.no_labels, "Bare bands: no label margin");
    app.add_option("--json", o.json, "Write the measures as JSON to FILE (- for standard output)");
    app.add_option("--plot", o.plot, "Write the error-versus-time chart to FILE.svg");
    app.add_option("--threads", o.threads, "Worker threads, 0 = all cores (default 0)")->check(mip::cli::at_least(0, "0 (all cores) or more"));
    app.add_option("--time-budget", o.time_budget,
                   "Seconds of timed runs in all: each method's band once untimed, then all in turn until the "
                   "budget is spent, at least 5 runs each; the median is reported (default 2)")
        ->check(mip::cli::at_least(0, "a number of seconds, 0 or more"));
    mip::cli::add_target_options(app, o.target, "", ", for the whole band and each third");
    app.add_option("--footprints", o.footprints,
                   "Plane: the scene from FILE.exr instead of the camera: per pixel the texture coordinates and "
                   "their derivatives, channels s, t, dsdx, dtdx, dsdy, dtdy (NaN s: background); the reference is "
                   "the texture's mean over each footprint's parallelogram")
        ->type_name("FILE");
    app.add_option("--write-footprints", o.write_footprints,
                   "Plane: also write the camera's footprints to FILE.exr, in the --footprints format")
        ->type_name("FILE");
    mip::cli::add_memory_cap_option(app, o.max_memory);
    app.add_option("--cache-mb", o.cache_mb, "Tile cache bound, MB of decoded tiles (default 256)")
        ->check(mip::cli::positive());
    app.add_flag("-q,--quiet", o.quiet, "Do not print the table");
}

void parse_size(const std::string& text, int64_t& w, int64_t& h)
{
    const size_t x = text.find_first_of("xX");
    const auto whole = [&](const std::string& part) {
        if (part.empty() || part.size() > 6 || part.find_first_not_of("0123456789") != std::string::npos ||
            std::stoll(part) == 0)
            throw mip::UsageError("--size '" + text + "': expected WxH, positive whole numbers up to 999999");
        return int64_t(std::stoll(part));
    };
    if (x == std::string::npos)
        throw mip::UsageError("--size '" + text + "': expected WxH");
    w = whole(text.substr(0, x));
    h = whole(text.substr(x + 1));
}

std::vector<std::string> split_methods(const std::string& text)
{
    std::vector<std::string> out;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, ','))
        if (!item.empty())
            out.push_back(item);
    if (!text.empty() && out.empty())
        throw mip::UsageError("--methods: no method given");
    return out;
}

// With a target: 0 when some method meets it, else 1 with one line saying so.
int chosen(const mip::StripResult& result, const mip::ErrorTarget& target)
{
    if (!target.active())
        return 0;
    const mip::StripChoice choice = mip::strip_choice(result, target);
    if (choice.whole)
        return 0;
    if (choice.declined) {
        std::fprintf(stderr, "texstrip: no method named for %s: the reference was capped for %.1f%% of the pixels "
                             "(raise --reference-spp)\n",
                     target.text().c_str(), 100.0 * double(result.capped_pixels) / double(result.measured_pixels));
        return 1;
    }
    const mip::StripBand* best = &result.bands.front();
    for (const mip::StripBand& b : result.bands)
        if (b.rmse < best->rmse)
            best = &b;
    return mip::cli::unmet_target("texstrip", target, best->name, best->rmse);
}

// The footprints file sets the view: the camera's options and the other
// scenes do not go with it.
void check_footprint_options(const CLI::App& app, const Options& o)
{
    if (o.footprints.empty() && o.write_footprints.empty())
        return;
    const char* flag = o.footprints.empty() ? "--write-footprints" : "--footprints";
    if (o.scene != "plane")
        throw mip::UsageError(std::string(flag) + " goes with the plane scene only");
    if (o.footprints.empty())
        return;
    if (!o.write_footprints.empty())
        throw mip::UsageError("--write-footprints writes the camera's footprints: not with --footprints");
    for (const char* camera : {"--size", "--camera-height", "--pitch", "--fov", "--repeat", "--origin"})
        if (app.count(camera))
            throw mip::UsageError(std::string(camera) + ": the --footprints file sets the view");
}

int run(const Options& o, bool reference_spp_given)
{
    mip::StripOptions s;
    s.scene = *mip::parse_strip_scene(o.scene);
    s.texture = o.texture;
    parse_size(o.size, s.camera.width, s.camera.rows);
    s.camera.height = o.camera_height;
    s.camera.pitch_deg = o.pitch;
    s.camera.fov_deg = o.fov;
    s.camera.repeat = o.repeat;
    s.camera.origin_s = o.origin[0];
    s.camera.origin_t = o.origin[1];
    s.lod = *mip::parse_lod_formula(o.lod);
    if (!o.wrap.empty()) {
        if (o.texture.empty() || !o.footprints.empty())
            throw mip::UsageError("--wrap goes with a texture file on the plane");
        s.wrap = mip::parse_wrap(o.wrap);
    }
    s.reference_spp = o.reference_spp;
    s.reference_spp_fixed = reference_spp_given;
    s.methods = split_methods(o.methods);
    s.convergence = o.convergence;
    s.seed = o.seed;
    s.threads = o.threads;
    s.cache_bytes = uint64_t(o.cache_mb) << 20;
    s.timing.budget_seconds = o.time_budget;
    if (s.scene == mip::StripScene::Lines && !o.texture.empty())
        throw mip::UsageError("the lines scene takes no texture");
    s.footprints = o.footprints;
    s.max_memory = mip::memory_cap(o.max_memory);
    mip::PixelType out_type = mip::PixelType::UInt8;
    if (!o.output.empty())
        out_type = mip::storable_image_type(o.output, "", mip::PixelType::UInt8);  // bad format: usage error now

    // The texture's header first, with codec messages silenced: a file that is
    // no image fails in one line (the tile cache opens it through OIIO unsilenced).
    if (!o.texture.empty() && !mip::block_texture_header(o.texture))
        mip::read_texture_header(o.texture, s.max_memory);
    if (!o.write_footprints.empty())
        mip::write_footprints(o.write_footprints, mip::FootprintMap::of_plane(mip::PlaneView(s.camera)));
    const mip::ColorConfig colors;
    // Warnings as they are known on a terminal (a reference that will take
    // long is said before it is rendered); elsewhere once the run has
    // succeeded, so that a failed run's stderr is its one error line.
    const auto print_warning = [](const std::string& w) { std::fprintf(stderr, "texstrip: warning: %s\n", w.c_str()); };
    const bool terminal = isatty(STDERR_FILENO) != 0;
    if (terminal)
        s.on_warning = print_warning;
    const mip::StripResult result = mip::render_strip(s, colors);

    if (!o.output.empty()) {
        const mip::Image image = mip::compose_strip(result, {!o.no_labels, o.error_bands});
        mip::ImageWriteOptions w;
        w.data_type = out_type;
        w.colorspace = colors.resolve(mip::info(out_type).is_integer ? "srgb" : "linear");
        w.threads = o.threads;
        mip::write_image(o.output, image.view(), colors, w);
    }
    const std::string json = mip::strip_json(result, s, o.target).dump(2) + "\n";
    if (!o.json.empty() && o.json != "-")
        mip::write_text_file(o.json, json, "JSON report");
    if (!o.plot.empty())
        mip::write_text_file(o.plot, mip::strip_plot_svg(result), "plot");
    if (o.json == "-")
        std::fputs(json.c_str(), stdout);
    else if (!o.quiet)
        std::fputs(mip::strip_table(result, o.target).c_str(), stdout);
    if (!terminal)
        for (const std::string& w : result.warnings)
            print_warning(w);
    return chosen(result, o.target);
}

}  // namespace

int main(int argc, char** argv)
{
    CLI::App app("texstrip: minification test strips; every texture filtering method beside a reference, "
                 "with each one's error and cost.",
                 "texstrip");
    app.set_version_flag("--version", "texstrip (mipkit) " MIP_VERSION_STRING);
    Options options;
    add_options(app, options);
    return mip::cli::main(app, argc, argv, [&] {
        check_footprint_options(app, options);
        return run(options, app.count("--reference-spp") > 0);
    });
}
