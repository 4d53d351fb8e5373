// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// resample's options (mip/jobs/option_table.h), each declared once: the
// resample tool's command line and --help, mipkit.resample's keywords,
// signature and docstring, and resize_file's checks are built from this table.
// The output size is not a row: the tool takes it as --size WxH, --scale F[xG],
// --width or --height, Python as size=(W, H) or scale=F (SizeRequest either way).
// Rows without a Python keyword (data type, format, compression of the output
// file) are the tool's alone: mipkit.resample returns an array.

#include "mip/jobs/option_table.h"
#include "mip/jobs/resize.h"

#include <string_view>
#include <vector>

namespace mip {

using ResizeOption = OptionRow<ResizeOptions>;

const std::vector<ResizeOption>& resize_option_table();

// The row of a Python keyword (or of a tool-only flag without its dashes), or null.
const ResizeOption* find_resize_option(std::string_view name);

}  // namespace mip
