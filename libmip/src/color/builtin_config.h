// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

namespace mip::detail {

// The text of data/ocio/config.ocio, compiled in.
const char* builtin_ocio_config();

}  // namespace mip::detail
