// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// A texture job once its input is open (make_texture.cpp): the file and what
// the options make of it, handed to the preparation of level 0 — streamed
// from its stored values (prepare_stored.cpp) or, when the whole image is
// needed as float, held in memory (prepare_whole.cpp) — and then to the one
// job that writes it (texture_job.cpp).

#include "jobs/job_options.h"
#include "jobs/job_tuning.h"
#include "mip/color/color.h"
#include "io/loaded_image.h"
#include "mip/jobs/make_texture.h"
#include "texture/texture_file.h"

#include <chrono>
#include <string>
#include <vector>

namespace mip::detail {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t)
{
    return std::chrono::duration<double>(Clock::now() - t).count();
}

struct Job {
    const MakeTextureOptions& options;
    JobTuning tuning;
    ColorConfig colors;
    Clock::time_point start;
    FileFormat format;
    LoadedImage file;
    ColorSpace space;
    PixelType type = PixelType::UInt8;
    bool premultiplied = false;  // colour multiplied by alpha in linear light
    MakeTextureResult result;

    // A UDIM tile's levels read other tiles (udim_set.cpp): their numbers go
    // into the recorded options and their contents into the key.
    std::string set_tiles, set_contents;
    // The caller's own levels (--mipimage), read with the input.
    std::vector<LoadedImage> mipimages;

    void set_key() { detail::set_key(result, options, colors, space, type, file.content, set_tiles, set_contents); }
    TextureWriteOptions write_options(int alpha, const std::vector<std::string>& names) const
    {
        return detail::write_options(options, space, type, file.stored_type, alpha, premultiplied, names, result,
                                     file.content.hex());
    }
};

// The options as the job runs them (an environment's wraps).
MakeTextureOptions resolved(const MakeTextureOptions& options);
// The type the output stores (make_texture.cpp): the asked one, float for
// slopes and depth, a block format's values (bc6h: half, else uint8; the
// default format by the channels written), or the nearest the file format
// stores to the input's.
PixelType output_type(const MakeTextureOptions& options, FileFormat format, int channels, int alpha,
                      PixelType stored);
// Reads the input (make_texture.cpp): the file, its colour space, type and key.
Job open_job(const MakeTextureOptions& options, const JobTuning& tuning);
// Update mode: the output records the job's hash.
bool up_to_date(const MakeTextureOptions& options, const Job& job);
// The result of a job found up to date (its output's time brought level).
MakeTextureResult skip_up_to_date(Job& job);

// Detection, normal maps, alpha coverage and --nan fill need the whole image
// as float.
bool needs_whole_image(const MakeTextureOptions& options);
// Whether a streamed job learns the average colour and the hash on its way,
// with no scan first.
bool learns_on_the_way(const Job& job);

// Whether a texture of level 0 w x h gets a level 1.
inline bool has_level1(const MakeTextureOptions& options, int64_t w, int64_t h)
{
    return options.mipmap && (w > 1 || h > 1);
}
// Levels 1 and below, held as float, each given back as soon as it is
// written (level 1 of a 4096^2 RGB input is 50 MB, whose unmapping at exit
// would be work for one core after the other has finished).
void write_levels(TextureFile& texture, std::vector<Image> levels, MakeTextureResult& result);


}  // namespace mip::detail
