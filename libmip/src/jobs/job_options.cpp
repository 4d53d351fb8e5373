// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "jobs/job_options.h"

#include "mip/jobs/texture_options.h"
#include "mip/texture/sharpen.h"
#include "mip/version.h"

#include <cstdio>

namespace mip::detail {

std::string values_string(const std::vector<float>& v)
{
    std::string out;
    for (size_t i = 0; i < v.size(); ++i) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%s%.9g", i ? "," : "", double(v[i]));
        out += buf;
    }
    return out;
}

TextureWriteOptions write_options(const MakeTextureOptions& options, const ColorSpace& space, PixelType type,
                                  PixelType input_type, int alpha, bool premultiplied,
                                  const std::vector<std::string>& names, const MakeTextureResult& result,
                                  const std::string& input_hash)
{
    TextureWriteOptions write;
    write.data_type = type;
    write.tile_width = options.tile_width;
    write.tile_height = options.tile_height;
    write.compression = output_compression(options);
    write.block_format = options.block_format;
    write.block_effort = options.block_quality.value_or(bc_default_effort);
    write.block_target_psnr = options.target_psnr.value_or(0);
    write.coverage_threshold = alpha >= 0 ? options.alpha_coverage.value_or(0.0f) : 0.0f;
    write.normal_map = options.normal_map;
    write.wrap_s = options.wrap_s;
    write.wrap_t = options.wrap_t;
    if (options.envlatl)
        write.texture_format = "LatLong Environment";
    if (options.shadow)
        write.texture_format = "Shadow";
    write.colorspace = space;
    write.alpha_channel = alpha;
    write.alpha_associated = premultiplied;
    write.channel_names = names;
    write.attributes = options.attributes;
    write.threads = options.threads;
    // Integer inputs filtered without negative lobes stay inside [0, 1] (colour
    // premultiplied by alpha <= 1): nothing to clamp, and no pass to pay for it.
    write.clamp_to_range = space.kind != TransferKind::Raw && !options.normal_map &&
                           (info(options.filter).negative_lobes || !info(input_type).is_integer);
    write.metadata = {{"oiio:SHA-1", result.sha1},
                      {"mipkit:version", MIP_VERSION_STRING},
                      {"mipkit:hash", result.hash},
                      {"mipkit:input", input_hash},
                      {"mipkit:options", result.options}};
    return write;
}

Error nonfinite_error(const std::string& input, const NonFiniteScan& scan)
{
    return Error(input + ": " + std::to_string(scan.count) + " non-finite value" + (scan.count == 1 ? "" : "s") +
                 " (NaN or Inf), the first at x=" + std::to_string(scan.first_x) + " y=" +
                 std::to_string(scan.first_y) + " channel " + std::to_string(scan.first_channel) +
                 " (--nan black or --nan fill replaces them)");
}

void report(const MakeTextureOptions& o, double fraction, std::string_view phase)
{
    if (o.progress)
        o.progress(fraction, phase);
}

PyramidOptions pyramid_options(const MakeTextureOptions& options, int alpha_channel)
{
    PyramidOptions pyramid;
    pyramid.filter = options.filter;
    pyramid.wrap_s = options.wrap_s;
    pyramid.wrap_t = options.wrap_t;
    pyramid.latlong = options.envlatl;
    pyramid.highlight_compensation = options.hicomp;
    pyramid.alpha_channel = alpha_channel;
    if (options.sharpen > 0)
        pyramid.after_level = [amount = options.sharpen, s = options.wrap_s, t = options.wrap_t, alpha_channel,
                               threads = options.threads](ImageView level, int) {
            sharpen_level(level, amount, s, t, alpha_channel, threads);
        };
    pyramid.threads = options.threads;
    return pyramid;
}

// The cache key (input pixels + everything that shapes the file + version)
// and the options string recorded with it.
void set_key(MakeTextureResult& result, const MakeTextureOptions& options, const ColorConfig& colors,
             const ColorSpace& space, PixelType type, const Digest& content, const std::string& set_tiles,
             const std::string& set_contents)
{
    result.options = recorded_options(options, space.name, type) + set_tiles;
    std::string key_text = content.hex() + " " + result.options + " mipkit-" MIP_VERSION_STRING;
    if (!set_contents.empty())
        key_text += " tiles=" + set_contents;
    if (space.kind == TransferKind::OCIO)
        key_text += " ocio=" + colors.cache_id();
    result.hash = digest(key_text).hex();
    result.sha1 = sha1_hex(key_text);
}

}  // namespace mip::detail
