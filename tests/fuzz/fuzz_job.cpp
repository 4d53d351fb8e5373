// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
// The whole mkmip job on small images. The bytes choose the size (1..96 per
// axis), channels, stored type and format, filter, wraps, colour space, NaN
// policy, tiles, output type and format, and the pixel values (NaN, +-Inf,
// denormals, +-65504, 1e30 among them). For any input the job fails by the
// error contract or writes a texture for which:
// - the levels have the documented sizes (max(1, n/2) per axis down to 1x1,
//   or one level of one tile at most when a constant image is detected), and the
//   channels are the input's less those an opaque or grey detection drops;
// - the file is the same bytes at 1 and 3 threads, and streamed or in memory;
// - a non-finite input value fails the job unless the policy replaces it, and
//   what is stored is then finite;
// - a constant image (any wrap but black) stays constant at every level.
#include "fuzz_util.h"

#include "mip/color/color.h"
#include "mip/core/filter.h"
#include "mip/core/image.h"
#include "mip/core/wrap.h"
#include "io/loaded_image.h"
#include "jobs/job_tuning.h"
#include "mip/jobs/make_texture.h"
#include "mip/strip/tile_cache.h"
#include "mip/texture/pyramid.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <optional>

namespace {

using fuzz::check;

struct Input {
    mip::Image pixels;
    bool constant = false;
    std::string path;
};

// The input file: stored as uint8, uint16 (PNG or TIFF), half or float
// (OpenEXR or TIFF), from the values the bytes give.
std::optional<Input> make_input(fuzz::Bytes& b)
{
    const int64_t w = 1 + b.pick(96), h = 1 + b.pick(96);
    const int channels = 1 + int(b.pick(4));
    const mip::PixelType types[] = {mip::PixelType::UInt8, mip::PixelType::UInt16, mip::PixelType::Half,
                                    mip::PixelType::Float};
    const mip::PixelType type = types[b.pick(4)];
    const bool integer = mip::info(type).is_integer;
    const bool tiff = b.flag();
    Input in;
    in.constant = b.flag();
    in.pixels = mip::Image(w, h, channels);
    float first[4];
    for (int c = 0; c < channels; ++c)
        first[c] = b.value();
    for (int64_t y = 0; y < h; ++y)
        for (int64_t x = 0; x < w; ++x)
            for (int c = 0; c < channels; ++c)
                in.pixels.at(x, y, c) = in.constant || b.left() == 0 ? first[c] : b.value();
    in.path = fuzz::scratch_dir() + "/in." + (tiff ? "tif" : integer ? "png" : "exr");
    mip::ImageWriteOptions o;
    o.data_type = type;
    o.colorspace = fuzz::colors().resolve(integer ? "srgb" : "linear");
    o.alpha_channel = channels == 2 || channels == 4 ? channels - 1 : -1;
    o.alpha_associated = !integer;
    o.threads = 1;
    if (!fuzz::clean(in.path, [&] { mip::write_image(in.path, in.pixels.view(), fuzz::colors(), o); }))
        return std::nullopt;
    return in;
}

std::string bytes_of(const std::string& path)
{
    std::ifstream f(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

// The input as the job reads it: non-finite anywhere (half turns 1e30 into Inf).
bool input_nonfinite(const std::string& path)
{
    mip::LoadOptions o;
    o.threads = 1;
    const mip::LoadedImage f = mip::read_image(path, o);
    for (size_t i = 0; i < f.pixels.size(); ++i)
        if (!std::isfinite(f.pixels.data()[i]))
            return true;
    return false;
}

// How far apart two texels of a constant image may be: a step of the stored type.
float tolerance(mip::PixelType t, float v)
{
    if (t == mip::PixelType::UInt8)
        return 0.02f;
    if (t == mip::PixelType::UInt16)
        return 2e-4f;
    if (t == mip::PixelType::Half)
        return std::abs(v) * 2e-3f + 1e-7f;
    return std::abs(v) * 1e-5f + 1e-30f;
}

void check_output(const mip::MakeTextureOptions& job, const mip::MakeTextureResult& result, const Input& in,
                  bool nonfinite)
{
    check(!(nonfinite && job.nan == mip::NanPolicy::Error), "non-finite input accepted under --nan error");
    const mip::TileCache cache(job.output, fuzz::colors(), uint64_t(64) << 20);
    // What the detections change: a constant image is one tile at most, an
    // opaque alpha is dropped, a grey colour is one channel.
    const auto detected = [&](const char* what) {
        return std::find(result.detected.begin(), result.detected.end(), what) != result.detected.end();
    };
    int64_t width = in.pixels.width(), height = in.pixels.height();
    if (detected("constant")) {
        check(job.constant_detect, "constant detected unasked");
        width = std::min<int64_t>(width, job.tile_width);
        height = std::min<int64_t>(height, job.tile_height);
    }
    const int channels = in.pixels.channels() - (detected("opaque") ? 1 : 0) - (detected("monochrome") ? 2 : 0);
    check(!detected("opaque") || job.opaque_detect, "opaque detected unasked");
    check(!detected("monochrome") || job.monochrome_detect, "monochrome detected unasked");
    const auto sizes = mip::level_sizes(width, height);
    check(cache.levels() == (job.mipmap && !detected("constant") ? int(sizes.size()) : 1), "wrong number of levels");
    check(cache.channels() == channels, "wrong channel count");
    const bool floats = !mip::info(result.data_type).is_integer;
    const bool constant = in.constant && !nonfinite && job.wrap_s != mip::WrapMode::Black &&
                          job.wrap_t != mip::WrapMode::Black && !job.normal_map && !job.alpha_coverage;
    const float* corner = cache.texel(0, 0, 0);
    std::vector<float> v0(corner, corner + cache.channels());
    for (int l = 0; l < cache.levels(); ++l) {
        check(cache.width(l) == sizes[size_t(l)].first && cache.height(l) == sizes[size_t(l)].second,
              "level " + std::to_string(l) + " has the wrong size");
        for (int64_t y = 0; y < cache.height(l); ++y)
            for (int64_t x = 0; x < cache.width(l); ++x) {
                const float* t = cache.texel(l, x, y);
                for (int c = 0; c < cache.channels(); ++c) {
                    if (floats)
                        check(std::isfinite(t[c]), "a non-finite value stored from finite or replaced input");
                    if (constant)
                        check(std::abs(t[c] - v0[size_t(c)]) <= tolerance(result.data_type, v0[size_t(c)]),
                              "a constant image is not constant at level " + std::to_string(l));
                }
            }
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    fuzz::Bytes b(data, size);
    mip::MakeTextureOptions job;
    job.filter = mip::filter_table[b.pick(uint32_t(mip::filter_table.size()))].kind;
    job.wrap_s = mip::wrap_table[b.pick(uint32_t(mip::wrap_table.size()))].mode;
    job.wrap_t = mip::wrap_table[b.pick(uint32_t(mip::wrap_table.size()))].mode;
    const int tiles[] = {16, 32, 64};
    job.tile_width = tiles[b.pick(3)];
    job.tile_height = tiles[b.pick(3)];
    const std::optional<mip::PixelType> out_types[] = {std::nullopt, mip::PixelType::UInt8, mip::PixelType::UInt16,
                                                       mip::PixelType::Half, mip::PixelType::Float};
    job.data_type = out_types[b.pick(5)];
    const char* spaces[] = {"", "linear", "srgb", "raw"};
    job.colorspace = spaces[b.pick(4)];
    job.nan = mip::NanPolicy(b.pick(3));
    job.mipmap = b.pick(8) != 0;
    job.normal_map = b.pick(8) == 0;
    if (b.pick(8) == 0)
        job.alpha_coverage = float(b.byte()) / 255.0f;
    job.constant_detect = b.flag();
    job.opaque_detect = b.flag();
    job.monochrome_detect = b.flag();
    const bool exr = b.flag();
    const std::optional<Input> in = make_input(b);
    if (!in)
        return 0;
    job.input = in->path;
    const std::string out = fuzz::scratch_dir() + "/out";
    const char* ext = exr ? ".exr" : ".tx";
    mip::MakeTextureResult result;
    job.output = out + "1" + ext;
    job.threads = 1;
    if (!fuzz::clean(job.input, [&] { result = mip::make_texture(job); }))
        return 0;
    const bool nonfinite = input_nonfinite(in->path);
    check_output(job, result, *in, nonfinite);
    const std::string one = bytes_of(job.output);
    for (const int64_t stream : {int64_t(-1), int64_t(0)}) {
        mip::MakeTextureOptions again = job;
        again.output = out + "3" + ext;
        again.threads = 3;
        check(fuzz::clean(again.input, [&] { mip::detail::make_texture(again, {stream}); }), "fails at 3 threads only");
        check(bytes_of(again.output) == one,
              std::string("other bytes at 3 threads") + (stream == 0 ? ", streamed" : ""));
    }
    return 0;
}
