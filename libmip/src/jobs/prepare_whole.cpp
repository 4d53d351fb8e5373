// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// The preparation of a texture job that holds the whole image as float: small
// inputs, and the jobs whose steps need every texel first (detection, normal
// maps, alpha coverage, --nan fill). Decode, repair non-finite values,
// detect, decode normals; the smaller levels are renormalised, kept at the
// input's alpha coverage and encoded as normals as they are built.

#include "jobs/level0_plan.h"
#include "texture/channel_sums.h"
#include "mip/core/error.h"
#include "mip/io/memory_cap.h"
#include "mip/texture/alpha_coverage.h"
#include "mip/texture/bump_slopes.h"
#include "mip/texture/latlong.h"
#include "mip/texture/detect.h"
#include "mip/texture/normal_map.h"
#include "mip/texture/pyramid.h"

#include <algorithm>
#include <functional>
#include <optional>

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

// The image replaced by its six channels of bump slopes (raw data, no alpha).
void to_bump_slopes(const MakeTextureOptions& options, Decoded& d)
{
    BumpSlopeOptions bump;
    bump.format = resolve_bump_format(d.image.pixels.view(), d.alpha, options.bump_format);
    bump.normals_encoded = info(d.image.stored_type).is_integer;
    bump.uv_scale = options.uvslopes_scale;
    bump.wrap_s = options.wrap_s;
    bump.wrap_t = options.wrap_t;
    bump.threads = options.threads;
    if (bump.format == BumpFormat::Normal && d.image.pixels.channels() < 3)
        throw Error(options.input + ": bump slopes from normals need three channels (x, y, z), this image has " +
                    std::to_string(d.image.pixels.channels()));
    // The six channels beside the image they come from, under the job's cap.
    const Image& source = d.image.pixels;
    check_memory_cap(options.input, source.width(), source.height(),
                     source.channels() + int64_t(bump_slope_channels.size()), memory_cap(options.max_memory));
    d.image.pixels = bump_slopes(d.image.pixels.view(), bump);
    d.image.premultiplied = false;
    d.alpha = -1;
    d.names.assign(bump_slope_channels.begin(), bump_slope_channels.end());
}

// The channels asked for (--nchannels, --chnames) and level 0 at a power of
// two (--resize); a shadow map's one channel of depth.
void reshape(const MakeTextureOptions& options, Decoded& d)
{
    Image& pixels = d.image.pixels;
    if (options.nchannels && options.nchannels != pixels.channels()) {
        Image kept(pixels.width(), pixels.height(), options.nchannels);
        const int common = std::min(options.nchannels, pixels.channels());
        for (int64_t y = 0; y < pixels.height(); ++y)
            for (int64_t x = 0; x < pixels.width(); ++x)
                std::copy_n(pixels.view().pixel(x, y), common, kept.view().pixel(x, y));
        pixels = std::move(kept);
        d.names.resize(size_t(options.nchannels));
        if (std::find(d.names.begin(), d.names.end(), "") != d.names.end())
            d.names.clear();  // the writer's names for the count
        if (d.alpha >= options.nchannels)
            d.alpha = -1;
    }
    if (options.shadow) {
        if (pixels.channels() != 1)
            throw Error(options.input + ": a shadow map is one channel of depth, this image has " +
                        std::to_string(pixels.channels()) + " (--nchannels 1 keeps the first)");
        d.names = {"z"};
    }
    if (!options.chnames.empty()) {
        std::vector<std::string> names;
        for (size_t at = 0, comma; at <= options.chnames.size(); at = comma + 1) {
            comma = std::min(options.chnames.find(',', at), options.chnames.size());
            names.push_back(options.chnames.substr(at, comma - at));
        }
        if (names.size() != size_t(pixels.channels()))
            throw Error(options.input + ": " + std::to_string(names.size()) + " channel names for " +
                        std::to_string(pixels.channels()) + " channels");
        d.names = names;
    }
    if (options.resize) {
        const auto up = [](int64_t n) {
            int64_t p = 1;
            while (p < n)
                p *= 2;
            return p;
        };
        const int64_t w = up(pixels.width()), h = up(pixels.height());
        if (w != pixels.width() || h != pixels.height()) {
            check_memory_cap(options.input, w, h + pixels.height(), pixels.channels(), memory_cap(options.max_memory));
            ResampleOptions r;
            r.filter = options.filter;
            r.wrap_x = options.wrap_s;
            r.wrap_y = options.wrap_t;
            r.threads = options.threads;
            pixels = resample(pixels.view(), w, h, r);
        }
    }
}

// A light probe replaced by the lat-long map made of it.
void to_latlong(const MakeTextureOptions& options, Decoded& d)
{
    const Image& probe = d.image.pixels;
    check_memory_cap(options.input, probe.width(), probe.height() + probe.height() / 2, probe.channels(),
                     memory_cap(options.max_memory));
    d.image.pixels = lightprobe_to_latlong(probe.view(), options.threads);
}

