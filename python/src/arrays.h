// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// resample and pyramid: images in (a path, or a NumPy array read where it is)
// and float32 arrays out, each owning the libmip image it shows.

#include <nanobind/nanobind.h>

namespace mipkit {

void bind_arrays(nanobind::module_& m);

}  // namespace mipkit
