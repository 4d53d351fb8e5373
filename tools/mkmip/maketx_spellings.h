// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// maketx's spellings of what mkmip does under its own names, and the maketx
// options mkmip does not take, each a usage error that says why, so that a
// build script written for maketx runs or says what to change (mkmip(1):
// MAKETX). Added after the option table: a maketx spelling given with
// mkmip's own wins.

#include "mip/core/nonfinite.h"
#include "mip/jobs/make_texture.h"

#include <CLI/CLI.hpp>

#include <string>
#include <utility>

namespace mkmip {

inline void add_maketx_spellings(CLI::App& app, mip::MakeTextureOptions& job)
{
    const std::string group = "maketx's spellings (mkmip(1): MAKETX)";
    app.add_flag_function("--checknan", [&job](int64_t) { job.nan = mip::NanPolicy::Error; },
                          "maketx's spelling of --nan error (mkmip's default)")
        ->group(group);
    app.add_option_function<std::string>(
           "--fixnan",
           [&job](const std::string& s) {
               job.nan = s == "black" ? mip::NanPolicy::Black : s == "box3" ? mip::NanPolicy::Fill : mip::NanPolicy::Error;
           },
           "maketx's --fixnan none|black|box3: --nan error|black|fill (none fails on NaN, as mkmip never writes one)")
        ->check(CLI::IsMember({"none", "black", "box3"}))
        ->type_name("STRATEGY")
        ->group(group);
    app.add_flag_function("--noresize", [](int64_t) {}, "maketx's default, and mkmip's: level 0 keeps its size")
        ->group(group);
    app.add_flag_function("--oiio", [&job](int64_t) { job.tile_width = job.tile_height = 64; },
                          "maketx's OpenImageIO preset: 64x64 contiguous tiles (mkmip's default)")
        ->group(group);
    // maketx options not taken: (flags, values they take, why).
    struct NotTaken {
        const char* flags;
        int values;
        const char* why;
    };
    static const NotTaken not_taken[] = {
        {"--separate", 0, "mkmip writes contiguous tiles only (every reader takes them)"},
        {"--prman", 0, "mkmip writes no PRMan preset (planar tiles, int16): use --tile 32 32 for float as txmake does"},
        {"--prman-metadata", 0, "mkmip writes no PRMan metadata"},
        {"--fovcot", 1, "mkmip writes no fovcot (it is width/height)"},
        {"--Mcamera", 16, "mkmip writes no camera matrices"},
        {"--Mscreen", 16, "mkmip writes no camera matrices"},
        {"--MNDC", 16, "mkmip writes no camera matrices"},
        {"--fullpixels", 0, "mkmip takes the data window as the image"},
        {"--ignore-unassoc", 0, "mkmip premultiplies straight alpha in linear light always"},
        {"--unpremult", 0, "mkmip converts colour before premultiplying always"},
        {"--no-compute-average", 0, "mkmip always records oiio:AverageColor"},
        {"--sansattrib", 0, "mkmip writes no command line into the file"},
        {"--runstats", 0, "use --json: it gives each file's seconds and the peak memory"},
        {"--cdf", 0, "mkmip stores no Gaussian CDF tables"},
        {"--cdfsigma", 1, "mkmip stores no Gaussian CDF tables"},
        {"--cdfbits", 1, "mkmip stores no Gaussian CDF tables"},
        {"--handed", 1, "mkmip records no handedness of normal maps"},
    };
    for (const NotTaken& n : not_taken) {
        const std::string name = n.flags, why = n.why;
        const auto refuse = [name, why](auto&&...) { throw CLI::ValidationError(name, why); };
        if (n.values == 0)
            app.add_flag_function(name, [refuse](int64_t) { refuse(); }, "maketx's; not taken: " + why)->group(group);
        else
            app.add_option_function<std::vector<std::string>>(name, [refuse](const std::vector<std::string>&) { refuse(); },
                                                              "maketx's; not taken: " + why)
                ->expected(n.values)
                ->group(group);
    }
}

}  // namespace mkmip
