// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/texture/bump_slopes.h"

#include "core/enum_table.h"
#include "mip/core/parallel.h"
#include "mip/texture/detect.h"

#include <algorithm>

namespace mip {

std::optional<BumpFormat> parse_bump_format(std::string_view name)
{
    if (const auto* row = detail::find_by_name(bump_format_table, name))
        return row->format;
    return std::nullopt;
}

std::string_view to_string(BumpFormat format) { return bump_format_table[size_t(format)].name; }

std::string bump_format_names(std::string_view separator) { return detail::join_names(bump_format_table, separator); }

BumpFormat resolve_bump_format(ConstImageView image, int alpha_channel, BumpFormat format)
{
    if (format != BumpFormat::Auto)
        return format;
    return image.channels >= 3 && !is_monochrome(image, alpha_channel) ? BumpFormat::Normal : BumpFormat::Height;
}

namespace {

// The Sobel gradient of channel 0 at (x, y), per texel; black reads zero.
void sobel(ConstImageView h, int64_t x, int64_t y, const BumpSlopeOptions& o, double& ds, double& dt)
{
    double v[3][3];
    for (int j = -1; j <= 1; ++j) {
        const int64_t yy = wrap_index(o.wrap_t, y + j, h.height);
        for (int i = -1; i <= 1; ++i) {
            const int64_t xx = wrap_index(o.wrap_s, x + i, h.width);
            v[j + 1][i + 1] = xx < 0 || yy < 0 ? 0.0 : double(h.pixel(xx, yy)[0]);
        }
    }
    ds = ((v[0][2] - v[0][0]) + 2 * (v[1][2] - v[1][0]) + (v[2][2] - v[2][0])) / 8;
    dt = ((v[2][0] - v[0][0]) + 2 * (v[2][1] - v[0][1]) + (v[2][2] - v[0][2])) / 8;
}

}  // namespace

Image bump_slopes(ConstImageView image, const BumpSlopeOptions& o)
{
    Image out = Image::uninitialized(image.width, image.height, int(bump_slope_channels.size()));
    const double sx = o.uv_scale > 0 ? double(image.width) / o.uv_scale : 1.0;
    const double sy = o.uv_scale > 0 ? double(image.height) / o.uv_scale : 1.0;
    ImageView dst = out.view();
    parallel_for(image.height, o.threads, [&](int64_t y0, int64_t y1) {
        for (int64_t y = y0; y < y1; ++y)
            for (int64_t x = 0; x < image.width; ++x) {
                double h = -1, ds = 0, dt = 0;
                if (o.format == BumpFormat::Normal) {
                    const float* n = image.pixel(x, y);
                    const auto vector = [&](int c) { return o.normals_encoded ? 2.0 * n[c] - 1.0 : double(n[c]); };
                    const double nz = std::max(vector(2), 1e-4);
                    ds = -vector(0) / nz;
                    dt = -vector(1) / nz;
                } else {
                    h = image.pixel(x, y)[0];
                    sobel(image, x, y, o, ds, dt);
                }
                ds *= sx;
                dt *= sy;
                float* p = dst.pixel(x, y);
                p[0] = float(h);
                p[1] = float(ds);
                p[2] = float(dt);
                p[3] = float(ds * ds);
                p[4] = float(dt * dt);
                p[5] = float(ds * dt);
            }
    });
    return out;
}

}  // namespace mip
