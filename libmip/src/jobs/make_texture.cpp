// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/jobs/make_texture.h"
#include "mip/core/text_file.h"

#include "core/release_pages.h"
#include "io/stored_bands.h"
#include "core/temp_file.h"
#include "mip/texture/alpha_coverage.h"
#include "mip/color/color.h"
#include "mip/texture/detect.h"
#include "mip/core/error.h"
#include "mip/core/hash.h"
#include "mip/io/image_io.h"
#include "mip/texture/normal_map.h"
#include "mip/core/parallel.h"
#include "mip/texture/pyramid.h"
#include "mip/version.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <atomic>
#include <optional>

namespace mip {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Every option that changes the output file, in one canonical string (no
// spaces: TIFF keeps it in the ImageDescription). Threads, verbosity and update
// mode do not change the file and are left out.
std::string options_string(const MakeTextureOptions& o, const ColorSpace& space, PixelType type)
{
    char coverage[32] = "none";
    if (o.alpha_coverage)
        std::snprintf(coverage, sizeof coverage, "%.9g", double(*o.alpha_coverage));
    std::string s = "filter=" + std::string(to_string(o.filter)) + ",swrap=" + std::string(to_string(o.wrap_s)) +
                    ",twrap=" + std::string(to_string(o.wrap_t)) + ",tile=" + std::to_string(o.tile_width) + "x" +
                    std::to_string(o.tile_height) + ",type=" + std::string(to_string(type)) +
                    ",compression=" + o.compression + ",colorspace=" + space.name + ",mipmap=" + (o.mipmap ? "1" : "0") +
                    ",nan=" + std::string(nan_policy_table[size_t(o.nan)].name) + ",coverage=" + coverage +
                    ",normal=" + (o.normal_map ? "1" : "0") + ",detect=" + (o.constant_detect ? "c" : "") +
                    (o.opaque_detect ? "o" : "") + (o.monochrome_detect ? "m" : "");
    std::replace(s.begin(), s.end(), ' ', '_');
    return s;
}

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
    write.compression = options.compression;
    write.wrap_s = options.wrap_s;
    write.wrap_t = options.wrap_t;
    write.colorspace = space;
    write.alpha_channel = alpha;
    write.alpha_associated = premultiplied;
    write.channel_names = names;
    write.threads = options.threads;
    // Integer inputs filtered without negative lobes stay inside [0, 1] (colour
    // premultiplied by alpha <= 1): nothing to clamp, and no pass to pay for it.
    write.clamp_to_range = space.kind != TransferKind::Raw && !options.normal_map &&
                           (info(options.filter).negative_lobes || !info(input_type).is_integer);
    write.metadata = {{"mipkit:version", MIP_VERSION_STRING},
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

PyramidOptions pyramid_options(const MakeTextureOptions& options)
{
    PyramidOptions pyramid;
    pyramid.filter = options.filter;
    pyramid.wrap_s = options.wrap_s;
    pyramid.wrap_t = options.wrap_t;
    pyramid.threads = options.threads;
    return pyramid;
}

// Levels 1 and below, held as float, after a streamed level 0. Each is given
// back as soon as it is written (level 1 of a 4096^2 RGB input is 50 MB, whose
// unmapping at exit would be work for one core after the other has finished).
void write_levels(TextureFile& texture, std::vector<Image> levels, MakeTextureResult& result)
{
    const Clock::time_point start = Clock::now();
    for (Image& level : levels) {
        texture.write_level_in_place(level.view());
        result.level_sizes.emplace_back(level.width(), level.height());
        level = Image();
    }
    result.seconds_write += seconds_since(start);
}

// The cache key (input pixels + everything that shapes the file + version)
// and the options string recorded with it.
void set_key(MakeTextureResult& result, const MakeTextureOptions& options, const ColorConfig& colors,
             const ColorSpace& space, PixelType type, const Digest& content)
{
    result.options = options_string(options, space, type);
    std::string key_text = content.hex() + " " + result.options + " mipkit-" MIP_VERSION_STRING;
    if (space.kind == TransferKind::OCIO)
        key_text += " ocio=" + colors.cache_id();
    result.hash = digest(key_text).hex();
}

// Codes decoded exactly and encoded again give the same codes (sRGB and linear
// tables round-trip every code, tested) when nothing is premultiplied.
bool codes_kept(const LoadedImage& file, const ColorSpace& space, PixelType type, bool premultiplied)
{
    const bool exact_space = space.kind == TransferKind::SRGB || space.kind == TransferKind::Linear ||
                             space.kind == TransferKind::Raw;
    return (!file.stored.empty() || file.lazy) && type == file.stored_type && exact_space &&
           !(premultiplied && !file.alpha_associated);
}

// Whether a streamed job takes stream_codes_tiff: 8- or 16-bit codes kept as
// they are, to a mipmapped TIFF larger than one texel.
bool one_pass_tiff(const MakeTextureOptions& options, const LoadedImage& file, const ColorSpace& space,
                   PixelType type, bool premultiplied)
{
    return codes_kept(file, space, type, premultiplied) && (type == PixelType::UInt8 || type == PixelType::UInt16) &&
           *format_for_path(options.output) == FileFormat::Tiff && options.mipmap &&
           (file.width > 1 || file.height > 1);
}

// Large 8- or 16-bit inputs written as TIFF from their own codes (see
// stream_texture): one pass over level 0 instead of three. Level 1 is filtered
// from decoded rows, the same decoded rows give the average colour (RowSums:
// the same sums as the scan would), and level 0's tiles are handed to the
// compression workers as the filter moves down, so both cores have work. A PNG
// may still be arriving (ReadOptions::background): the filter waits for its
// rows, and its hash comes at the end. A strip TIFF is read as the filter first
// asks for its rows (ReadOptions::lazy), a tile band at a time (StoredBands),
// hashed in order as its tiles are written, each band's buffer reused once
// both the filter and the tiles are done with it. TIFF takes the average and
// the hashes in its description until level 0's directory is written.
// Every byte written is the same as stream_texture's and the in-memory path's.
void stream_codes_tiff(const MakeTextureOptions& options, const ColorConfig& colors, const ColorSpace& space,
                       PixelType type, bool premultiplied, LoadedImage& file, const RowDecoder& decoder,
                       TextureFile& texture, MakeTextureResult& result)
{
    const int64_t w = file.width, h = file.height, th = options.tile_height;
    const int channels = file.channels;
    const size_t row_bytes = size_t(w) * size_t(channels) * info(file.stored_type).bytes;
    RowSums sums(w, h, channels);
    std::optional<detail::StoredBands> bands;
    std::optional<DigestStream> hash;
    std::vector<int64_t> rows_done;  // per band: the rows level 1 has finished with
    if (file.lazy) {
        bands.emplace(*file.lazy, h, row_bytes, th);
        hash.emplace();
        rows_done.assign(size_t(bands->bands()), 0);
    }
    int64_t written = 0;  // level-0 rows handed to the writer
    // A band goes back to the pool once its tiles are written and level 1 is
    // done with all its rows.
    const auto try_release = [&](int64_t b) {
        const bool tiles_written = std::min(h, (b + 1) * th) <= written;
        if (!bands->released(b) && tiles_written && rows_done[size_t(b)] == bands->rows_in(b))
            bands->release(b);
    };
    // Whole tile bands, so the last one may reach past `row`: a PNG still
    // arriving is waited for up to its end.
    const auto write_through = [&](int64_t row) {
        for (; written < std::min(row, h); written += std::min(th, h - written)) {
            const int64_t n = std::min(th, h - written);
            if (file.arrival)
                file.arrival->wait(written + n);
            // A band no filter tap read (none, for a 2:1 step) is read here.
            const unsigned char* p = bands ? bands->row(written) : file.stored.data() + size_t(written) * row_bytes;
            texture.write_encoded_band(p, written, n);
            if (hash)
                hash->add(p, size_t(n) * row_bytes);
        }
    };
    // Called by the filter's workers, a few rows each.
    const RowSource rows = [&](int64_t y0, ImageView out) {
        if (bands) {
            for (int64_t y = 0; y < out.height; ++y) {
                ImageView one = out;
                one.data = out.row(y);
                one.height = 1;
                decoder.decode_stored(bands->row(y0 + y), one, 1);
            }
        } else {
            decoder.decode(y0, out, 1);
        }
        sums.add(y0, out, 1);
    };
    // Rows level 1 has finished with (every filter's 2:1 footprint reads every
    // row, so they are summed), in order, one call at a time: level-0 tiles
    // handed to the writer down to them, then the rows given back to the
    // system, except while a PNG is still arriving: its hash is taken over all
    // its rows at the end.
    const auto done = [&](int64_t begin, int64_t end) {
        MIP_ASSERT(sums.first_missing(begin, end) == end);
        const int64_t before = written;
        if (bands)
            for (int64_t b = begin / th; b * th < end; ++b)
                rows_done[size_t(b)] += std::min(end, (b + 1) * th) - std::max(begin, b * th);
        // Tiles need only the stored rows, so they are written through `end`
        // even where the filter is not yet done with rows above `begin` (a
        // periodic wrap's first rows, last read by the last outputs).
        write_through(end);
        if (!file.arrival && !bands)
            detail::release_pages(file.stored.data() + size_t(begin) * row_bytes, size_t(end - begin) * row_bytes);
        report(options, 0.25 + 0.6 * double(written) / double(h), "filter");
        if (bands) {
            for (int64_t b = begin / th; b * th < end; ++b)
                try_release(b);
            for (int64_t b = before / th; b * th < written; ++b)
                try_release(b);
        }
    };
    const PyramidOptions pyramid = pyramid_options(options);
    const Clock::time_point start = Clock::now();
    texture.begin_level(w, h);
    // A filter worker ahead of done() compresses level-0 tiles meanwhile.
    Image level1 = next_level(w, h, channels, rows, pyramid, done, [&] { return texture.help_compress(); });
    write_through(h);
    // A PNG read in the background has arrived by now, and a lazy TIFF's rows
    // have all been hashed: the key.
    if (file.arrival) {
        finish_loading(file);
        file.content = content_digest(file, options.threads);
        set_key(result, options, colors, space, type, file.content);
    } else if (hash) {
        file.content = content_digest(file, hash->finish());
        set_key(result, options, colors, space, type, file.content);
    }
    const TextureWriteOptions write = write_options(options, space, type, file.stored_type, file.alpha_channel,
                                                    premultiplied, file.channel_names, result, file.content.hex());
    texture.set_level0_metadata(sums.total().mean(), write.metadata);
    texture.end_level();
    result.level_sizes.emplace_back(w, h);
    bands.reset();
    file = LoadedImage();  // level 0 is written and filtered: release it
    std::vector<Image> levels = build_pyramid(std::move(level1), pyramid);
    result.seconds_filter = seconds_since(start);
    write_levels(texture, std::move(levels), result);
}

// Large inputs: level 0 stays in its stored type and is decoded a band of rows
// at a time, once to scan it (non-finite values, the average colour, whether
// anything needs clamping), once to write it (unless its stored values are
// already what the file takes), once to compute level 1; only level 1 and below
// are held as float.
// Every byte written is the same as the in-memory path's.
MakeTextureResult stream_texture(const MakeTextureOptions& options, const ColorConfig& colors, LoadedImage& file,
                                 const ColorSpace& space, PixelType type, bool premultiplied,
                                 MakeTextureResult result, Clock::time_point start)
{
    const int64_t w = file.width, h = file.height;
    const int channels = file.channels;
    const bool was_associated = file.alpha_associated;
    const int64_t band_rows = std::max<int64_t>(options.tile_height, 64);
    const bool zero = options.nan == NanPolicy::Black;
    const RowDecoder raw(file, colors, space, premultiplied && !file.alpha_associated, false);
    const RowDecoder decoder(file, colors, space, premultiplied && !file.alpha_associated, zero);
    const auto finish = [&](TextureFile& texture) {
        result.clamped = texture.finish().clamped;
        result.channels = channels;
        result.premultiplied = premultiplied && !was_associated;
        report(options, 1.0, "write");
        return std::move(result);
    };

    if (one_pass_tiff(options, file, space, type, premultiplied)) {
        result.seconds_read = seconds_since(start);
        report(options, 0.25, "read");
        const TextureWriteOptions write = write_options(options, space, type, file.stored_type, file.alpha_channel,
                                                        premultiplied, file.channel_names, result,
                                                        file.content.hex());
        TextureFile texture(options.output, colors, write, channels, {}, options.mipmap);
        stream_codes_tiff(options, colors, space, type, premultiplied, file, decoder, texture, result);
        return finish(texture);
    }

    // Scan: non-finite values, the sums for the average colour, and whether any
    // value lies outside the colour range (which writing would clamp).
    ChannelSums sums;
    NonFiniteScan found;
    bool in_range = true;
    {
        Image band(w, std::min(band_rows, h), channels);
        for (int64_t y0 = 0; y0 < h; y0 += band_rows) {
            ImageView view = band.view();
            view.height = std::min(band_rows, h - y0);
            raw.decode(y0, view, options.threads);
            // Integer files cannot hold non-finite values (as in the in-memory path).
            const NonFiniteScan s = info(file.stored_type).is_integer ? NonFiniteScan{}
                                                                      : scan_nonfinite(view, options.threads);
            if (s.count && !found.count) {
                found.first_x = s.first_x;
                found.first_y = s.first_y + y0;
                found.first_channel = s.first_channel;
            }
            found.count += s.count;
            if (zero)
                replace_nonfinite(view, NanPolicy::Black, options.threads);
            if (in_range && file.stored_type == PixelType::Half)
                in_range = count_outside_color_range(view, file.alpha_channel, options.threads) == 0;
            sums.add(view, options.threads);
        }
    }
    result.nonfinite = found.count;
    if (found.count && options.nan == NanPolicy::Error)
        throw nonfinite_error(options.input, found);
    result.replaced = zero ? found.count : 0;
    result.seconds_read = seconds_since(start);
    report(options, 0.25, "read");

    // write_level calls it a band at a time; next_level's workers, a few rows each.
    const RowSource rows = [&](int64_t y0, ImageView out) { decoder.decode(y0, out, options.threads); };
    const RowSource filter_rows = [&](int64_t y0, ImageView out) { decoder.decode(y0, out, 1); };
    const TextureWriteOptions write = write_options(options, space, type, file.stored_type, file.alpha_channel,
                                                    premultiplied, file.channel_names, result, file.content.hex());
    TextureFile texture(options.output, colors, write, channels, sums.mean(), options.mipmap);
    const Clock::time_point write_start = Clock::now();
    // Level 0 from the stored values when they are what the file takes: codes
    // (here when the output is EXR or not mipmapped), or half values in linear
    // light (or data), which go through float and back exactly, when nothing
    // needs clamping or replacing.
    const bool same_halves = type == PixelType::Half && space.kind != TransferKind::SRGB &&
                             space.kind != TransferKind::OCIO && found.count == 0 && in_range;
    const bool kept = codes_kept(file, space, type, premultiplied);
    const bool same_codes = kept && (type == PixelType::UInt8 || type == PixelType::UInt16 || same_halves);
    if (same_codes)
        texture.write_level_encoded(w, h, file.stored.data());
    else
        texture.write_level(w, h, rows);
    result.level_sizes.emplace_back(w, h);
    result.seconds_write += seconds_since(write_start);
    report(options, 0.5, "write");

    if (options.mipmap && (w > 1 || h > 1)) {
        const PyramidOptions pyramid = pyramid_options(options);
        const Clock::time_point filter_start = Clock::now();
        // The stored rows level 1 has finished with go back to the system as the
        // pass moves down (a 16k RGBA half input is 2 GiB of them).
        const size_t row_bytes = size_t(w) * size_t(channels) * info(file.stored_type).bytes;
        int64_t finished = 0;  // level-0 rows the level-1 pass is done with, for the progress line
        const auto release = [&](int64_t begin, int64_t end) {
            if (!file.stored.empty())
                detail::release_pages(file.stored.data() + size_t(begin) * row_bytes, size_t(end - begin) * row_bytes);
            finished = std::max(finished, end);
            report(options, 0.5 + 0.35 * double(finished) / double(h), "filter");
        };
        Image level1 = next_level(w, h, channels, filter_rows, pyramid, release);
        file = LoadedImage();  // level 0 is written and filtered: release it
        std::vector<Image> levels = build_pyramid(std::move(level1), pyramid);
        result.seconds_filter = seconds_since(filter_start);
        write_levels(texture, std::move(levels), result);
    }
    return finish(texture);
}

}  // namespace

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
    if (options.alpha_coverage && !(*options.alpha_coverage > 0.0f && *options.alpha_coverage <= 1.0f))
        throw UsageError("--alpha-coverage takes a threshold in (0, 1]");
    if (options.normal_map && !options.colorspace.empty() && options.colorspace != "raw")
        throw UsageError("--normal-map stores vectors, not colour: no --colorspace but raw");
}

MakeTextureResult make_texture(const MakeTextureOptions& options)
{
    validate(options);
    const Clock::time_point start = Clock::now();
    const ColorConfig colors = ColorConfig::load(options.colorconfig);
    MakeTextureResult result;
    result.input = options.input;
    result.output = options.output;
    result.filter = std::string(to_string(options.filter));

    // Read, keeping the stored values (a quarter to a half of float's memory).
    if (!options.colorspace.empty())
        colors.resolve(options.colorspace);  // a usage error before any reading
    // A non-interlaced PNG going the one-pass way (stream_codes_tiff) is
    // decoded on its own thread while the pass starts on its first rows.
    const bool plain = !options.normal_map && !options.constant_detect && !options.opaque_detect &&
                       !options.monochrome_detect && !options.alpha_coverage && options.nan != NanPolicy::Fill;
    const FileFormat format = *format_for_path(options.output);
    ReadOptions read{options.threads, options.silence_codec_messages};
    read.background = plain && !options.update && options.mipmap && format == FileFormat::Tiff &&
                      options.stream_above_bytes >= 0;
    // A strip TIFF going that way is read as the pass asks for its rows.
    read.lazy = read.background;
    LoadedImage file = load_stored(options.input, read, false);
    const ColorSpace space =
        options.normal_map ? colors.resolve("raw") : choose_colorspace(file, colors, options.colorspace);
    const PixelType type = options.data_type.value_or(storable_type(format, file.stored_type));
    result.colorspace = options.normal_map ? "normal" : space.name;
    result.data_type = type;
    result.dependencies.push_back(options.input);
    if (space.kind == TransferKind::OCIO && !colors.source().empty())
        result.dependencies.push_back(colors.source());

    const bool data = space.kind == TransferKind::Raw;
    const bool premultiplied = file.alpha_channel >= 0 && !data;
    const double float_bytes = double(file.width) * double(file.height) * file.channels * sizeof(float);
    const bool stream = plain && options.stream_above_bytes >= 0 && float_bytes > double(options.stream_above_bytes);
    if ((file.arrival || file.lazy) && !(stream && one_pass_tiff(options, file, space, type, premultiplied)))
        finish_loading(file, options.threads);
    // Rows still arriving or still in the file: the one-pass path sets the key
    // once they are in.
    if (!file.arrival && !file.lazy) {
        file.content = content_digest(file, options.threads);
        set_key(result, options, colors, space, type, file.content);
    }
    if (options.update && std::filesystem::exists(options.output) &&
        read_recorded(options.output, "mipkit:hash") == result.hash) {
        result.skipped = true;
        result.seconds_read = seconds_since(start);
        return result;
    }

    if (stream)
        return stream_texture(options, colors, file, space, type, premultiplied, std::move(result), start);

    const std::string input_hash = file.content.hex();
    LinearImage image = decode_linear(std::move(file), colors, space, options.threads);

    // Non-finite values (integer files cannot hold any).
    const NonFiniteScan scan = info(image.stored_type).is_integer ? NonFiniteScan{}
                                                                  : scan_nonfinite(image.pixels.view(), options.threads);
    result.nonfinite = scan.count;
    if (scan.count && options.nan == NanPolicy::Error)
        throw nonfinite_error(options.input, scan);
    if (scan.count)
        result.replaced = replace_nonfinite(image.pixels.view(), options.nan, options.threads);
    result.seconds_read = seconds_since(start);
    report(options, 0.25, "read");

    // Detection, on the decoded values.
    int alpha = image.alpha_channel;
    std::vector<std::string> names = image.channel_names;
    auto drop_to = [&](const std::vector<int>& keep) {
        image.pixels = keep_channels(image.pixels.view(), keep);
        std::vector<std::string> kept;
        for (int c : keep)
            kept.push_back(size_t(c) < names.size() ? names[size_t(c)] : "");
        names = kept;
    };
    if (options.opaque_detect && is_opaque(image.pixels.view(), alpha)) {
        std::vector<int> keep;
        for (int c = 0; c < image.pixels.channels(); ++c)
            if (c != alpha)
                keep.push_back(c);
        drop_to(keep);
        alpha = -1;
        result.detected.push_back("opaque");
    }
    if (options.monochrome_detect && !options.normal_map && is_monochrome(image.pixels.view(), alpha)) {
        std::vector<int> keep{0};
        for (int c = 3; c < image.pixels.channels(); ++c)
            keep.push_back(c);
        drop_to(keep);
        if (alpha >= 3)
            alpha -= 2;
        names[0] = "Y";
        result.detected.push_back("monochrome");
    }
    std::vector<float> constant;
    if (options.constant_detect && is_constant(image.pixels.view(), &constant)) {
        // One small level, one tile at most, and the colour in the metadata.
        const int64_t w = std::min<int64_t>(image.pixels.width(), options.tile_width);
        const int64_t h = std::min<int64_t>(image.pixels.height(), options.tile_height);
        Image small(w, h, image.pixels.channels());
        for (int64_t y = 0; y < h; ++y)
            for (int64_t x = 0; x < w; ++x)
                std::copy(constant.begin(), constant.end(), small.view().pixel(x, y));
        image.pixels = std::move(small);
        result.detected.push_back("constant");
    }
    const bool single_level = !options.mipmap || !constant.empty();

    // The pyramid.
    const Clock::time_point filter_start = Clock::now();
    const bool integer_source = info(image.stored_type).is_integer;
    if (options.normal_map)
        decode_normals(image.pixels.view(), integer_source, options.threads);
    PyramidOptions pyramid = pyramid_options(options);
    pyramid.max_levels = single_level ? 1 : 0;
    const size_t level_count = level_sizes(image.pixels.width(), image.pixels.height()).size();
    pyramid.after_level = [&](ImageView level, int index) {
        if (options.normal_map)
            renormalize(level, options.threads);
        report(options, 0.25 + 0.35 * double(index + 1) / double(level_count), "filter");
    };
    const int channels = image.pixels.channels();
    std::vector<Image> levels = build_pyramid(std::move(image.pixels), pyramid);
    if (options.alpha_coverage && alpha >= 0) {
        const double target = alpha_coverage(levels[0].view(), alpha, *options.alpha_coverage);
        for (size_t l = 1; l < levels.size(); ++l)
            preserve_alpha_coverage(levels[l].view(), alpha, *options.alpha_coverage, target);
    }
    if (options.normal_map)
        for (Image& level : levels)
            encode_normals(level.view(), info(type).is_integer, options.threads);
    result.seconds_filter = seconds_since(filter_start);

    // Encode and write.
    const Clock::time_point write_start = Clock::now();
    TextureWriteOptions write =
        write_options(options, image.space, type, image.stored_type, alpha, image.premultiplied, names, result,
                      input_hash);
    if (!constant.empty()) {
        Image one(1, 1, channels);
        std::copy(constant.begin(), constant.begin() + std::min<size_t>(constant.size(), size_t(channels)),
                  one.data());
        if (write.clamp_to_range)
            clamp_to_color_range(one.view(), alpha, 1);
        colors.from_linear(one.view(), alpha, image.space, 1);
        write.constant_color = values_string(std::vector<float>(one.data(), one.data() + one.size()));
    }
    result.clamped = write_texture(options.output, levels, colors, write).clamped;
    result.seconds_write = seconds_since(write_start);
    report(options, 1.0, "write");

    for (const Image& level : levels)
        result.level_sizes.emplace_back(level.width(), level.height());
    result.channels = channels;
    result.premultiplied = image.premultiplied && !image.was_associated;
    return result;
}

BatchResult make_textures(const std::vector<MakeTextureOptions>& jobs, int threads)
{
    BatchResult batch;
    batch.results.resize(jobs.size());
    batch.errors.resize(jobs.size());
    const int total = resolve_threads(threads);
    const int workers = int(std::min<size_t>(size_t(total), std::max<size_t>(jobs.size(), 1)));
    const int per_job = std::max(1, total / std::max(workers, 1));
    std::atomic<size_t> next{0};
    // Each worker takes the next job until none is left.
    parallel_for(workers, workers, [&](int64_t, int64_t) {
        for (size_t i; (i = next.fetch_add(1)) < jobs.size();) {
            MakeTextureOptions job = jobs[i];
            job.threads = per_job;
            try {
                batch.results[i] = make_texture(job);
            } catch (const std::exception& e) {
                batch.errors[i] = e.what();
                if (batch.errors[i].empty())
                    batch.errors[i] = "failed";
            }
        }
    });
    return batch;
}

void write_depfile(const std::string& path,
                   const std::vector<std::pair<std::string, std::vector<std::string>>>& rules)
{
    auto escape = [](const std::string& s) {
        std::string out;
        for (char c : s) {
            if (c == ' ' || c == '#' || c == '\\')
                out += '\\';
            else if (c == '$')
                out += '$';
            out += c;
        }
        return out;
    };
    std::string text;
    for (const auto& [target, dependencies] : rules) {
        text += escape(target) + ":";
        for (const std::string& d : dependencies)
            text += " " + escape(d);
        text += "\n";
    }
    write_text_file(path, text, "dependency file");
}

}  // namespace mip
