// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "options.h"

#include "mip/core/error.h"
#include "mip/core/filter.h"
#include "mip/core/nonfinite.h"
#include "mip/core/pixel_type.h"
#include "mip/core/wrap.h"
#include "mip/io/memory_cap.h"

#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>

#include <functional>
#include <map>

namespace nb = nanobind;

namespace mipkit {

namespace {

template <class T>
T cast(const nb::handle& value, const std::string& key, const char* expected)
{
    try {
        return nb::cast<T>(value);
    } catch (const nb::cast_error&) {
        throw mip::UsageError(key + ": expected " + expected + ", not " +
                              nb::cast<std::string>(nb::str(value.type().attr("__name__"))));
    }
}

std::string text(const nb::handle& v, const std::string& key) { return cast<std::string>(v, key, "a string"); }
bool flag(const nb::handle& v, const std::string& key) { return cast<bool>(v, key, "True or False"); }

mip::WrapMode wrap(const nb::handle& v, const std::string& key)
{
    return parse_named(mip::parse_wrap, text(v, key), mip::wrap_names(), "wrap mode");
}

using Setter = std::function<void(mip::MakeTextureOptions&, const nb::handle&, const std::string&)>;

// One entry per keyword, as mkmip has its options.
const std::map<std::string, Setter>& setters()
{
    using O = mip::MakeTextureOptions;
    using H = const nb::handle&;
    using K = const std::string&;
    static const std::map<std::string, Setter> table{
        {"filter", [](O& o, H v, K k) { o.filter = parse_named(mip::parse_filter, text(v, k), mip::filter_names(), "filter"); }},
        {"wrap", [](O& o, H v, K k) { o.wrap_s = o.wrap_t = wrap(v, k); }},
        {"swrap", [](O& o, H v, K k) { o.wrap_s = wrap(v, k); }},
        {"twrap", [](O& o, H v, K k) { o.wrap_t = wrap(v, k); }},
        {"tile", [](O& o, H v, K k) {
             const auto t = cast<std::pair<int, int>>(v, k, "(width, height)");
             if (t.first <= 0 || t.second <= 0)
                 throw mip::UsageError("tile: width and height must be positive");
             o.tile_width = t.first;
             o.tile_height = t.second;
         }},
        {"data_type", [](O& o, H v, K k) {
             o.data_type = parse_named(mip::parse_pixel_type, text(v, k), mip::pixel_type_names(), "data type");
         }},
        {"compression", [](O& o, H v, K k) { o.compression = text(v, k); }},
        {"colorspace", [](O& o, H v, K k) { o.colorspace = text(v, k); }},
        {"colorconfig", [](O& o, H v, K k) { o.colorconfig = text(v, k); }},
        {"mipmap", [](O& o, H v, K k) { o.mipmap = flag(v, k); }},
        {"nan", [](O& o, H v, K k) {
             o.nan = parse_named(mip::parse_nan_policy, text(v, k), mip::nan_policy_names(), "NaN policy");
         }},
        {"alpha_coverage", [](O& o, H v, K k) {
             const float t = cast<float>(v, k, "a number");
             if (!(t > 0 && t <= 1))
                 throw mip::UsageError("alpha_coverage: a threshold in (0, 1]");
             o.alpha_coverage = t;
         }},
        {"normal_map", [](O& o, H v, K k) { o.normal_map = flag(v, k); }},
        {"constant_detect", [](O& o, H v, K k) { o.constant_detect = flag(v, k); }},
        {"opaque_detect", [](O& o, H v, K k) { o.opaque_detect = flag(v, k); }},
        {"monochrome_detect", [](O& o, H v, K k) { o.monochrome_detect = flag(v, k); }},
        {"update", [](O& o, H v, K k) { o.update = flag(v, k); }},
        {"threads", [](O& o, H v, K k) {
             o.threads = cast<int>(v, k, "a whole number");
             if (o.threads < 0)
                 throw mip::UsageError("threads: 0 (all cores) or more");
         }},
        {"max_memory", [](O& o, H v, K) { o.max_memory = memory_cap_option(v); }},
    };
    return table;
}

}  // namespace

mip::MakeTextureOptions texture_options(const nb::dict& options)
{
    mip::MakeTextureOptions job;
    for (auto [key, value] : options) {
        const std::string name = nb::cast<std::string>(key);
        const auto setter = setters().find(name);
        if (setter == setters().end())
            throw mip::UsageError("unknown option '" + name + "'");
        if (!value.is_none())
            setter->second(job, value, name);
    }
    return job;
}

mip::ResampleOptions resample_options(const std::string& filter, const std::string& wrap_name, int supersample,
                                      int threads)
{
    mip::ResampleOptions r;
    r.wrap_x = r.wrap_y = parse_named(mip::parse_wrap, wrap_name, mip::wrap_names(), "wrap mode");
    if (threads < 0)
        throw mip::UsageError("threads: 0 (all cores) or more");
    r.threads = threads;
    if (supersample < 0)
        throw mip::UsageError("supersample: a positive number of samples per axis");
    if (!mip::set_resample_method(r, filter, supersample))
        throw mip::UsageError("unknown filter '" + filter + "' (one of: " + mip::resample_method_names() + ")" +
                              mip::did_you_mean(filter, mip::split_names(mip::resample_method_names())));
    return r;
}

int64_t memory_cap_option(const nb::handle& value)
{
    if (value.is_none())
        return 0;  // the default cap
    if (nb::isinstance<nb::str>(value)) {
        const std::string size = nb::cast<std::string>(value);
        const auto bytes = mip::parse_byte_size(size);
        if (!bytes)
            throw mip::UsageError("max_memory: not a size: '" + size + "' (such as 8G or 512M)");
        return *bytes;
    }
    const int64_t bytes = cast<int64_t>(value, "max_memory", "a size such as \"8G\" or a number of bytes");
    if (bytes < 0)
        throw mip::UsageError("max_memory: a positive number of bytes (0: the default cap)");
    return bytes;
}

}  // namespace mipkit
