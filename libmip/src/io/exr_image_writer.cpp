// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "io/exr_image_writer.h"

#include "io/channel_names.h"
#include "io/exr_threads.h"

#include "mip/core/error.h"
#include "mip/core/parallel.h"

#include <algorithm>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfCompression.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>

#include <array>
#include <exception>

namespace mip::detail {

namespace {

constexpr std::array<std::pair<std::string_view, Imf::Compression>, 10> compressions{{
    {"none", Imf::NO_COMPRESSION},
    {"rle", Imf::RLE_COMPRESSION},
    {"zips", Imf::ZIPS_COMPRESSION},
    {"zip", Imf::ZIP_COMPRESSION},
    {"piz", Imf::PIZ_COMPRESSION},
    {"pxr24", Imf::PXR24_COMPRESSION},
    {"b44", Imf::B44_COMPRESSION},
    {"b44a", Imf::B44A_COMPRESSION},
    {"dwaa", Imf::DWAA_COMPRESSION},
    {"dwab", Imf::DWAB_COMPRESSION},
}};

const Imf::Compression* find_compression(const std::string& name)
{
    for (const auto& [n, c] : compressions)
        if (n == name)
            return &c;
    return nullptr;
}

}  // namespace

std::optional<std::string> write_exr_image(const std::string& path, const PlainImageSpec& spec,
                                           const unsigned char* pixels, int threads)
{
    const Imf::Compression* compression = find_compression(spec.compression.empty() ? "zip" : spec.compression);
    if (!compression || (spec.data_type != PixelType::Half && spec.data_type != PixelType::Float))
        return std::nullopt;
    const std::vector<std::string> names = spec.channel_names.size() == size_t(spec.channels)
                                               ? spec.channel_names
                                               : default_channel_names(spec.channels, spec.alpha_channel);
    try {
        const Imf::PixelType type = spec.data_type == PixelType::Float ? Imf::FLOAT : Imf::HALF;
        Imf::Header header(int(spec.width), int(spec.height));
        header.compression() = *compression;
        for (const std::string& n : names)
            header.channels().insert(n, Imf::Channel(type));
        if (!spec.colorspace_tag.empty() && spec.colorspace_tag != "Linear")
            header.insert("oiio:ColorSpace", Imf::StringAttribute(spec.colorspace_tag));
        const size_t sample = info(spec.data_type).bytes;
        const size_t xstride = sample * size_t(spec.channels), ystride = xstride * size_t(spec.width);
        Imf::FrameBuffer frame;
        for (size_t c = 0; c < names.size(); ++c)
            frame.insert(names[c], Imf::Slice(type, const_cast<char*>(reinterpret_cast<const char*>(pixels)) + c * sample,
                                              xstride, ystride));
        const int n = resolve_threads(threads);
        use_exr_threads(n);
        Imf::OutputFile file(path.c_str(), header, n > 1 ? n : 0);
        file.setFrameBuffer(frame);
        // A band at a time as the rows arrive, whole line buffers of every
        // compression (1, 16 or 32 scanlines): the same file as one call.
        constexpr int64_t band = 64;
        for (int64_t y = 0; y < spec.height; y += band) {
            const int64_t rows = std::min(band, spec.height - y);
            if (!spec.ready(y + rows))
                return std::string("the rows to write never came");
            file.writePixels(int(rows));
        }
    } catch (const std::exception& e) {
        return std::string(e.what());
    }
    return std::string();
}

}  // namespace mip::detail
