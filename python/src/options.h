// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Python keyword arguments into libmip's typed options, by the same tables and
// with the same messages as the tools' command lines. A bad name or value is a
// mip::UsageError, raised in Python as mipkit.UsageError.

#include "mip/core/error.h"
#include "mip/core/names.h"
#include "mip/jobs/make_texture.h"
#include "mip/jobs/resize.h"

#include <nanobind/nanobind.h>

#include <string>

namespace mipkit {

// The jobs' options from keywords (None: the default), by their libmip
// option tables (mip/jobs/texture_options.h, resize_options.h), with the
// tables' checks and messages, named as keywords.
mip::MakeTextureOptions texture_options(const nanobind::dict& options);
mip::ResizeOptions resize_options(const nanobind::dict& options);

// The tables' rows with a keyword, for the package to build its signatures
// and docstrings from: one dict per row, in order ({"name", "flag", "kind",
// "negates", "help", "choices", "default"}, the default a fresh job holds,
// None when unset).
nanobind::list texture_option_rows();
nanobind::list resize_option_rows();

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

}  // namespace mipkit
