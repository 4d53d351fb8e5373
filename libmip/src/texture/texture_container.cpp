// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "texture/texture_container.h"

#include "mip/core/error.h"

namespace mip::detail {

// The one place a container is chosen by format.
std::unique_ptr<TextureContainer> open_container(FileFormat format, const std::string& path,
                                                 const std::string& shown_path, const ContainerOptions& options,
                                                 int64_t width, int64_t height)
{
    switch (format) {
    case FileFormat::Tiff: return open_tiff_container(path, shown_path, options, width, height);
    case FileFormat::OpenEXR: return open_exr_container(path, shown_path, options, width, height);
    case FileFormat::Dds: return open_dds_container(path, shown_path, options, width, height);
    case FileFormat::Ktx2: return open_ktx2_container(path, shown_path, options, width, height);
    }
    MIP_UNREACHABLE("FileFormat without a container");
}

}  // namespace mip::detail
