// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "arrays.h"

#include "options.h"

#include "mip/color/color.h"
#include "mip/core/error.h"
#include "mip/core/filter.h"
#include "mip/core/wrap.h"
#include "mip/io/image_io.h"
#include "mip/io/memory_cap.h"
#include "mip/jobs/resize.h"
#include "mip/texture/pyramid.h"

#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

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
                  const std::string& filter, const std::string& wrap, int supersample, const std::string& colorspace,
                  const std::string& colorconfig, int threads, const nb::handle& max_memory)
{
    const mip::ResampleOptions options = resample_options(filter, wrap, supersample, threads);
    const mip::SizeRequest size{width, height, scale_x, scale_y};
    const int64_t cap = memory_cap_option(max_memory);
    const mip::ColorConfig colors = mip::ColorConfig::load(colorconfig);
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

std::vector<OutArray> pyramid(const nb::handle& image, const std::string& filter, const std::string& swrap,
                              const std::string& twrap, const std::string& colorspace, const std::string& colorconfig,
                              int threads, const nb::handle& max_memory)
{
    mip::PyramidOptions options;
    options.filter = parse_named(mip::parse_filter, filter, mip::filter_names(), "filter");
    options.wrap_s = parse_named(mip::parse_wrap, swrap, mip::wrap_names(), "wrap mode");
    options.wrap_t = parse_named(mip::parse_wrap, twrap, mip::wrap_names(), "wrap mode");
    if (threads < 0)
        throw mip::UsageError("threads: 0 (all cores) or more");
    options.threads = threads;
    const mip::ColorConfig colors = mip::ColorConfig::load(colorconfig);
    mip::LinearImage linear = load(image, colors, colorspace, threads, memory_cap_option(max_memory));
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

}  // namespace

void bind_arrays(nb::module_& m)
{
    m.def("resample", &resample);
    m.def("pyramid", &pyramid);
}

}  // namespace mipkit
