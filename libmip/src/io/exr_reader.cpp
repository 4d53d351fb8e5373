// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "io/exr_reader.h"

#include "io/error_text.h"
#include "io/exr_header_check.h"
#include "io/exr_threads.h"
#include "mip/io/memory_cap.h"

#include "mip/core/error.h"
#include "mip/core/parallel.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfTestFile.h>

#include <algorithm>
#include <exception>
#include <vector>

namespace mip::detail {

namespace {

// The channel sets taken, in OIIO's order.
const std::vector<std::vector<std::string>> plain_channel_sets{
    {"R", "G", "B", "A"}, {"R", "G", "B"}, {"Y", "A"}, {"Y"}};

}  // namespace

std::optional<LoadedImage> read_exr(const std::string& path, const ReadOptions& options)
{
    check_exr_headers(path);
    try {
        bool tiled = false, deep = false, multipart = false;
        if (!Imf::isOpenExrFile(path.c_str(), tiled, deep, multipart) || deep || multipart)
            return std::nullopt;
        const int threads = resolve_threads(options.threads);
        use_exr_threads(threads);
        Imf::InputFile in(path.c_str(), threads > 1 ? threads : 0);
        const Imf::Header& header = in.header();
        const auto& window = header.dataWindow();
        if (window.min.x != 0 || window.min.y != 0 || window.max.x < 0 || window.max.y < 0)
            return std::nullopt;
        std::vector<std::string> in_file;
        Imf::PixelType type = Imf::HALF;
        for (auto it = header.channels().begin(); it != header.channels().end(); ++it) {
            const Imf::Channel& c = it.channel();
            if (in_file.empty())
                type = c.type;
            if (c.type != type || (type != Imf::HALF && type != Imf::FLOAT) || c.xSampling != 1 || c.ySampling != 1)
                return std::nullopt;
            in_file.emplace_back(it.name());
        }
        const std::vector<std::string>* names = nullptr;
        for (const auto& set : plain_channel_sets)
            if (set.size() == in_file.size() && std::is_permutation(set.begin(), set.end(), in_file.begin()))
                names = &set;
        const bool half = type == Imf::HALF;
        if (!names)
            return std::nullopt;

        LoadedImage out;
        out.stored_type = half ? PixelType::Half : PixelType::Float;
        out.width = int64_t(window.max.x) + 1;
        out.height = int64_t(window.max.y) + 1;
        out.channels = int(names->size());
        out.channel_names = *names;
        check_memory_cap(path, out.width, out.height, out.channels, options.max_bytes);
        out.alpha_channel = names->back() == "A" ? out.channels - 1 : -1;
        out.alpha_associated = out.alpha_channel >= 0;
        const auto* tag = header.findTypedAttribute<Imf::StringAttribute>("oiio:ColorSpace");
        out.colorspace_tag = tag ? tag->value() : "Linear";
        out.format_name = "openexr";
        const size_t sample = half ? 2 : 4;
        unsigned char* dst = nullptr;
        if (half) {
            out.stored.resize(size_t(out.width) * size_t(out.height) * size_t(out.channels) * sample);
            dst = out.stored.data();
        } else {
            out.pixels = Image::uninitialized(out.width, out.height, out.channels);
            dst = reinterpret_cast<unsigned char*>(out.pixels.data());
        }
        const size_t xstride = size_t(out.channels) * sample, ystride = size_t(out.width) * xstride;
        Imf::FrameBuffer frame;
        for (size_t c = 0; c < names->size(); ++c)
            frame.insert((*names)[c], Imf::Slice(type, reinterpret_cast<char*>(dst) + c * sample, xstride, ystride));
        in.setFrameBuffer(frame);
        in.readPixels(window.min.y, window.max.y);
        return out;
    } catch (const Error&) {
        throw;
    } catch (const std::bad_alloc&) {
        throw;
    } catch (const std::exception& e) {
        // OIIO reads OpenEXR through the same library: handing it a file
        // OpenEXR rejected only repeats the work (and the allocations a
        // damaged header asks for) before the same failure.
        throw Error(path + ": cannot read as OpenEXR: " + first_line(e.what()));
    }
}

std::optional<std::string> read_exr_string_attribute(const std::string& path, const std::string& name)
{
    try {
        check_exr_headers(path);
        Imf::InputFile in(path.c_str());
        const auto* attribute = in.header().findTypedAttribute<Imf::StringAttribute>(name);
        return attribute ? attribute->value() : std::string();
    } catch (const std::exception&) {
        return std::nullopt;
    }
}

}  // namespace mip::detail
