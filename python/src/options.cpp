// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "options.h"

#include "mip/core/error.h"
#include "mip/core/filter.h"
#include "mip/core/nonfinite.h"
#include "mip/core/pixel_type.h"
#include "mip/core/wrap.h"
#include "mip/io/memory_cap.h"
#include "mip/jobs/texture_options.h"

#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>

#include <vector>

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

// The Python value as the row's kind takes it.
mip::OptionValue option_value(const mip::TextureOption& row, const nb::handle& v, const std::string& key)
{
    switch (row.kind) {
    case mip::OptionKind::Flag:
        return cast<bool>(v, key, "True or False");
    case mip::OptionKind::Choice:
    case mip::OptionKind::Text:
        return cast<std::string>(v, key, "a string");
    case mip::OptionKind::Number:
        return cast<double>(v, key, "a number");
    case mip::OptionKind::Count:
        return cast<int64_t>(v, key, "a whole number");
    case mip::OptionKind::Pair:
        return cast<std::pair<int64_t, int64_t>>(v, key, "(width, height)");
    case mip::OptionKind::ByteSize:
        if (nb::isinstance<nb::str>(v))
            return nb::cast<std::string>(v);
        return cast<int64_t>(v, key, "a size such as \"8G\" or a number of bytes");
    }
    throw mip::UsageError(key + ": unknown kind of option");
}

}  // namespace

mip::MakeTextureOptions texture_options(const nb::dict& options)
{
    // Every keyword is checked before any is applied; they apply in the
    // table's order, as mkmip's flags do (wrap before swrap and twrap).
    for (auto [key, value] : options) {
        const std::string name = nb::cast<std::string>(key);
        if (!mip::find_texture_option(name)) {
            std::vector<std::string> names;
            for (const mip::TextureOption& row : mip::texture_option_table())
                names.emplace_back(row.python);
            throw mip::UsageError("unknown option '" + name + "'" + mip::did_you_mean(name, names));
        }
    }
    mip::MakeTextureOptions job;
    for (const mip::TextureOption& row : mip::texture_option_table()) {
        const std::string key(row.python);
        if (!options.contains(key.c_str()))
            continue;
        const nb::handle value = options[key.c_str()];
        if (!value.is_none())
            mip::set_option(job, row, option_value(row, value, key), mip::OptionSpelling::Python);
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
