// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "arrays.h"

#include "options.h"

#include "mip/color/color.h"
#include "mip/core/error.h"
#include "mip/core/names.h"
#include "mip/core/pixel_type.h"
#include "mip/core/filter.h"
#include "mip/core/wrap.h"
#include "mip/io/image_io.h"
#include "mip/io/memory_cap.h"
#include "mip/jobs/resize.h"
#include "mip/texture/block_texture.h"
#include "mip/texture/pyramid.h"

#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <cstring>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace nb = nanobind;

namespace mipkit {

namespace {

using InArray = nb::ndarray<nb::ro, nb::c_contig, nb::device::cpu>;
using OutArray = nb::ndarray<nb::numpy, float>;

// The array hands libmip its own memory: no copy.
OutArray to_array(mip::Image&& image)
{
    auto* owned = new mip::Image(std::move(image));
    nb::capsule owner(owned, [](void* p) noexcept { delete static_cast<mip::Image*>(p); });
    const size_t shape[3] = {size_t(owned->height()), size_t(owned->width()), size_t(owned->channels())};
    return OutArray(owned->data(), 3, shape, owner);
}

mip::PixelType array_type(const InArray& a)
{
    const nb::dlpack::dtype t = a.dtype();
    if (t == nb::dtype<uint8_t>())
        return mip::PixelType::UInt8;
    if (t == nb::dtype<uint16_t>())
        return mip::PixelType::UInt16;
    if (t == nb::dtype<float>())
        return mip::PixelType::Float;
    if (t.code == uint8_t(nb::dlpack::dtype_code::Float) && t.bits == 16 && t.lanes == 1)
        return mip::PixelType::Half;
    throw mip::UsageError("an image array holds uint8, uint16, float16 or float32 values");
}

// (H, W) or (H, W, C); the 4th of 4 channels, or the 2nd of 2, is alpha:
// straight in integer arrays (as PNG stores it), premultiplied in float ones
// (as OpenEXR does).
mip::PixelsInMemory pixels_of(const InArray& a)
{
    if (a.ndim() != 2 && a.ndim() != 3)
        throw mip::UsageError("an image array is (height, width) or (height, width, channels), not " +
                              std::to_string(a.ndim()) + "-dimensional");
    mip::PixelsInMemory p;
    p.values = a.data();
    p.type = array_type(a);
    p.height = int64_t(a.shape(0));
    p.width = int64_t(a.shape(1));
    p.channels = a.ndim() == 3 ? int(a.shape(2)) : 1;
    p.alpha_channel = p.channels == 4 ? 3 : p.channels == 2 ? 1 : -1;
    p.alpha_associated = p.type == mip::PixelType::Half || p.type == mip::PixelType::Float;
    return p;
}

// A path, read as the tools read it.
bool is_path(const nb::handle& image) { return nb::isinstance<nb::str>(image); }

mip::LinearImage load_file(const nb::handle& image, const mip::ColorConfig& colors, const std::string& colorspace,
                           int threads, int64_t max_memory)
{
    const std::string path = nb::cast<std::string>(image);
    mip::ReadOptions read{threads, true};
    read.max_bytes = mip::memory_cap(max_memory);
    nb::gil_scoped_release release;
    return mip::load_linear(path, colors, colorspace, read);
}

// An array's values, checked against the memory cap as a file's would be.
InArray as_array(const nb::handle& image, int64_t max_memory)
{
    InArray array;
    if (!nb::try_cast(image, array))
        throw mip::UsageError("an image is a path or a NumPy array of uint8, uint16, float16 or float32");
    const mip::PixelsInMemory pixels = pixels_of(array);
    mip::check_memory_cap("the image", pixels.width, pixels.height, pixels.channels, mip::memory_cap(max_memory));
    return array;
}

// A path or an array, decoded to linear light.
mip::LinearImage load(const nb::handle& image, const mip::ColorConfig& colors, const std::string& colorspace,
                      int threads, int64_t max_memory)
{
    if (is_path(image))
        return load_file(image, colors, colorspace, threads, max_memory);
    const InArray array = as_array(image, max_memory);
    const mip::PixelsInMemory pixels = pixels_of(array);
    nb::gil_scoped_release release;
    return mip::decode_linear(pixels, colors, colorspace, threads);
}

// An array is read in place where its values need no decoding (float32 in
// linear light, alpha premultiplied or none).
OutArray resample(const nb::handle& image, int64_t width, int64_t height, double scale_x, double scale_y,
                  const nb::dict& keywords)
{
    const mip::ResizeOptions job = resize_options(keywords);
    const mip::ResampleOptions& options = job.resample;
    const std::string& colorspace = job.colorspace;
    const int threads = options.threads;
    const mip::SizeRequest size{width, height, scale_x, scale_y};
    const int64_t cap = job.max_memory;
    const mip::ColorConfig colors = mip::ColorConfig::load(job.colorconfig);
    mip::Image out;
    if (is_path(image)) {
        const mip::LinearImage linear = load_file(image, colors, colorspace, threads, cap);
        nb::gil_scoped_release release;
        out = mip::resample_image(linear, size, options, cap);
    } else {
        const InArray array = as_array(image, cap);
        const mip::PixelsInMemory pixels = pixels_of(array);
        nb::gil_scoped_release release;
        out = mip::resample_image(pixels, colors, colorspace, size, options, cap);
    }
    return to_array(std::move(out));
}

// keywords: mkmip's (texture_options) that shape the levels: filter, wraps,
// colour space and config, threads, max_memory.
std::vector<OutArray> pyramid(const nb::handle& image, const nb::dict& keywords)
{
    const mip::MakeTextureOptions job = texture_options(keywords);
    mip::PyramidOptions options;
    options.filter = job.filter;
    options.wrap_s = job.wrap_s;
    options.wrap_t = job.wrap_t;
    options.threads = job.threads;
    const mip::ColorConfig colors = mip::ColorConfig::load(job.colorconfig);
    mip::LinearImage linear = load(image, colors, job.colorspace, job.threads, job.max_memory);
    std::vector<mip::Image> levels;
    {
        nb::gil_scoped_release release;
        levels = mip::build_pyramid(std::move(linear.pixels), options);
    }
    std::vector<OutArray> arrays;
    for (mip::Image& level : levels)
        arrays.push_back(to_array(std::move(level)));
    return arrays;
}

// An array's own values (any type pixels_of takes) as a TIFF, for a job that
// reads a file: the stored values are the array's, bit for bit.
void write_array(const nb::handle& image, const std::string& path, std::optional<bool> alpha,
                 std::optional<bool> premultiplied)
{
    const InArray array = as_array(image, 0);
    mip::PixelsInMemory p = pixels_of(array);
    if (alpha)
        p.alpha_channel = *alpha ? p.channels - 1 : -1;
    if (alpha && *alpha && p.channels < 2)
        throw mip::UsageError("alpha: an image with one channel has no alpha");
    if (premultiplied)
        p.alpha_associated = *premultiplied;
    mip::ImageWriteOptions o;
    o.data_type = p.type;
    // Untagged: the job is told the colour space, as for a file without a tag.
    o.colorspace = {mip::TransferKind::Raw, "raw"};
    o.alpha_channel = p.alpha_channel;
    o.alpha_associated = p.alpha_associated;
    o.format = "tif";
    o.compression = "none";
    nb::gil_scoped_release release;
    mip::write_encoded_image(path, p.width, p.height, p.channels, p.values, o);
}

// Linear float32 values (premultiplied where there is alpha, as resample and
// pyramid return them) as a colour space's values of `data_type`: integers
// with straight alpha (as PNG stores them), floats premultiplied.
nb::ndarray<nb::numpy> encode(const nb::handle& image, const std::string& colorspace, const std::string& data_type,
                              const std::string& colorconfig, int threads)
{
    const InArray array = as_array(image, 0);
    const mip::PixelsInMemory p = pixels_of(array);
    if (p.type != mip::PixelType::Float)
        throw mip::UsageError("encode takes linear float values (float32 or float64), not " +
                              std::string(mip::to_string(p.type)));
    const mip::PixelType type = parse_named(mip::parse_pixel_type, data_type, mip::pixel_type_names(), "data type");
    const mip::ColorConfig colors = mip::ColorConfig::load(colorconfig);
    const mip::ColorSpace space = colors.resolve(colorspace);
    const size_t values = size_t(p.width) * size_t(p.height) * size_t(p.channels);
    auto* out = new std::vector<unsigned char>(values * mip::info(type).bytes);
    nb::capsule owner(out, [](void* q) noexcept { delete static_cast<std::vector<unsigned char>*>(q); });
    {
        nb::gil_scoped_release release;
        mip::Image linear = mip::Image::uninitialized(p.width, p.height, p.channels);
        std::memcpy(linear.data(), p.values, values * sizeof(float));
        if (mip::info(type).is_integer && space.kind != mip::TransferKind::Raw)
            mip::unpremultiply(linear.view(), p.alpha_channel, threads);
        colors.encode(linear.view(), p.alpha_channel, space, type, out->data(), threads);
    }
    const size_t shape[3] = {size_t(p.height), size_t(p.width), size_t(p.channels)};
    const nb::dlpack::dtype dtypes[] = {nb::dtype<uint8_t>(), nb::dtype<uint16_t>(),
                                        {uint8_t(nb::dlpack::dtype_code::Float), 16, 1}, nb::dtype<float>()};
    return nb::ndarray<nb::numpy>(out->data(), array.ndim(), shape, owner, nullptr, dtypes[size_t(type)]);
}

// The same values written to an image file (PNG, TIFF, OpenEXR, JPEG...).
void write_image(const nb::handle& image, const std::string& path, const std::string& colorspace,
                 const std::string& data_type, const std::string& colorconfig, int threads)
{
    const InArray array = as_array(image, 0);
    const mip::PixelsInMemory p = pixels_of(array);
    if (p.type != mip::PixelType::Float)
        throw mip::UsageError("write_image takes linear float values (float32 or float64), not " +
                              std::string(mip::to_string(p.type)));
    const mip::ColorConfig colors = mip::ColorConfig::load(colorconfig);
    mip::ImageWriteOptions o;
    o.colorspace = colors.resolve(colorspace);
    o.data_type = data_type.empty()
                      ? mip::storable_image_type(path, "", mip::PixelType::UInt8)
                      : parse_named(mip::parse_pixel_type, data_type, mip::pixel_type_names(), "data type");
    o.alpha_channel = p.alpha_channel;
    o.alpha_associated = o.colorspace.kind != mip::TransferKind::Raw;  // as resample returns them
    o.threads = threads;
    const mip::ConstImageView view{static_cast<const float*>(p.values), p.width, p.height, p.channels, p.channels,
                                   p.width * p.channels};
    nb::gil_scoped_release release;
    mip::write_image(path, view, colors, o);
}

// A DDS or KTX2 file read back: its format and metadata, each level's blocks
// as bytes and decoded by mipkit's decoder (uint8, height x width x the
// format's channels).
nb::dict read_blocks(const std::string& path)
{
    mip::BlockTexture t;
    {
        nb::gil_scoped_release release;
        t = mip::read_block_texture(path);
    }
    nb::dict out;
    out["container"] = std::string(mip::info(t.container).name);
    out["format"] = std::string(mip::to_string(t.format));
    out["srgb"] = t.srgb;
    out["premultiplied"] = t.premultiplied;
    nb::dict metadata;
    for (const auto& [key, value] : t.metadata)
        metadata[key.c_str()] = value;
    out["metadata"] = metadata;
    nb::list blocks, levels;
    const int channels = mip::info(t.format).channels;
    for (size_t l = 0; l < t.levels.size(); ++l) {
        const mip::StoredBlockLevel& level = t.levels[l];
        blocks.append(nb::bytes(reinterpret_cast<const char*>(level.blocks.data()), level.blocks.size()));
        auto* texels = new std::vector<uint8_t>(mip::decode_level(t, l));
        nb::capsule owner(texels, [](void* q) noexcept { delete static_cast<std::vector<uint8_t>*>(q); });
        const size_t shape[3] = {size_t(level.height), size_t(level.width), size_t(channels)};
        // uint8 codes, or float16 for bc6h (its values' bits).
        const nb::dlpack::dtype type = mip::info(t.format).value_bytes == 2
                                           ? nb::dlpack::dtype{uint8_t(nb::dlpack::dtype_code::Float), 16, 1}
                                           : nb::dtype<uint8_t>();
        levels.append(nb::ndarray<nb::numpy>(texels->data(), 3, shape, owner, nullptr, type));
    }
    out["blocks"] = blocks;
    out["levels"] = levels;
    return out;
}

}  // namespace

void bind_arrays(nb::module_& m)
{
    m.def("read_blocks", &read_blocks);
    m.def("resample", &resample);
    m.def("pyramid", &pyramid);
    m.def("write_array", &write_array, nb::arg("image"), nb::arg("path"), nb::arg("alpha").none(),
          nb::arg("premultiplied").none());
    m.def("encode", &encode);
    m.def("write_image", &write_image);
}

}  // namespace mipkit
