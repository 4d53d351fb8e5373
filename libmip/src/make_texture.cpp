// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/make_texture.h"

#include "mip/color.h"
#include "mip/error.h"
#include "mip/image_io.h"
#include "mip/pyramid.h"
#include "mip/texture_writer.h"

namespace mip {

void validate(const MakeTextureOptions& options)
{
    if (options.input.empty())
        throw UsageError("no input file");
    if (options.output.empty())
        throw UsageError("no output file (-o)");
    const FileFormat format =
        check_output(options.output, options.compression, options.tile_width, options.tile_height);
    if (options.data_type && storable_type(format, *options.data_type) != *options.data_type)
        throw UsageError(options.output + ": " + std::string(info(format).name) + " cannot store " +
                         std::string(to_string(*options.data_type)) + " (use half or float)");
}

MakeTextureResult make_texture(const MakeTextureOptions& options)
{
    validate(options);
    const ColorConfig colors = ColorConfig::load(options.colorconfig);
    LinearImage image = load_linear(options.input, colors, options.colorspace,
                                    {options.threads, options.silence_codec_messages});
    const ColorSpace& space = image.space;
    const int alpha = image.alpha_channel;

    PyramidOptions pyramid;
    pyramid.filter = options.filter;
    pyramid.wrap_s = options.wrap_s;
    pyramid.wrap_t = options.wrap_t;
    pyramid.threads = options.threads;
    pyramid.max_levels = options.mipmap ? 0 : 1;
    const int channels = image.pixels.channels();
    std::vector<Image> levels = build_pyramid(std::move(image.pixels), pyramid);

    TextureWriteOptions write;
    write.data_type = options.data_type.value_or(
        storable_type(*format_for_path(options.output), image.stored_type));
    write.tile_width = options.tile_width;
    write.tile_height = options.tile_height;
    write.compression = options.compression;
    write.wrap_s = options.wrap_s;
    write.wrap_t = options.wrap_t;
    write.colorspace = space;
    write.alpha_channel = alpha;
    write.alpha_associated = image.premultiplied;
    write.channel_names = image.channel_names;
    write.threads = options.threads;
    write_texture(options.output, levels, colors, write);

    MakeTextureResult result;
    for (const Image& level : levels)
        result.level_sizes.emplace_back(level.width(), level.height());
    result.channels = channels;
    result.data_type = write.data_type;
    result.colorspace = space.name;
    result.premultiplied = image.premultiplied && !image.was_associated;
    return result;
}

}  // namespace mip
