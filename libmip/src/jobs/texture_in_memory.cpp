// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// The way through a texture job that holds the whole image as float: small
// inputs, and the jobs whose steps need every texel first (detection, normal
// maps, alpha coverage, --nan fill). Read and decode, repair non-finite
// values, detect, build the pyramid, write.

#include "jobs/job.h"
#include "mip/core/error.h"
#include "mip/texture/alpha_coverage.h"
#include "mip/texture/detect.h"
#include "mip/texture/normal_map.h"
#include "mip/texture/pyramid.h"

#include <algorithm>

namespace mip::detail {

namespace {

// The decoded image and what detection made of its channels.
struct Decoded {
    LinearImage image;
    int alpha = -1;
    std::vector<std::string> names;
    std::vector<float> constant;  // the colour of a constant image, when detected
};

void keep_only(Decoded& d, const std::vector<int>& keep)
{
    d.image.pixels = keep_channels(d.image.pixels.view(), keep);
    std::vector<std::string> kept;
    for (int c : keep)
        kept.push_back(size_t(c) < d.names.size() ? d.names[size_t(c)] : "");
    d.names = kept;
}

// Opaque alpha dropped, grey colour kept as one channel, a constant image
// made one small level with its colour in the metadata.
void detect(const MakeTextureOptions& options, Decoded& d, MakeTextureResult& result)
{
    Image& pixels = d.image.pixels;
    if (options.opaque_detect && is_opaque(pixels.view(), d.alpha)) {
        std::vector<int> keep;
        for (int c = 0; c < pixels.channels(); ++c)
            if (c != d.alpha)
                keep.push_back(c);
        keep_only(d, keep);
        d.alpha = -1;
        result.detected.push_back("opaque");
    }
    if (options.monochrome_detect && !options.normal_map && is_monochrome(pixels.view(), d.alpha)) {
        std::vector<int> keep{0};
        for (int c = 3; c < pixels.channels(); ++c)
            keep.push_back(c);
        keep_only(d, keep);
        if (d.alpha >= 3)
            d.alpha -= 2;
        d.names[0] = "Y";
        result.detected.push_back("monochrome");
    }
    if (options.constant_detect && is_constant(pixels.view(), &d.constant)) {
        // One small level, one tile at most.
        const int64_t w = std::min<int64_t>(pixels.width(), options.tile_width);
        const int64_t h = std::min<int64_t>(pixels.height(), options.tile_height);
        Image small(w, h, pixels.channels());
        for (int64_t y = 0; y < h; ++y)
            for (int64_t x = 0; x < w; ++x)
                std::copy(d.constant.begin(), d.constant.end(), small.view().pixel(x, y));
        pixels = std::move(small);
        result.detected.push_back("constant");
    }
}

// Every level, filtered from the one above; normals renormalised as they go
// and encoded last, alpha coverage kept level by level.
std::vector<Image> pyramid(const MakeTextureOptions& options, Decoded& d, PixelType type)
{
    const bool integer_source = info(d.image.stored_type).is_integer;
    if (options.normal_map)
        decode_normals(d.image.pixels.view(), integer_source, options.threads);
    PyramidOptions pyramid = pyramid_options(options);
    pyramid.max_levels = !options.mipmap || !d.constant.empty() ? 1 : 0;
    const size_t level_count = level_sizes(d.image.pixels.width(), d.image.pixels.height()).size();
    pyramid.after_level = [&](ImageView level, int index) {
        if (options.normal_map)
            renormalize(level, options.threads);
        report(options, 0.25 + 0.35 * double(index + 1) / double(level_count), "filter");
    };
    std::vector<Image> levels = build_pyramid(std::move(d.image.pixels), pyramid);
    if (options.alpha_coverage && d.alpha >= 0) {
        const double target = alpha_coverage(levels[0].view(), d.alpha, *options.alpha_coverage);
        for (size_t l = 1; l < levels.size(); ++l)
            preserve_alpha_coverage(levels[l].view(), d.alpha, *options.alpha_coverage, target);
    }
    if (options.normal_map)
        for (Image& level : levels)
            encode_normals(level.view(), info(type).is_integer, options.threads);
    return levels;
}

// oiio:ConstantColor: the constant colour as the file stores it.
std::string constant_color(const Job& job, const Decoded& d, int channels, bool clamp)
{
    Image one(1, 1, channels);
    std::copy(d.constant.begin(), d.constant.begin() + std::min<size_t>(d.constant.size(), size_t(channels)),
              one.data());
    if (clamp)
        clamp_to_color_range(one.view(), d.alpha, 1);
    job.colors.from_linear(one.view(), d.alpha, d.image.space, 1);
    return values_string(std::vector<float>(one.data(), one.data() + one.size()));
}

}  // namespace

MakeTextureResult texture_in_memory(Job& job)
{
    const MakeTextureOptions& options = job.options;
    MakeTextureResult& result = job.result;
    Decoded d{decode_linear(std::move(job.file), job.colors, job.space, options.threads), -1, {}, {}};
    d.alpha = d.image.alpha_channel;
    d.names = d.image.channel_names;
    ImageView pixels = d.image.pixels.view();
    // Non-finite values (integer files cannot hold any).
    const NonFiniteScan scan =
        info(d.image.stored_type).is_integer ? NonFiniteScan{} : scan_nonfinite(pixels, options.threads);
    result.nonfinite = scan.count;
    if (scan.count && options.nan == NanPolicy::Error)
        throw nonfinite_error(options.input, scan);
    if (scan.count)
        result.replaced = replace_nonfinite(pixels, options.nan, options.threads);
    result.seconds_read = seconds_since(job.start);
    report(options, 0.25, "read");

    detect(options, d, result);
    const Clock::time_point filter_start = Clock::now();
    const int channels = d.image.pixels.channels();
    std::vector<Image> levels = pyramid(options, d, job.type);
    result.seconds_filter = seconds_since(filter_start);

    const Clock::time_point write_start = Clock::now();
    TextureWriteOptions write = detail::write_options(options, d.image.space, job.type, d.image.stored_type,
                                                      d.alpha, d.image.premultiplied, d.names, result,
                                                      d.image.content.hex());
    if (!d.constant.empty())
        write.constant_color = constant_color(job, d, channels, write.clamp_to_range);
    result.clamped = write_texture(options.output, levels, job.colors, write).clamped;
    result.seconds_write = seconds_since(write_start);
    report(options, 1.0, "write");
    for (const Image& level : levels)
        result.level_sizes.emplace_back(level.width(), level.height());
    result.channels = channels;
    result.premultiplied = d.image.premultiplied && !d.image.was_associated;
    return result;
}

}  // namespace mip::detail
