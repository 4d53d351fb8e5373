// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// The preparation of a streamed texture job: level 0 stays in its stored type
// (only level 1 and below are ever held as float), a scan first when the file
// must say its average colour before its first tile or level 0 may hold
// non-finite values, and the choice of handing its bands to the writer as
// stored.

#include "jobs/level0_plan.h"
#include "texture/channel_sums.h"
#include "mip/core/error.h"

#include <algorithm>
#include <optional>

namespace mip::detail {

// Whether a streamed job learns the average colour and the hash on its way
// (no scan first): a file that takes them until level 0 ends (TIFF) with a
// level 1 (whose filter sums every row) from integer values
// (which hold no non-finite values).
bool learns_on_the_way(const Job& job)
{
    const LoadedImage& f = job.file;
    return info(job.format).late_metadata && info(f.stored_type).is_integer &&
           has_level1(job.options, f.width, f.height);
}

namespace {

// Codes decoded exactly and encoded again give the same codes (sRGB and linear
// tables round-trip every code, tested) when nothing is premultiplied.
bool codes_kept(const Job& job)
{
    const LoadedImage& f = job.file;
    const TransferKind k = job.space.kind;
    const bool exact_space = k == TransferKind::SRGB || k == TransferKind::Linear || k == TransferKind::Raw;
    return (!f.stored.empty() || f.lazy) && job.type == f.stored_type && exact_space &&
           !(job.premultiplied && !f.alpha_associated);
}

// What a scan of level 0 before the pass finds: the sums for the average
// colour, the non-finite values, and the range of its values (within which a
// float texture's coarser levels are kept).
struct Level0Scan {
    ChannelSums sums;
    NonFiniteScan found;
    ColorRange range;
};

Level0Scan scan_level0(const Job& job, const RowDecoder& raw, bool zero)
{
    const LoadedImage& file = job.file;
    const int threads = job.options.threads;
    const int64_t band_rows = std::max<int64_t>(job.options.tile_height, 64);
    Level0Scan scan;
    Image band(file.width, std::min(band_rows, file.height), file.channels);
    for (int64_t y0 = 0; y0 < file.height; y0 += band_rows) {
        ImageView view = band.view();
        view.height = std::min(band_rows, file.height - y0);
        raw.decode(y0, view, threads);
        // Integer files cannot hold non-finite values (as in the in-memory path).
        const NonFiniteScan s = info(file.stored_type).is_integer ? NonFiniteScan{} : scan_nonfinite(view, threads);
        if (s.count && !scan.found.count) {
            scan.found.first_x = s.first_x;
            scan.found.first_y = s.first_y + y0;
            scan.found.first_channel = s.first_channel;
        }
        scan.found.count += s.count;
        if (zero)
            replace_nonfinite(view, NanPolicy::Black, threads);
        if (!info(file.stored_type).is_integer)
            scan.range = scan.range.widened_to(view, file.alpha_channel, threads);
        scan.sums.add(view, threads);
    }
    return scan;
}

}  // namespace

// Large inputs: level 0 stays in its stored type. A scan first finds the
// average colour and any non-finite value when the file must say them
// before its first tile (OpenEXR's header) or level 0 may hold such values
// (half and float inputs); otherwise the filter's rows give the average and a
// file read on the way its hash, at the end. Every byte written is the same as
// prepare_whole's.
Level0Plan prepare_stored(Job& job)
{
    const MakeTextureOptions& options = job.options;
    LoadedImage& file = job.file;
    MakeTextureResult& result = job.result;
    const bool zero = options.nan == NanPolicy::Black;
    const bool premultiply = job.premultiplied && !file.alpha_associated;
    std::optional<Level0Scan> scan;
    if (!learns_on_the_way(job)) {
        scan = scan_level0(job, RowDecoder(file, job.colors, job.space, premultiply, false), zero);
        check_nonfinite(job, scan->found);
        result.replaced = zero ? scan->found.count : 0;
    }
    Level0Plan plan;
    plan.decoder.emplace(file, job.colors, job.space, premultiply, zero);
    // Level 0 as stored when that is what the file takes: codes, or half
    // values in linear light (or data), which go through float and back
    // exactly (level 0 of a half file is not clamped), when nothing needs
    // replacing.
    const bool same_halves = job.type == PixelType::Half && job.space.kind != TransferKind::SRGB &&
                             job.space.kind != TransferKind::OCIO && scan && scan->found.count == 0;
    plan.same_codes =
        codes_kept(job) && (job.type == PixelType::UInt8 || job.type == PixelType::UInt16 || same_halves);
    plan.write = job.write_options(file.alpha_channel, file.channel_names);
    if (scan) {
        plan.write.range = scan->range;
        plan.mean = scan->sums.mean();
    }
    plan.channels = file.channels;
    plan.mipmapped = options.mipmap;
    plan.filter_level1 = has_level1(options, file.width, file.height);
    plan.pyramid = pyramid_options(options, file.alpha_channel);
    plan.premultiplied = job.premultiplied && !file.alpha_associated;
    return plan;
}

}  // namespace mip::detail
