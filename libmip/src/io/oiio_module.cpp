// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// The OpenImageIO backend (internal/oiio_backend.h), built only into the module
// mip_oiio.so: the one place libmip's tools call OpenImageIO's image readers
// and writers.
#include "io/description_hint.h"
#include "io/error_text.h"
#include "io/oiio_backend.h"
#include "io/oiio_type.h"
#include "mip/io/memory_cap.h"
#include "mip/core/error.h"
#include "mip/core/parallel.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <string_view>

namespace mip::detail {

namespace {

// The spec's alpha channel, trusted only when it is one of the channels
// (OpenImageIO 2.4's GIF reader says 4 of 4 channels), else the channel named
// A, else none.
int alpha_of(const OIIO::ImageSpec& spec)
{
    if (spec.alpha_channel >= 0 && spec.alpha_channel < spec.nchannels)
        return spec.alpha_channel;
    for (int c = 0; c < spec.nchannels; ++c)
        if (spec.channel_name(c) == "A")
            return c;
    return -1;
}

// OpenImageIO's GIF reader allocates the whole logical screen (up to 65535^2
// RGBA) when it opens the file, before mipkit can check the header it
// reports: a 1 KB file had it allocate 2 GB (a fuzz finding). The screen's
// size, bytes 6 to 9, is checked against the memory cap first.
void check_gif_screen(const std::string& path, int64_t max_bytes)
{
    unsigned char b[10] = {};
    std::ifstream in(path, std::ios::binary);
    in.read(reinterpret_cast<char*>(b), sizeof b);
    if (in.gcount() == 10 && std::memcmp(b, "GIF", 3) == 0)  // all giflib checks
        check_memory_cap(path, b[6] | b[7] << 8, b[8] | b[9] << 8, 4, memory_cap(max_bytes));
}

class Backend final : public OiioBackend {
public:
    LoadedImage read_image(const std::string& path, const ReadOptions& options) const override;
    TextureHeader read_texture_header(const std::string& path) const override;
    std::string read_recorded(const std::string& path, const std::string& key) const override;
    std::string write_image(const std::string& path, const PlainImageSpec& spec,
                            const unsigned char* pixels) const override;
};

LoadedImage Backend::read_image(const std::string& path, const ReadOptions& options) const
{
    OIIO::ImageSpec hints;
    // Keep straight alpha straight: the PNG and TGA readers would otherwise
    // premultiply in encoded values; mkmip premultiplies in linear light.
    hints.attribute("oiio:UnassociatedAlpha", 1);
    // Opening (reading the header) is serialised: OIIO 2.4's decode_icc_profile,
    // which its PNG reader calls, double-frees when two threads open files with
    // ICC profiles at once (found by AddressSanitizer in batch mode). Pixel
    // reading, the expensive part, still runs concurrently.
    check_gif_screen(path, options.max_bytes);
    std::unique_ptr<OIIO::ImageInput> in;
    {
        static std::mutex open_mutex;
        std::lock_guard lock(open_mutex);
        in = OIIO::ImageInput::open(path, &hints);
    }
    if (!in) {
        const std::string why = first_line(OIIO::geterror());
        if (why.find("could not find a format reader") != std::string::npos)
            throw Error(path + ": not an image in a format mipkit or OpenImageIO reads");
        throw Error(path + ": cannot read as an image: " + why);
    }
    in->threads(resolve_threads(options.threads));
    const OIIO::ImageSpec spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
        throw Error(path + ": image has no pixels");
    check_memory_cap(path, spec.width, spec.height, spec.nchannels, options.max_bytes);
    if (spec.depth > 1)
        throw Error(path + ": volume images are not supported");

    LoadedImage out;
    out.stored_type = nearest_pixel_type(spec.format);
    const bool keep = out.stored_type != PixelType::Float;
    bool ok = false;
    try {
        if (keep) {
            // The file's own type: OIIO converts between integer widths through float.
            out.stored.resize(size_t(spec.width) * size_t(spec.height) * size_t(spec.nchannels) *
                              info(out.stored_type).bytes);
            ok = in->read_image(0, 0, 0, spec.nchannels, oiio_type(out.stored_type), out.stored.data());
        } else {
            out.pixels = Image(spec.width, spec.height, spec.nchannels);
            ok = in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, out.pixels.data());
        }
    } catch (const std::bad_alloc&) {
        throw Error(path + ": out of memory for " + std::to_string(spec.width) + "x" + std::to_string(spec.height));
    }
    if (!ok || in->has_error()) {
        std::string why = in->geterror();
        throw Error(path + ": cannot read pixels (truncated or corrupt?): " + first_line(why));
    }
    in->close();
    out.width = spec.width;
    out.height = spec.height;
    out.channels = spec.nchannels;
    out.colorspace_tag = spec.get_string_attribute("oiio:ColorSpace");
    out.alpha_channel = alpha_of(spec);
    out.alpha_associated = out.alpha_channel >= 0 && spec.get_int_attribute("oiio:UnassociatedAlpha", 0) == 0;
    out.channel_names = spec.channelnames;
    out.format_name = in->format_name();
    return out;
}

TextureHeader Backend::read_texture_header(const std::string& path) const
{
    check_gif_screen(path, 0);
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

std::string Backend::read_recorded(const std::string& path, const std::string& key) const
{
    auto in = OIIO::ImageInput::open(path);
    if (!in)
        return "";
    const OIIO::ImageSpec& spec = in->spec();
    std::string value = spec.get_string_attribute(key);
    if (!value.empty())
        return value;
    return description_hint(spec.get_string_attribute("ImageDescription"), key);
}

std::string Backend::write_image(const std::string& path, const PlainImageSpec& s, const unsigned char* pixels) const
{
    auto out = OIIO::ImageOutput::create("x" + s.extension);
    if (!out)
        return "OpenImageIO cannot write " + s.extension.substr(1);
    OIIO::ImageSpec spec(int(s.width), int(s.height), s.channels, oiio_type(s.data_type));
    if (s.channel_names.size() == size_t(s.channels))
        spec.channelnames = s.channel_names;
    spec.alpha_channel = s.alpha_channel;
    spec.attribute("oiio:ColorSpace", s.colorspace_tag);
    spec.attribute("DateTime", "");  // no wall-clock time: same input, same bytes
    if (!s.compression.empty())
        spec.attribute("compression", s.compression);
    if (s.alpha_channel >= 0)
        spec.attribute("oiio:UnassociatedAlpha", s.alpha_associated ? 0 : 1);
    if (!out->open(path, spec) || !out->write_image(spec.format, pixels) || !out->close())
        return first_line(out->geterror());
    return "";
}

}  // namespace

}  // namespace mip::detail

extern "C" __attribute__((visibility("default"))) const mip::detail::OiioBackend* mip_oiio_backend_v1()
{
    static const mip::detail::Backend backend;
    return &backend;
}
