// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/core/error.h"

#include <cstdio>
#include <cstdlib>

namespace mip {

void assert_fail(const char* expr, const char* file, int line)
{
    std::fprintf(stderr, "libmip: internal error: %s (%s:%d)\n", expr, file, line);
    std::abort();
}

}  // namespace mip
