// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// The mkmip job, as a library call: read (image_io) -> decode to linear and
// premultiply (color) -> repair non-finite values, detect constant, opaque and
// monochrome images -> pyramid (resample), with normal renormalisation and alpha
// coverage -> encode, clamp and write tiles (texture_writer).
//
// Outputs are reproducible: the same input, options and mipkit version give the
// same bytes for any thread count. Each file records mipkit:hash, a digest of the
// input's pixels, every option that changes the output file, and the version
// (plus the OCIO config's content when an OCIO colour space is used); update mode
// skips a job whose output already records the same hash.

#include "mip/core/filter.h"
#include "mip/core/nonfinite.h"
#include "mip/core/pixel_type.h"
#include "mip/texture/texture_writer.h"
#include "mip/core/wrap.h"
#include "mip/jobs/option_table.h"
#include "mip/texture/bump_slopes.h"

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace mip {

struct MakeTextureOptions {
    std::string input;
    std::string output;
    FilterKind filter = FilterKind::Box;
    WrapMode wrap_s = WrapMode::Clamp;
    WrapMode wrap_t = WrapMode::Clamp;
    int tile_width = 64;
    int tile_height = 64;
    std::optional<PixelType> data_type;  // default: the input's (half for .exr from integers)
    std::string compression;  // empty: the format's first (zip; none for DDS and KTX2)
    std::string colorspace;   // of the input; empty: its tag, else by data type
    std::string colorconfig;  // OCIO config file; empty: $OCIO, else built-in
    bool mipmap = true;
    NanPolicy nan = NanPolicy::Error;
    std::optional<float> alpha_coverage;  // alpha-test threshold to preserve
    bool normal_map = false;
    // Six channels of height, slopes and their moments instead of the
    // image (mip/texture/bump_slopes.h), stored as float unless data_type
    // says half.
    bool bump_slopes = false;
    BumpFormat bump_format = BumpFormat::Auto;
    double uvslopes_scale = 0;  // 0: slopes per texel
    // A lat-long environment map (mip/texture/latlong.h): every level filtered
    // on the sphere, wrap modes periodic,clamp, textureformat "LatLong
    // Environment" as TextureSystem::environment() reads it.
    bool envlatl = false;
    // The input is a light probe (an angular map, as Debevec's and maketx's
    // --lightprobe take it) made into a lat-long map first; implies envlatl.
    bool lightprobe = false;
    // Filters with negative lobes filter colour on a log scale (maketx
    // --hicomp; mip/texture/highlights.h): no ringing around HDR highlights.
    bool hicomp = false;
    // Every smaller level sharpened by this amount (maketx --sharpen;
    // mip/texture/sharpen.h); 0: none.
    double sharpen = 0;
    // Level 0 resampled up to the next power of two on each axis, with the
    // filter and the wrap modes (maketx --resize).
    bool resize = false;
    // The first nchannels channels, zeros added past the input's (0: all),
    // and the channels' names (comma-separated; empty: the input's).
    int nchannels = 0;
    std::string chnames;
    // A shadow map: one channel of depth, float, one level, textureformat
    // "Shadow" (maketx --shadow).
    bool shadow = false;
    // String attributes for the file (maketx --attrib/--sattrib): OpenEXR
    // stores any name, TIFF those of texture_writer.h's tiff_attribute_tags.
    NamedValues attributes;
    // The caller's own levels 1, 2, ... (maketx --mipimage), each of the size
    // the level has (next_level_size of the one above) and read in the input's
    // colour space; the levels after them are filtered from the last.
    std::vector<std::string> mipimages;
    // DDS and KTX2: the block format (default: default_block_format, by the
    // channels written, after nchannels and opaque or monochrome detection)
    // and the encoders' effort, 0 to 100 (default 50).
    std::optional<BlockFormat> block_format;
    std::optional<int> block_quality;
    // Instead of one quality: each tile the lowest of efforts 0, 10, 25, 50,
    // 75, 100 whose blocks reach this PSNR (dB), so every level does.
    std::optional<double> target_psnr;
    bool constant_detect = false;
    bool opaque_detect = false;
    bool monochrome_detect = false;
    bool update = false;  // skip when the output records the same hash
    // An output update mode finds up to date but older than its newest input
    // gets that input's modification time (its bytes untouched), so make sees
    // it current; keep_mtime leaves the time alone (ninja's restat = 1 wants
    // an unchanged output to keep its time).
    bool keep_mtime = false;
    int threads = 0;
    // The cap on the input's size at float, in bytes (mip/io/memory_cap.h);
    // 0: MIPKIT_MAX_MEMORY, else a quarter of physical memory.
    int64_t max_memory = 0;
    // Called with the fraction done and the phase ("read", "filter", "write"),
    // from the filter's worker threads too (one call at a time per job).
    // An exception it throws cancels the job: make_texture rethrows it, and
    // leaves no output (a batch reports it as that job's error).
    std::function<void(double, std::string_view)> progress;
};

struct MakeTextureResult {
    std::string input, output;
    std::vector<std::pair<int64_t, int64_t>> level_sizes;
    int channels = 0;
    PixelType data_type = PixelType::UInt8;
    std::string colorspace;      // the name used
    std::string filter;
    std::string hash;            // mipkit:hash, hex
    std::string sha1;            // oiio:SHA-1: SHA-1 of the same key, 40 hex digits
    std::string options;         // mipkit:options, the options that shape the file
    bool skipped = false;        // update mode found it up to date
    bool premultiplied = false;  // mkmip multiplied colour by alpha
    uint64_t nonfinite = 0;      // NaN/Inf found in the input
    uint64_t replaced = 0;       // of those, replaced (--nan black/fill)
    uint64_t clamped = 0;        // stored values clamped into range
    std::vector<std::string> detected;       // "constant", "opaque", "monochrome"
    std::string block_format;                // DDS and KTX2: the one written
    std::vector<BlockLevelStats> block_levels;  // and each level's error and encoding time
    std::vector<std::string> dependencies;   // files the output depends on
    double seconds_read = 0, seconds_filter = 0, seconds_write = 0;
};

// Checks every option that does not need the input (format, compression, tile
// size, data type, filter), throwing mip::UsageError, before any work is done.
void validate(const MakeTextureOptions& options, OptionSpelling spelling = OptionSpelling::Cli);

// The compression the output gets: options.compression, or the first its
// format takes (zip; none for DDS and KTX2); "zip" when the path names none.
std::string output_compression(const MakeTextureOptions& options);

// Throws mip::UsageError for bad options, mip::Error for bad files.
MakeTextureResult make_texture(const MakeTextureOptions& options);

// Many jobs spread over the cores: up to `threads` jobs at once (0: all cores),
// each with its share of the threads. One result per job, in order; a failed job
// has its message in errors[i] (and an empty result) while the others go on.
struct BatchResult {
    std::vector<MakeTextureResult> results;
    std::vector<std::string> errors;  // empty string: succeeded
};
BatchResult make_textures(const std::vector<MakeTextureOptions>& jobs, int threads);

// One "OUTPUT: DEP DEP..." rule per output, in make syntax (spaces, # and $
// escaped), written atomically.
void write_depfile(const std::string& path,
                   const std::vector<std::pair<std::string, std::vector<std::string>>>& rules);

}  // namespace mip
