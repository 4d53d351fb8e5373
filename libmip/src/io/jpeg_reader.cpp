// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "io/jpeg_reader.h"

#include "io/channel_names.h"
#include "mip/io/memory_cap.h"

#include <turbojpeg.h>

#include <fstream>
#include <iterator>
#include <memory>
#include <vector>

namespace mip::detail {

namespace {

struct Handle {
    tjhandle h = tjInitDecompress();
    ~Handle()
    {
        if (h)
            tjDestroy(h);
    }
};

std::vector<unsigned char> file_bytes(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    return std::vector<unsigned char>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

std::optional<LoadedImage> read_jpeg(const std::string& path, const ReadOptions& options)
{
    std::vector<unsigned char> bytes = file_bytes(path);
    const Handle handle;
    if (!handle.h || bytes.size() < 4)
        return std::nullopt;
    int w = 0, h = 0, subsampling = 0, space = 0;
    if (tjDecompressHeader3(handle.h, bytes.data(), static_cast<unsigned long>(bytes.size()), &w, &h, &subsampling,
                            &space) != 0)
        return std::nullopt;  // OpenImageIO says what is wrong with it
    if (w <= 0 || h <= 0 || space == TJCS_CMYK || space == TJCS_YCCK)
        return std::nullopt;
    const bool grey = space == TJCS_GRAY;
    const int channels = grey ? 1 : 3;
    check_memory_cap(path, w, h, channels, options.max_bytes);
    LoadedImage out;
    out.stored_type = PixelType::UInt8;
    out.width = w;
    out.height = h;
    out.channels = channels;
    out.colorspace_tag = "sRGB";
    out.format_name = "jpeg";
    out.channel_names = default_channel_names(channels, -1);
    out.stored.resize(size_t(w) * size_t(h) * size_t(channels));
    // TJFLAG_STOPONWARNING: a file libjpeg would decode with a warning (grey
    // where it was cut short) is OpenImageIO's to judge.
    if (tjDecompress2(handle.h, bytes.data(), static_cast<unsigned long>(bytes.size()), out.stored.data(), w,
                      w * channels, h, grey ? TJPF_GRAY : TJPF_RGB, TJFLAG_STOPONWARNING) != 0)
        return std::nullopt;
    return out;
}

}  // namespace mip::detail
