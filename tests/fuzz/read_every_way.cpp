// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "read_every_way.h"

#include "fuzz_util.h"

#include "mip/color/color.h"
#include "mip/core/image.h"
#include "io/file_magic.h"
#include "io/loaded_image.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace fuzz {

namespace {

// 64 MiB at float: hostile headers fail as a tool's memory cap fails them,
// before the allocation (AddressSanitizer reports an allocation it cannot
// make rather than throwing std::bad_alloc).
constexpr int64_t max_bytes = int64_t(64) << 20;

void check_shape(const mip::LoadedImage& f, const std::string& how)
{
    check(f.width > 0 && f.height > 0 && f.channels > 0, how + ": empty image returned");
    check(f.alpha_channel < f.channels, how + ": alpha channel out of range");
    check(f.channel_names.empty() || f.channel_names.size() == size_t(f.channels), how + ": channel names");
    if (!f.pixels.empty())
        check(f.pixels.width() == f.width && f.pixels.height() == f.height && f.pixels.channels() == f.channels,
              how + ": pixels of another shape");
    if (!f.stored.empty())
        check(f.stored.size() == size_t(f.width * f.height * f.channels) * mip::info(f.stored_type).bytes,
              how + ": stored values of another size");
}

// Every row through RowDecoder, 7 at a time, non-finite values replaced.
void decode_all(const mip::LoadedImage& f, const std::string& how)
{
    const mip::ColorSpace space = mip::choose_colorspace(f, colors(), "");
    const mip::RowDecoder decoder(f, colors(), space, f.alpha_channel >= 0 && !f.alpha_associated, true);
    mip::Image band = mip::Image::uninitialized(f.width, 7, f.channels);
    for (int64_t y = 0; y < f.height; y += 7) {
        mip::ImageView rows = band.view();
        rows.height = std::min<int64_t>(7, f.height - y);
        decoder.decode(y, rows, 1);
        for (int64_t r = 0; r < rows.height; ++r)
            for (int64_t i = 0; i < f.width * f.channels; ++i)
                check(std::isfinite(rows.row(r)[i]), how + ": a non-finite value where they are replaced");
    }
}

}  // namespace

void read_direct_only(const std::string& name, const uint8_t* data, size_t size)
{
    const std::string path = put(name, data, size);
    clean(path, [&] {
        mip::LoadOptions o;
        o.threads = 1;
        o.max_bytes = max_bytes;
        std::optional<mip::LoadedImage> f = mip::detail::read_direct(path, o);
        if (!f)
            return;
        check_shape(*f, "direct read");
        decode_all(*f, "direct read");
    });
}

void read_every_way(const std::string& name, const uint8_t* data, size_t size, bool float_read)
{
    const std::string path = put(name, data, size);
    if (float_read)
        clean(path, [&] {
            mip::LoadOptions o;
            o.threads = 1;
            o.max_bytes = max_bytes;
            const mip::LoadedImage f = mip::read_image(path, o);
            check_shape(f, "float read");
        });
    for (int way = 0; way < 3; ++way)
        clean(path, [&] {
            mip::LoadOptions o;
            o.threads = 1;
            o.max_bytes = max_bytes;
            o.lazy = way == 1;
            o.background = way == 2;
            mip::LoadedImage f = mip::load_stored(path, o, way == 0);
            const std::string how = way == 0 ? "stored read" : way == 1 ? "lazy read" : "background read";
            check_shape(f, how);
            decode_all(f, how);
            mip::finish_loading(f, 1);
            check_shape(f, how + " after finish_loading");
        });
}

}  // namespace fuzz
