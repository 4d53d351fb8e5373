// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "internal/exr_reader.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>

#include <exception>

namespace mip::detail {

bool read_exr_pixels(const std::string& path, int64_t width, int64_t height, const std::vector<std::string>& names,
                     bool half, unsigned char* dst, int threads)
{
    try {
        Imf::InputFile in(path.c_str(), threads > 1 ? threads : 0);
        const Imf::Header& header = in.header();
        const auto& window = header.dataWindow();
        if (window.min.x != 0 || window.min.y != 0 || int64_t(window.max.x) + 1 != width ||
            int64_t(window.max.y) + 1 != height)
            return false;
        const Imf::PixelType type = half ? Imf::HALF : Imf::FLOAT;
        size_t in_file = 0;
        for (auto it = header.channels().begin(); it != header.channels().end(); ++it)
            ++in_file;
        if (in_file != names.size())
            return false;
        const size_t sample = half ? 2 : 4;
        const size_t xstride = names.size() * sample, ystride = size_t(width) * xstride;
        Imf::FrameBuffer frame;
        for (size_t c = 0; c < names.size(); ++c) {
            const Imf::Channel* channel = header.channels().findChannel(names[c]);
            if (!channel || channel->type != type || channel->xSampling != 1 || channel->ySampling != 1)
                return false;
            frame.insert(names[c], Imf::Slice(type, reinterpret_cast<char*>(dst) + c * sample, xstride, ystride));
        }
        in.setFrameBuffer(frame);
        in.readPixels(0, int(height) - 1);
        return true;
    } catch (const std::exception&) {
        return false;
    }
}

}  // namespace mip::detail
