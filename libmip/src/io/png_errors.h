// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// libpng's error and warning handlers for mipkit's PNG reader and writer:
// errors longjmp back to the setjmp of the call that failed, keeping libpng's
// message in the char[png_error_size] given as the error pointer; warnings are
// dropped (nothing is printed).

#include <png.h>

#include <cstddef>
#include <cstdio>

namespace mip::detail {

inline constexpr size_t png_error_size = 160;

inline void png_jump_on_error(png_structp png, png_const_charp message)
{
    if (auto* text = static_cast<char*>(png_get_error_ptr(png)); text && message)
        std::snprintf(text, png_error_size, "%s", message);
    png_longjmp(png, 1);
}

inline void png_ignore_warning(png_structp, png_const_charp) {}

}  // namespace mip::detail
