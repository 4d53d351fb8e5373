// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// A whole image as linear float with what its values mean: from a loaded file
// or from values in memory (the Python arrays), the colour space chosen from
// the caller's name, the file's tag or its type.

#include "io/loaded_image.h"

#include "mip/core/error.h"

#include <algorithm>
#include <optional>

namespace mip {

ColorSpace choose_colorspace(const LoadedImage& file, const ColorConfig& colors, const std::string& colorspace)
{
    if (!colorspace.empty())
        return colors.resolve(colorspace);
    if (std::optional<ColorSpace> tagged = colors.from_tag(file.colorspace_tag))
        return *tagged;
    // Untagged: integer files are sRGB-encoded, half and float files linear.
    return colors.resolve(info(file.stored_type).is_integer ? "srgb" : "linear");
}

namespace {

// What a LinearImage says of the values decoded from `file`, but the pixels.
LinearImage linear_description(const LoadedImage& file, const ColorSpace& space)
{
    LinearImage out;
    out.space = space;
    out.stored_type = file.stored_type;
    out.alpha_channel = file.alpha_channel;
    out.was_associated = file.alpha_associated;
    out.channel_names = file.channel_names;
    out.content = file.content;
    out.premultiplied = out.alpha_channel >= 0 && space.kind != TransferKind::Raw;
    return out;
}

}  // namespace

LinearImage decode_linear(LoadedImage&& file, const ColorConfig& colors, const ColorSpace& space, int threads)
{
    LinearImage out = linear_description(file, space);
    const RowDecoder decoder(file, colors, space, out.premultiplied && !file.alpha_associated, false);
    out.pixels = Image::uninitialized(file.width, file.height, file.channels);
    decoder.decode(0, out.pixels.view(), threads);
    file = LoadedImage();  // release the stored copy
    return out;
}

namespace {

// A file's description of values in memory, without the values: they stay
// where the caller has them.
LoadedImage described(const PixelsInMemory& pixels)
{
    if (pixels.width <= 0 || pixels.height <= 0 || pixels.channels <= 0 || !pixels.values)
        throw UsageError("an image needs a width, a height and channels");
    if (pixels.alpha_channel >= pixels.channels)
        throw UsageError("alpha channel " + std::to_string(pixels.alpha_channel) + " of an image of " +
                         std::to_string(pixels.channels) + " channels");
    LoadedImage file;
    file.stored_type = pixels.type;
    file.alpha_channel = pixels.alpha_channel;
    file.alpha_associated = pixels.alpha_associated;
    file.width = pixels.width;
    file.height = pixels.height;
    file.channels = pixels.channels;
    return file;
}

}  // namespace

ColorSpace choose_colorspace(const PixelsInMemory& pixels, const ColorConfig& colors, const std::string& colorspace)
{
    if (!colorspace.empty())
        colors.resolve(colorspace);
    return choose_colorspace(described(pixels), colors, colorspace);
}

bool decodes_to_itself(const PixelsInMemory& pixels, const ColorSpace& space)
{
    return pixels.type == PixelType::Float &&
           (space.kind == TransferKind::Raw ||
            (space.kind == TransferKind::Linear && (pixels.alpha_channel < 0 || pixels.alpha_associated)));
}

LinearImage decode_linear(const PixelsInMemory& pixels, const ColorConfig& colors, const std::string& colorspace,
                          int threads)
{
    const ColorSpace space = choose_colorspace(pixels, colors, colorspace);
    const LoadedImage file = described(pixels);
    LinearImage out = linear_description(file, space);
    const bool premultiply_now = out.premultiplied && !pixels.alpha_associated;
    out.pixels = Image::uninitialized(pixels.width, pixels.height, pixels.channels);
    if (pixels.type == PixelType::Float) {
        const float* values = static_cast<const float*>(pixels.values);
        std::copy_n(values, out.pixels.size(), out.pixels.data());
        colors.to_linear(out.pixels.view(), out.alpha_channel, space, PixelType::Float, threads);
        if (premultiply_now)
            premultiply(out.pixels.view(), out.alpha_channel, threads);
    } else {
        const RowDecoder decoder(file, colors, space, premultiply_now, false);
        decoder.decode_stored(static_cast<const unsigned char*>(pixels.values), out.pixels.view(), threads);
    }
    return out;
}

LinearImage load_linear(const std::string& path, const ColorConfig& colors, const std::string& colorspace,
                        const ReadOptions& options)
{
    // An unknown name is a usage error even before the input is read.
    if (!colorspace.empty())
        colors.resolve(colorspace);
    LoadedImage file = load_stored(path, options);
    const ColorSpace space = choose_colorspace(file, colors, colorspace);
    return decode_linear(std::move(file), colors, space, options.threads);
}

}  // namespace mip
