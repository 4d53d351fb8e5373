// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// The OpenImageIO type of each stored pixel type.

#include "mip/error.h"
#include "mip/pixel_type.h"

#include <OpenImageIO/typedesc.h>

namespace mip::detail {

inline OIIO::TypeDesc oiio_type(PixelType t)
{
    switch (t) {
    case PixelType::UInt8: return OIIO::TypeDesc::UINT8;
    case PixelType::UInt16: return OIIO::TypeDesc::UINT16;
    case PixelType::Half: return OIIO::TypeDesc::HALF;
    case PixelType::Float: return OIIO::TypeDesc::FLOAT;
    }
    MIP_UNREACHABLE("unhandled PixelType");
}

}  // namespace mip::detail
