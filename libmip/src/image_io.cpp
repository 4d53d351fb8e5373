// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/image_io.h"

#include "mip/error.h"
#include "mip/parallel.h"

#include <OpenImageIO/imageio.h>

#include <cstdio>
#include <fcntl.h>
#include <algorithm>
#include <filesystem>
#include <unistd.h>
#include <fstream>
#include <system_error>

namespace mip {

namespace {

std::string first_line(std::string text)
{
    const size_t nl = text.find('\n');
    if (nl != std::string::npos)
        text.resize(nl);
    return text.empty() ? "unknown error" : text;
}

PixelType nearest_pixel_type(OIIO::TypeDesc t)
{
    // OIIO's BASETYPE has many members mipkit does not store; wider integers and
    // doubles become float.
    if (t.basetype == OIIO::TypeDesc::UINT8 || t.basetype == OIIO::TypeDesc::INT8)
        return PixelType::UInt8;
    if (t.basetype == OIIO::TypeDesc::UINT16 || t.basetype == OIIO::TypeDesc::INT16)
        return PixelType::UInt16;
    if (t.basetype == OIIO::TypeDesc::HALF)
        return PixelType::Half;
    return PixelType::Float;
}

// Reasons OIIO would report vaguely, said plainly.
void check_readable(const std::string& path)
{
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (ec || !fs::exists(st))
        throw Error(path + ": no such file");
    if (fs::is_directory(st))
        throw Error(path + ": is a directory, not an image");
    std::ifstream probe(path, std::ios::binary);
    if (!probe)
        throw Error(path + ": cannot open for reading (permission denied?)");
    if (fs::file_size(path, ec) == 0 && !ec)
        throw Error(path + ": file is empty");
}

// Points stderr at /dev/null for its lifetime.
class SilencedStderr {
public:
    explicit SilencedStderr(bool active)
    {
        if (!active)
            return;
        std::fflush(stderr);
        m_saved = dup(STDERR_FILENO);
        const int null = open("/dev/null", O_WRONLY);
        if (m_saved < 0 || null < 0 || dup2(null, STDERR_FILENO) < 0) {
            if (null >= 0)
                close(null);
            if (m_saved >= 0)
                close(m_saved);
            m_saved = -1;
            return;
        }
        close(null);
    }
    ~SilencedStderr()
    {
        if (m_saved < 0)
            return;
        std::fflush(stderr);
        dup2(m_saved, STDERR_FILENO);
        close(m_saved);
    }
    SilencedStderr(const SilencedStderr&) = delete;
    SilencedStderr& operator=(const SilencedStderr&) = delete;

private:
    int m_saved = -1;
};

}  // namespace

LoadedImage read_image(const std::string& path, const ReadOptions& options)
{
    const int threads = options.threads;
    check_readable(path);
    const SilencedStderr quiet(options.silence_codec_messages);
    OIIO::ImageSpec hints;
    // Keep straight alpha straight: the PNG and TGA readers would otherwise
    // premultiply in encoded values; mkmip premultiplies in linear light.
    hints.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(path, &hints);
    if (!in)
        throw Error(path + ": cannot read as an image: " + first_line(OIIO::geterror()));
    in->threads(resolve_threads(threads));
    const OIIO::ImageSpec spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
        throw Error(path + ": image has no pixels");
    if (spec.depth > 1)
        throw Error(path + ": volume images are not supported");

    LoadedImage out;
    try {
        out.pixels = Image(spec.width, spec.height, spec.nchannels);
    } catch (const Error& e) {
        throw Error(path + ": " + e.what());
    }
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, out.pixels.data()) ||
        in->has_error()) {
        std::string why = in->geterror();
        throw Error(path + ": cannot read pixels (truncated or corrupt?): " + first_line(why));
    }
    in->close();

    out.stored_type = nearest_pixel_type(spec.format);
    out.colorspace_tag = spec.get_string_attribute("oiio:ColorSpace");
    out.alpha_channel = spec.alpha_channel;
    out.alpha_associated = spec.alpha_channel >= 0 &&
                           spec.get_int_attribute("oiio:UnassociatedAlpha", 0) == 0;
    out.channel_names = spec.channelnames;
    out.format_name = in->format_name();
    return out;
}

TextureHeader read_texture_header(const std::string& path)
{
    check_readable(path);
    auto in = OIIO::ImageInput::open(path);
    if (!in)
        throw Error(path + ": not an image or texture OIIO can read: " + first_line(OIIO::geterror()));
    TextureHeader h;
    h.format_name = in->format_name();
    for (int level = 0; in->seek_subimage(0, level); ++level) {
        const OIIO::ImageSpec& s = in->spec();
        if (s.width <= 0 || s.height <= 0)
            throw Error(path + ": level " + std::to_string(level) + " has no pixels");
        if (level == 0) {
            h.channels = s.nchannels;
            h.pixel_bytes = uint64_t(s.pixel_bytes(true));
            h.data_type = s.format.c_str();
            h.tile_width = uint64_t(std::max(0, s.tile_width));
            h.tile_height = uint64_t(std::max(0, s.tile_height));
        }
        h.level_sizes.emplace_back(uint64_t(s.width), uint64_t(s.height));
    }
    if (h.level_sizes.empty())
        throw Error(path + ": has no image");
    std::error_code ec;
    h.file_bytes = std::filesystem::file_size(path, ec);
    return h;
}

}  // namespace mip
