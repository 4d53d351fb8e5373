// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// read_stored: the public face of read_image, every row read.

#include "io/loaded_image.h"
#include "mip/io/image_io.h"

namespace mip {

StoredImage::StoredImage(std::shared_ptr<const LoadedImage> file) : m_file(std::move(file)) {}
int64_t StoredImage::width() const { return m_file->width; }
int64_t StoredImage::height() const { return m_file->height; }
int StoredImage::channels() const { return m_file->channels; }
PixelType StoredImage::type() const { return m_file->stored_type; }
int StoredImage::alpha_channel() const { return m_file->alpha_channel; }
bool StoredImage::alpha_associated() const { return m_file->alpha_associated; }
const std::string& StoredImage::colorspace_tag() const { return m_file->colorspace_tag; }

const void* StoredImage::values() const
{
    return m_file->stored_type == PixelType::Float ? static_cast<const void*>(m_file->pixels.data())
                                                   : static_cast<const void*>(m_file->stored.data());
}

StoredImage read_stored(const std::string& path, const ReadOptions& options)
{
    auto file = std::make_shared<LoadedImage>(read_image(path, LoadOptions(options)));
    finish_loading(*file, options.threads);
    return StoredImage(std::move(file));
}

}  // namespace mip
