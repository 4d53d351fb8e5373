// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "io/jpeg_reader.h"

#include "io/channel_names.h"
#include "io/error_text.h"
#include "mip/core/error.h"
#include "mip/io/memory_cap.h"

#include <turbojpeg.h>

#include <cstring>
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

// A file left to OpenImageIO (CMYK, or one libjpeg warns about) has its APP13
// segments checked first: OpenImageIO 2.4 reads the IPTC block of a
// "Photoshop 3.0" APP13 by the size the block gives, and each dataset in it
// by its own length, past the end when they lie (heap over-reads in
// decode_iptc_iim, two fuzz findings). The markers are walked from SOI to SOS
// by their lengths, as libjpeg finds them.
// The datasets of an IPTC block as OpenImageIO reads them (while bytes
// are left and the next starts 1C 01 or 1C 02: a 5-byte header whose last two
// bytes give the data's length, then the data): each must lie in the block.
void check_iptc_datasets(const std::string& path, const unsigned char* p, size_t left)
{
    while (left > 0 && p[0] == 0x1c && (left < 2 || p[1] == 0x01 || p[1] == 0x02)) {
        const size_t size = left >= 5 ? (size_t(p[3]) << 8 | p[4]) : 0;
        if (left < 5 || 5 + size > left)
            throw Error(path + ": corrupt: an IPTC dataset runs past its block");
        p += 5 + size;
        left -= 5 + size;
    }
}

void check_iptc(const std::string& path, const std::vector<unsigned char>& b)
{
    static const char photoshop[] = "Photoshop 3.0";  // then NUL, "8BIM", 0x0404, 4 bytes, the size
    for (size_t at = 2; at + 4 <= b.size();) {
        // As libjpeg's next_marker: bytes before a marker are skipped (with a
        // warning), as are fill bytes FF and a stray FF 00.
        if (b[at] != 0xff || b[at + 1] == 0xff || b[at + 1] == 0x00) {
            at += b[at] == 0xff && b[at + 1] == 0x00 ? 2 : 1;
            continue;
        }
        const unsigned marker = b[at + 1];
        if (marker == 0xda || marker == 0xd9)
            return;
        if (marker == 0x01 || (marker >= 0xd0 && marker <= 0xd7)) {  // no length
            at += 2;
            continue;
        }
        const size_t length = size_t(b[at + 2]) << 8 | b[at + 3];
        if (length < 2 || at + 2 + length > b.size())
            return;
        const unsigned char* data = b.data() + at + 4;
        const size_t n = length - 2;
        if (marker == 0xed && n >= 26 && std::memcmp(data, photoshop, sizeof photoshop) == 0 &&
            std::memcmp(data + 14, "8BIM", 4) == 0 && (data[18] << 8 | data[19]) == 0x0404) {
            const size_t block = size_t(data[24]) << 8 | data[25];
            if (26 + block > n)
                throw Error(path + ": corrupt: its IPTC metadata claims " + std::to_string(block) +
                            " bytes in an APP13 segment of " + std::to_string(n));
            check_iptc_datasets(path, data + 26, block);
        }
        at += 2 + length;
    }
}

}  // namespace

std::optional<LoadedImage> read_jpeg(const std::string& path, const ReadOptions& options)
{
    std::vector<unsigned char> bytes = file_bytes(path);
    const Handle handle;
    if (!handle.h || bytes.size() < 4)
        return std::nullopt;
    // What TurboJPEG cannot decode at all is refused here (OpenImageIO
    // decodes with the same libjpeg-turbo). A file libjpeg only warns about
    // (TurboJPEG 2.1 fails any call that saw a warning: a benign "extraneous
    // bytes" as well as a cut file's "premature end") and a CMYK file are
    // OpenImageIO's to judge, once check_iptc has passed them.
    const auto refuse = [&](const char* what) -> std::optional<LoadedImage> {
        if (tjGetErrorCode(handle.h) == TJERR_WARNING) {
            check_iptc(path, bytes);
            return std::nullopt;
        }
        throw Error(path + ": " + what + ": " + detail::first_line(tjGetErrorStr2(handle.h)));
    };
    int w = 0, h = 0, subsampling = 0, space = 0;
    if (tjDecompressHeader3(handle.h, bytes.data(), static_cast<unsigned long>(bytes.size()), &w, &h, &subsampling,
                            &space) != 0)
        return refuse("not a JPEG TurboJPEG can read");
    if (w <= 0 || h <= 0 || space == TJCS_CMYK || space == TJCS_YCCK) {
        check_iptc(path, bytes);
        return std::nullopt;  // CMYK: OpenImageIO's conversion
    }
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
    // where it was cut short) is not decoded here.
    if (tjDecompress2(handle.h, bytes.data(), static_cast<unsigned long>(bytes.size()), out.stored.data(), w,
                      w * channels, h, grey ? TJPF_GRAY : TJPF_RGB, TJFLAG_STOPONWARNING) != 0)
        return refuse("cannot read pixels (truncated or corrupt?)");
    return out;
}

}  // namespace mip::detail
