// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// Writing a plain image: the output formats and what each stores, then the
// file through mipkit's writers (TIFF, OpenEXR, PNG) or the OpenImageIO
// module, under a temporary name renamed into place when complete.

#include "mip/io/image_io.h"

#include "core/temp_file.h"
#include "io/exr_image_writer.h"
#include "io/oiio_backend.h"
#include "io/png_writer.h"
#include "io/tiff_image_writer.h"
#include "mip/core/buffer.h"
#include "mip/core/error.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

namespace mip {

namespace {

struct OutputFormat {
    std::string_view name;  // as given to --format
    std::string_view extensions;
    bool integers;  // stores uint8/uint16
    bool floats;    // stores half/float
    PixelType fallback;  // written when the wanted type cannot be stored
    bool associated;     // the format's alpha convention: premultiplied or straight
    bool one_stream;     // compressed as one serial stream as the rows arrive
};

constexpr std::array<OutputFormat, 5> output_formats{{
    {"png", ".png", true, false, PixelType::UInt16, false, true},
    {"tif", ".tif .tiff .tx", true, true, PixelType::UInt16, true, false},
    {"exr", ".exr", false, true, PixelType::Half, true, false},
    {"jpg", ".jpg .jpeg", true, false, PixelType::UInt8, false, false},
    {"hdr", ".hdr", false, true, PixelType::Float, false, false},
}};

const OutputFormat* find_output_format(const std::string& path, const std::string& format)
{
    std::string ext;
    if (!format.empty()) {
        ext = "." + format;
    } else {
        ext = std::filesystem::path(path).extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    }
    for (const OutputFormat& f : output_formats) {
        if ("." + std::string(f.name) == ext)
            return &f;
        std::istringstream words{std::string(f.extensions)};
        std::string w;
        while (words >> w)
            if (w == ext)
                return &f;
    }
    return nullptr;
}

}  // namespace

std::string output_format_names()
{
    std::string out;
    for (const OutputFormat& f : output_formats)
        out += std::string(out.empty() ? "" : ", ") + std::string(f.name);
    return out;
}

PixelType storable_image_type(const std::string& path, const std::string& format, PixelType wanted)
{
    const OutputFormat* f = find_output_format(path, format);
    if (!f)
        throw UsageError((format.empty() ? path : format) + ": unknown output format (" +
                         output_format_names() + ")");
    const bool integer = info(wanted).is_integer;
    return (integer ? f->integers : f->floats) ? wanted : f->fallback;
}

bool output_alpha_associated(const std::string& path, const std::string& format)
{
    const OutputFormat* f = find_output_format(path, format);
    return f && f->associated;
}

bool output_written_as_one_stream(const std::string& path, const std::string& format)
{
    const OutputFormat* f = find_output_format(path, format);
    return f && f->one_stream;
}

namespace {

// The checks write_image and write_encoded_image share: the format, and that it
// stores the type.
const OutputFormat& checked_output_format(const std::string& path, const ImageWriteOptions& options)
{
    const OutputFormat* f = find_output_format(path, options.format);
    if (path == "-" && options.format.empty())
        throw UsageError("-o -: give the format of standard output with --format (" + output_format_names() + ")");
    if (!f)
        throw UsageError((options.format.empty() ? path : options.format) + ": unknown output format (" +
                         output_format_names() + ")");
    const bool integer = info(options.data_type).is_integer;
    if ((integer && !f->integers) || (!integer && !f->floats))
        throw UsageError(std::string(path == "-" ? "-" : path) + ": " + std::string(f->name) + " cannot store " +
                         std::string(to_string(options.data_type)));
    return *f;
}

}  // namespace

void write_image(const std::string& path, ConstImageView linear, const ColorConfig& colors,
                 const ImageWriteOptions& options)
{
    checked_output_format(path, options);
    ByteBuffer buffer(size_t(linear.width * linear.height * linear.channels) * info(options.data_type).bytes);
    colors.encode(linear, options.alpha_channel, options.colorspace, options.data_type, buffer.data(),
                  options.threads);
    write_encoded_image(path, linear.width, linear.height, linear.channels, buffer.data(), options);
}

void write_encoded_image(const std::string& path, int64_t width, int64_t height, int channels, const void* encoded,
                         const ImageWriteOptions& options)
{
    const OutputFormat& f = checked_output_format(path, options);
    const std::string ext = "." + std::string(f.name);
    const std::string temp = path == "-" ? detail::private_temp_file(ext) : detail::sibling_temp_path(path);
    const std::string shown = path == "-" ? std::string("-") : path;
    const auto* pixels = static_cast<const unsigned char*>(encoded);
    detail::PlainImageSpec spec;
    spec.width = width;
    spec.height = height;
    spec.channels = channels;
    spec.data_type = options.data_type;
    if (options.channel_names.size() == size_t(channels))
        spec.channel_names = options.channel_names;
    spec.alpha_channel = options.alpha_channel;
    spec.alpha_associated = options.alpha_associated;
    spec.colorspace_tag = options.colorspace.tag();
    spec.compression = options.compression;
    spec.extension = ext;
    spec.threads = options.threads;
    spec.rows_ready = options.rows_ready;

    std::optional<std::string> why;
    try {
        if (f.name == "tif")
            why = detail::write_tiff_image(temp, spec, pixels);
        else if (f.name == "exr")
            why = detail::write_exr_image(temp, spec, pixels, options.threads);
        else if (f.name == "png" && options.compression.empty())
            why = detail::write_png_image(temp, spec, pixels);
        if (!why)
            why = spec.ready(height) ? detail::oiio_backend().write_image(temp, spec, pixels)
                                     : std::string("the rows to write never came");
    } catch (const Error&) {
        detail::remove_quietly(temp);
        throw;
    }
    if (!why->empty()) {
        detail::remove_quietly(temp);
        throw Error(shown + ": cannot write: " + *why);
    }
    if (path != "-") {
        detail::commit_temp(temp, path);
        return;
    }
    // Standard output: only a finished file is copied out.
    std::ifstream in(temp, std::ios::binary);
    std::cout << in.rdbuf();
    std::cout.flush();
    in.close();
    detail::remove_quietly(temp);
    if (!std::cout)
        throw Error("-: cannot write to standard output");
}

}  // namespace mip
