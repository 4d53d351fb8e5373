// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Python keyword arguments into libmip's typed options, by the same tables and
// with the same messages as the tools' command lines. A bad name or value is a
// mip::UsageError, raised in Python as mipkit.UsageError.

#include "mip/core/error.h"
#include "mip/core/names.h"
#include "mip/jobs/make_texture.h"
#include "mip/resample/resample.h"

#include <nanobind/nanobind.h>

#include <string>

namespace mipkit {

// make_texture's keywords (None: the default). `format` and `depfile` are not
// job options: they are taken out by the caller.
mip::MakeTextureOptions texture_options(const nanobind::dict& options);

// filter ("point" too), wrap, supersample and threads.
mip::ResampleOptions resample_options(const std::string& filter, const std::string& wrap, int supersample,
                                      int threads);

// Parses with a libmip table or throws "unknown WHAT 'NAME' (one of: NAMES)".
template <class Parse>
auto parse_named(Parse parse, const std::string& name, const std::string& names, const std::string& what)
{
    auto value = parse(name);
    if (!value)
        throw mip::UsageError("unknown " + what + " '" + name + "' (one of: " + names + ")" +
                              mip::did_you_mean(name, mip::split_names(names)));
    return *value;
}

// max_memory as a size ("8G") or a number of bytes; 0 (the default cap) for None or 0.
int64_t memory_cap_option(const nanobind::handle& value);

}  // namespace mipkit
