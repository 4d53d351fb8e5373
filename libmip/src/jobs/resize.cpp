// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/jobs/resize.h"
#include "mip/jobs/resize_options.h"

#include "mip/core/error.h"
#include "mip/core/parallel.h"
#include "io/loaded_image.h"
#include "mip/io/memory_cap.h"
#include "mip/texture/texture_writer.h"
#include "jobs/finished_rows.h"

#include <atomic>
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

namespace {

Image resample_view(ConstImageView linear, int alpha_channel, bool data, const SizeRequest& size,
                    const ResampleOptions& options, int64_t max_memory)
{
    const auto [w, h] = target_size(linear.width, linear.height, size);
    check_memory_cap("output", w, h, linear.channels, memory_cap(max_memory));
    Image out = Image::uninitialized(w, h, linear.channels);
    resample_linear(linear, out.view(), alpha_channel, data, options);
    return out;
}

}  // namespace

Image resample_image(const LinearImage& image, const SizeRequest& size, const ResampleOptions& options,
                     int64_t max_memory)
{
    return resample_view(image.pixels.view(), image.alpha_channel, image.space.kind == TransferKind::Raw, size,
                         options, max_memory);
}

Image resample_image(const PixelsInMemory& pixels, const ColorConfig& colors, const std::string& colorspace,
                     const SizeRequest& size, const ResampleOptions& options, int64_t max_memory)
{
    const ColorSpace space = choose_colorspace(pixels, colors, colorspace);
    if (!decodes_to_itself(pixels, space))
        return resample_image(decode_linear(pixels, colors, colorspace, options.threads), size, options, max_memory);
    const int64_t row = pixels.width * pixels.channels;
    const ConstImageView values{static_cast<const float*>(pixels.values), pixels.width, pixels.height,
                                pixels.channels, pixels.channels, row};
    return resample_view(values, pixels.alpha_channel, space.kind == TransferKind::Raw, size, options, max_memory);
}

namespace {

// Everything that does not need the pixels, before any reading.
void check_job(const ResizeOptions& options)
{
    check_options(options, resize_option_table(), OptionSpelling::Cli);
    if (options.input.empty())
        throw UsageError("no input file");
    if (options.output.empty())
        throw UsageError("no output file (-o)");
    const PixelType probe = options.data_type.value_or(PixelType::UInt8);
    if (options.output == "-" && options.format.empty())
        throw UsageError("-o -: give the format of standard output with --format (" + output_format_names() + ")");
    // Throws for an unknown format, and says what an asked-for type would become.
    if (storable_image_type(options.output, options.format, probe) != probe && options.data_type)
        throw UsageError(options.output + ": cannot store " + std::string(to_string(probe)) + " in that format");
    if (!options.compression.empty()) {
        // The tiled-texture formats' compressions apply to plain files as well.
        const std::string name = options.format.empty() ? options.output : "x." + options.format;
        const std::optional<FileFormat> f = format_for_path(name);
        if (!f || !supports_compression(*f, options.compression))
            throw UsageError(options.output + ": compression '" + options.compression +
                             "' is not one of that format's" +
                             (f ? " (" + std::string(info(*f).compressions) + ")" : " (only tif and exr take one)"));
    }
    if (options.size.width == 0 && options.size.height == 0 && options.size.scale_x == 0 &&
        options.size.scale_y == 0)
        throw UsageError("no output size (--size, --scale, --width or --height)");
}

// How the output is written, but for its alpha convention.
ImageWriteOptions write_options(const ResizeOptions& options, const LoadedImage& file, const ColorSpace& space)
{
    ImageWriteOptions write;
    write.data_type = options.data_type.value_or(storable_image_type(options.output, options.format, file.stored_type));
    write.colorspace = space;
    write.alpha_channel = file.alpha_channel;
    write.channel_names = file.channel_names;
    write.format = options.format;
    write.compression = options.compression;
    write.threads = options.resample.threads;
    return write;
}

// A strip TIFF's rows are read by the workers as they need them; a PNG's are
// decoded on a thread of their own while the workers start on the first.
LoadOptions read_options(const ResizeOptions& options)
{
    LoadOptions read;
    read.threads = options.resample.threads;
    read.lazy = true;
    read.background = true;
    read.max_bytes = memory_cap(options.max_memory);
    return read;
}

}  // namespace

