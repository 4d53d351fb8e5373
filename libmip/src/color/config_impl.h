// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// What a ColorConfig holds (color_config.cpp loads it, color_transfer.cpp
// converts with it): the OCIO config, where it came from, its scene-linear
// space, and processors between spaces.

#include "mip/color/color.h"
#include "mip/core/error.h"

#include <OpenColorIO/OpenColorIO.h>

#include <string>

namespace mip {

namespace OCIO = OCIO_NAMESPACE;

struct ColorConfig::Impl {
    OCIO::ConstConfigRcPtr config;
    std::string source;
    std::string scene_linear;  // name of the scene_linear role's colour space

    OCIO::ConstCPUProcessorRcPtr processor(const std::string& from, const std::string& to) const
    {
        try {
            return config->getProcessor(from.c_str(), to.c_str())->getDefaultCPUProcessor();
        } catch (const OCIO::Exception& e) {
            throw Error((source.empty() ? std::string("built-in OCIO config") : source) +
                        ": cannot convert " + from + " to " + to + ": " + e.what());
        }
    }
};

}  // namespace mip
