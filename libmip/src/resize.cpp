// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/resize.h"

#include "mip/error.h"
#include "mip/image_io.h"
#include "mip/texture_writer.h"

#include <cmath>
#include <limits>
#include <string>

namespace mip {

namespace {

int64_t scaled(int64_t n, double factor, const char* axis)
{
    if (!(factor > 0) || !std::isfinite(factor))
        throw UsageError(std::string("scale of the ") + axis + " must be a positive number");
    const double v = std::floor(double(n) * factor + 0.5);
    if (v < 1)
        throw UsageError(std::string("scale ") + std::to_string(factor) + " makes the " + axis + " of " +
                         std::to_string(n) + " round to zero");
    if (v > double(std::numeric_limits<int32_t>::max()))
        throw UsageError(std::string("scale ") + std::to_string(factor) + " makes the " + axis + " too large");
    return int64_t(v);
}

}  // namespace

std::pair<int64_t, int64_t> target_size(int64_t in_width, int64_t in_height, const SizeRequest& r)
{
    const bool by_scale = r.scale_x != 0 || r.scale_y != 0;
    if (by_scale && (r.width != 0 || r.height != 0))
        throw UsageError("give either a scale or a size, not both");
    if (by_scale)
        return {scaled(in_width, r.scale_x, "width"), scaled(in_height, r.scale_y, "height")};
    if (r.width < 0 || r.height < 0)
        throw UsageError("sizes must be positive");
    if (r.width > std::numeric_limits<int32_t>::max() || r.height > std::numeric_limits<int32_t>::max())
        throw UsageError("size too large");
    if (r.width > 0 && r.height > 0)
        return {r.width, r.height};
    if (r.width > 0)
        return {r.width, scaled(in_height, double(r.width) / double(in_width), "height")};
    if (r.height > 0)
        return {scaled(in_width, double(r.height) / double(in_height), "width"), r.height};
    throw UsageError("no output size (--size, --scale, --width or --height)");
}

uint64_t resample_linear(ConstImageView linear, ImageView out, int alpha_channel, bool data,
                         const ResampleOptions& options)
{
    const AxisWeights wx = axis_plan(linear.width, out.width, options.wrap_x, options);
    const AxisWeights wy = axis_plan(linear.height, out.height, options.wrap_y, options);
    resample(linear, out, wx, wy, options.threads);
    return data ? 0 : clamp_to_color_range(out, alpha_channel, options.threads);
}

ResizeResult resize_file(const ResizeOptions& options)
{
    if (options.input.empty())
        throw UsageError("no input file");
    if (options.output.empty())
        throw UsageError("no output file (-o)");
    // Check everything that does not need the pixels first.
    const PixelType probe = options.data_type.value_or(PixelType::UInt8);
    if (options.output == "-" && options.format.empty())
        throw UsageError("-o -: give the format of standard output with --format (" + output_format_names() + ")");
    if (options.data_type && storable_image_type(options.output, options.format, probe) != probe)
        throw UsageError(options.output + ": cannot store " + std::string(to_string(probe)) + " in that format");
    storable_image_type(options.output, options.format, probe);  // unknown format -> UsageError
    if (!options.compression.empty()) {
        // The tiled-texture formats' compressions apply to plain files as well.
        const std::string name = options.format.empty() ? options.output : "x." + options.format;
        const std::optional<FileFormat> f = format_for_path(name);
        if (!f || !supports_compression(*f, options.compression))
            throw UsageError(options.output + ": compression '" + options.compression +
                             "' is not one of that format's" +
                             (f ? " (" + std::string(info(*f).compressions) + ")" : " (only tif and exr take one)"));
    }
    const ColorConfig colors = ColorConfig::load(options.colorconfig);
    if (options.size.width == 0 && options.size.height == 0 && options.size.scale_x == 0 &&
        options.size.scale_y == 0)
        throw UsageError("no output size (--size, --scale, --width or --height)");

    LinearImage image = load_linear(options.input, colors, options.colorspace,
                                    {options.resample.threads, options.silence_codec_messages});
    const auto [out_w, out_h] = target_size(image.pixels.width(), image.pixels.height(), options.size);
    const int alpha = image.alpha_channel;
    const bool data = image.space.kind == TransferKind::Raw;

    // Filtered premultiplied (data as it is), then stored in the output format's
    // own alpha convention.
    Image out(out_w, out_h, image.pixels.channels());
    ResizeResult result;
    result.clamped = resample_linear(image.pixels.view(), out.view(), alpha, data, options.resample);
    const bool store_associated = output_alpha_associated(options.output, options.format);
    if (image.premultiplied && !store_associated)
        unpremultiply(out.view(), alpha, options.resample.threads);

    ImageWriteOptions write;
    write.data_type = options.data_type.value_or(storable_image_type(options.output, options.format, image.stored_type));
    write.colorspace = image.space;
    write.alpha_channel = alpha;
    write.alpha_associated = image.premultiplied ? store_associated : image.was_associated;
    write.channel_names = image.channel_names;
    write.format = options.format;
    write.compression = options.compression;
    write.threads = options.resample.threads;
    write_image(options.output, out.view(), colors, write);

    result.in_width = image.pixels.width();
    result.in_height = image.pixels.height();
    result.out_width = out_w;
    result.out_height = out_h;
    result.channels = out.channels();
    result.data_type = write.data_type;
    result.colorspace = image.space.name;
    return result;
}

}  // namespace mip