// The caller's own levels (--mipimage), decoded as level 0 was and checked
// against the sizes the levels have, then the rest filtered from the last.
std::vector<Image> given_levels(Job& job, const Image& level0, int alpha, const PyramidOptions& pyramid)
{
    const MakeTextureOptions& options = job.options;
    const auto sizes = level_sizes(level0.width(), level0.height());
    if (job.mipimages.size() >= sizes.size())
        throw Error(options.input + ": " + std::to_string(job.mipimages.size()) + " --mipimage levels, for a texture of " +
                    std::to_string(sizes.size() - 1) + " levels below level 0");
    std::vector<Image> levels;
    for (size_t i = 0; i < job.mipimages.size(); ++i) {
        const std::string& path = options.mipimages[i];
        LoadedImage& file = job.mipimages[i];
        const auto [w, h] = sizes[i + 1];
        if (file.width != w || file.height != h || file.channels != level0.channels())
            throw Error(path + ": level " + std::to_string(i + 1) + " must be " + std::to_string(w) + "x" +
                        std::to_string(h) + " with " + std::to_string(level0.channels()) + " channels, it is " +
                        std::to_string(file.width) + "x" + std::to_string(file.height) + " with " +
                        std::to_string(file.channels));
        LinearImage level = decode_linear(std::move(file), job.colors, job.space, options.threads);
        if (level.alpha_channel != alpha)
            throw Error(path + ": its alpha channel is not level 0's");
        if (!info(level.stored_type).is_integer) {
            const NonFiniteScan scan = scan_nonfinite(level.pixels.view(), options.threads);
            if (scan.count && options.nan == NanPolicy::Error)
                throw nonfinite_error(path, scan);
            if (scan.count)
                replace_nonfinite(level.pixels.view(), options.nan, options.threads);
        }
        if (options.normal_map) {
            decode_normals(level.pixels.view(), info(level.stored_type).is_integer, options.threads);
            renormalize(level.pixels.view(), options.threads);
        }
        levels.push_back(std::move(level.pixels));
    }
    job.mipimages.clear();
    while (levels.size() + 1 < sizes.size()) {
        levels.push_back(next_level(levels.back().view(), pyramid));
        if (pyramid.after_level)
            pyramid.after_level(levels.back().view(), int(levels.size()));
    }
    return levels;
}

// The mean of level 0 as it is stored: after before_write (normal maps are
// averaged encoded), band by band, the same totals as mean_linear's.
std::vector<double> stored_mean(ConstImageView level0, const std::function<void(ImageView)>& before_write,
                                int64_t band_rows)
{
    if (!before_write)
        return mean_linear(level0);
    ChannelSums sums;
    Image band = Image::uninitialized(level0.width, std::min(band_rows, level0.height), level0.channels);
    for (int64_t y0 = 0; y0 < level0.height; y0 += band_rows) {
        ImageView view = band.view();
        view.height = std::min(band_rows, level0.height - y0);
        for (int64_t y = 0; y < view.height; ++y)
            std::copy_n(level0.row(y0 + y), size_t(level0.width * level0.channels), view.row(y));
        before_write(view);
        sums.add(view);
    }
    return sums.mean();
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

Level0Plan prepare_whole(Job& job)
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
    check_nonfinite(job, scan);
    if (scan.count)
        result.replaced = replace_nonfinite(pixels, options.nan, options.threads);

    if (options.bump_slopes)
        to_bump_slopes(options, d);
    if (options.lightprobe)
        to_latlong(options, d);
    reshape(options, d);
    detect(options, d, result);
    // The channels may be fewer now (an alpha dropped): a block container's
    // default format follows them, and with it its values' type (an HDR
    // RGBA image found opaque goes to bc6h, not bc3). The key keeps the
    // type open_job gave it, as up_to_date read it.
    job.type = result.data_type =
        output_type(options, job.format, d.image.pixels.channels(), d.alpha, d.image.stored_type);
    Image& level0 = d.image.pixels;
    if (options.normal_map) {
        decode_normals(level0.view(), info(d.image.stored_type).is_integer, options.threads);
        renormalize(level0.view(), options.threads);
    }
    Level0Plan plan;
    // A constant image is one small level.
    plan.mipmapped = plan.filter_level1 = has_level1(options, level0.width(), level0.height()) && d.constant.empty();
    const PixelType type = job.type;
    if (options.normal_map)
        plan.before_write = [type](ImageView band) { encode_normals(band, info(type).is_integer, 1); };
    plan.write = detail::write_options(options, d.image.space, job.type, d.image.stored_type, d.alpha,
                                       d.image.premultiplied, d.names, result, d.image.content.hex());
    plan.channels = level0.channels();
    // As a streamed job's scan: the range of a half or float input's values.
    if (!info(job.type).is_integer && !info(d.image.stored_type).is_integer && plan.write.clamp_to_range)
        plan.write.range = ColorRange{}.widened_to(level0.view(), d.alpha, options.threads);
    if (!d.constant.empty())
        plan.write.constant_color =
            constant_color(job, d, plan.channels, plan.write.clamp_to_range && info(job.type).is_integer);
    plan.mean = stored_mean(level0.view(), plan.before_write, options.tile_height);
    // Levels 2 and below: normals renormalised as they go; every smaller
    // level kept at level 0's alpha coverage, normals encoded last.
    plan.pyramid = pyramid_options(options, d.alpha);
    const int threads = options.threads;
    if (options.normal_map)
        plan.pyramid.after_level = [threads, sharpen = plan.pyramid.after_level](ImageView level, int index) {
            if (sharpen)
                sharpen(level, index);
            renormalize(level, threads);
        };
    const int alpha = d.alpha;
    const std::optional<float> threshold = alpha >= 0 ? options.alpha_coverage : std::nullopt;
    const double coverage = threshold ? alpha_coverage(level0.view(), alpha, *threshold) : 0.0;
    const bool normals = options.normal_map;
    if (threshold || normals)
        plan.after_build = [=](ImageView level) {
            if (threshold)
                preserve_alpha_coverage(level, alpha, *threshold, coverage);
            if (normals)
                encode_normals(level, info(type).is_integer, threads);
        };
    plan.premultiplied = d.image.premultiplied && !d.image.was_associated;
    if (!job.mipimages.empty() && plan.mipmapped) {
        plan.levels = given_levels(job, level0, d.alpha, plan.pyramid);
        plan.filter_level1 = false;
    }
    plan.linear = std::move(level0);
    return plan;
}

}  // namespace mip::detail