ResizeResult resize_file(const ResizeOptions& options)
{
    check_job(options);
    const ColorConfig colors = ColorConfig::load(options.colorconfig);

    // The input stays in its stored type (a quarter of float's memory for 8-bit
    // files) and is decoded a band of rows at a time as the resampler needs it.
    if (!options.colorspace.empty())
        colors.resolve(options.colorspace);  // a usage error before any reading
    const LoadOptions read = read_options(options);
    const LoadedImage file = load_stored(options.input, read, false);
    const ColorSpace space = choose_colorspace(file, colors, options.colorspace);
    const std::pair<int64_t, int64_t> out_size = target_size(file.width, file.height, options.size);
    const int64_t out_w = out_size.first, out_h = out_size.second;
    check_memory_cap(options.output, out_w, out_h, file.channels, read.max_bytes);
    const int alpha = file.alpha_channel;
    const bool data = space.kind == TransferKind::Raw;
    const bool premultiplied = alpha >= 0 && !data;
    const RowDecoder decoder(file, colors, space, premultiplied && !file.alpha_associated, false);

    // Filtered premultiplied (data as it is), then stored in the output format's
    // own alpha convention, encoded a band at a time as the resampler finishes
    // them: the output exists only as the values the file takes.
    const bool store_associated = output_alpha_associated(options.output, options.format);
    ImageWriteOptions write = write_options(options, file, space);
    write.alpha_associated = premultiplied ? store_associated : file.alpha_associated;
    const size_t row_bytes = size_t(out_w) * size_t(file.channels) * info(write.data_type).bytes;
    ByteBuffer encoded(row_bytes * size_t(out_h));
    ResizeResult result;
    // The file is written on a thread of its own as the rows arrive (in order:
    // the same file as one written at the end). With one thread, one thing at
    // a time: the writer waits for every row. With more, a PNG writer, the
    // job's slowest part, has a core of its own.
    const int threads = resolve_threads(options.resample.threads);
    const int workers = threads > 1 && output_written_as_one_stream(options.output, options.format) ? threads - 1
                                                                                                     : threads;
    detail::FinishedRows finished(out_h);
    write.rows_ready = [&](int64_t rows) { return finished.wait(threads > 1 ? rows : out_h); };
    Task writer([&] { write_encoded_image(options.output, out_w, out_h, file.channels, encoded.data(), write); });
    try {
        const AxisWeights wx = axis_plan(file.width, out_w, options.resample.wrap_x, options.resample);
        const AxisWeights wy = axis_plan(file.height, out_h, options.resample.wrap_y, options.resample);
        // Both run on the workers, for a few rows at a time.
        std::atomic<uint64_t> clamped{0};
        const RowSink sink = [&](int64_t y0, ImageView rows) {
            if (!data)
                clamped += clamp_to_color_range(rows, alpha, 1);
            if (premultiplied && !store_associated)
                unpremultiply(rows, alpha, 1);
            colors.encode(rows, alpha, space, write.data_type, encoded.data() + size_t(y0) * row_bytes, 1);
            finished.finished(y0, rows.height);
        };
        const ResampleSource source(file.width, file.height, file.channels,
                                    [&](int64_t y0, ImageView rows) { decoder.decode(y0, rows, 1); });
        resample(source, sink, wx, wy, workers);
        result.clamped = clamped;
    } catch (...) {
        // The reading's error, not the writer's giving up for want of rows.
        finished.fail();
        try {
            writer.wait();
        } catch (...) {
        }
        throw;
    }
    writer.wait();

    result.in_width = file.width;
    result.in_height = file.height;
    result.out_width = out_w;
    result.out_height = out_h;
    result.channels = file.channels;
    result.data_type = write.data_type;
    result.colorspace = space.name;
    return result;
}

}  // namespace mip
