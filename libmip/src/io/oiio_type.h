// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// The OpenImageIO type of each stored pixel type.

#include "mip/core/error.h"
#include "mip/core/pixel_type.h"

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

// The stored type mipkit reads an OIIO type as: wider integers and doubles
// become float.
inline PixelType nearest_pixel_type(OIIO::TypeDesc t)
{
    if (t.basetype == OIIO::TypeDesc::UINT8 || t.basetype == OIIO::TypeDesc::INT8)
        return PixelType::UInt8;
    if (t.basetype == OIIO::TypeDesc::UINT16 || t.basetype == OIIO::TypeDesc::INT16)
        return PixelType::UInt16;
    if (t.basetype == OIIO::TypeDesc::HALF)
        return PixelType::Half;
    return PixelType::Float;
}

}  // namespace mip::detail
