// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/strip/footprints.h"

#include "mip/color/color.h"
#include "mip/core/error.h"
#include "io/loaded_image.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mip {

FootprintMap::FootprintMap(int64_t width, int64_t rows) : m_values(width, rows, 6)
{
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (int64_t y = 0; y < rows; ++y)
        std::fill_n(m_values.row(y), width * 6, nan);
}

FootprintMap FootprintMap::of_plane(const PlaneView& view)
{
    FootprintMap map(view.camera().width, view.camera().rows);
    for (int64_t py = 0; py < map.rows(); ++py)
        for (int64_t px = 0; px < map.width(); ++px) {
            Footprint fp;
            if (view.footprint(px, py, fp))
                map.set(px, py, fp);
        }
    return map;
}

bool FootprintMap::footprint(int64_t px, int64_t py, Footprint& fp) const
{
    const float* p = m_values.view().pixel(px, py);
    if (std::isnan(p[0]))
        return false;
    fp = {p[0], p[1], p[2], p[3], p[4], p[5]};
    return true;
}

void FootprintMap::set(int64_t px, int64_t py, const Footprint& fp)
{
    float* p = m_values.view().pixel(px, py);
    const double v[6] = {fp.s, fp.t, fp.dsdx, fp.dtdx, fp.dsdy, fp.dtdy};
    for (int c = 0; c < 6; ++c)
        p[c] = float(v[c]);
}

FootprintMap read_footprints(const std::string& path, int64_t max_bytes)
{
    ReadOptions options;
    options.max_bytes = max_bytes;
    LoadedImage file = read_image(path, options);
    finish_loading(file);
    // The values as numbers (raw: no transfer, no alpha), whatever the type.
    static const ColorConfig colors;
    const Image values = [&] {
        Image out = Image::uninitialized(file.width, file.height, file.channels);
        RowDecoder(file, colors, colors.resolve("raw"), false, false).decode(0, out.view(), 1);
        return out;
    }();
    int index[6];
    for (size_t k = 0; k < footprint_channel_names.size(); ++k) {
        const auto it = std::find(file.channel_names.begin(), file.channel_names.end(), footprint_channel_names[k]);
        if (it == file.channel_names.end())
            throw Error(path + ": no channel '" + std::string(footprint_channel_names[k]) +
                        "' (footprints need channels s, t, dsdx, dtdx, dsdy, dtdy)");
        index[k] = int(it - file.channel_names.begin());
    }
    FootprintMap map(file.width, file.height);
    for (int64_t y = 0; y < file.height; ++y) {
        const float* in = values.row(y);
        for (int64_t x = 0; x < file.width; ++x, in += file.channels)
            map.set(x, y, {in[index[0]], in[index[1]], in[index[2]], in[index[3]], in[index[4]], in[index[5]]});
    }
    return map;
}

void write_footprints(const std::string& path, const FootprintMap& map)
{
    const ColorConfig colors;
    ImageWriteOptions w;
    w.data_type = PixelType::Float;
    w.colorspace = colors.resolve("raw");
    w.format = "exr";
    w.compression = "zip";
    for (std::string_view name : footprint_channel_names)
        w.channel_names.emplace_back(name);
    write_image(path, map.values().view(), colors, w);
}

FootprintGrid footprint_grid(const Footprint& fp, int64_t width0, int64_t height0, int max_samples)
{
    const double lx = std::hypot(fp.dsdx * double(width0), fp.dtdx * double(height0));
    const double ly = std::hypot(fp.dsdy * double(width0), fp.dtdy * double(height0));
    // Sides counted in samples, as doubles: huge ones stay comparable.
    double nx = std::max(2.0, std::ceil(footprint_reference_density * lx));
    double ny = std::max(2.0, std::ceil(footprint_reference_density * ly));
    FootprintGrid g;
    if (!(nx * ny <= double(max_samples))) {
        g.capped = true;
        const double scale = std::sqrt(double(max_samples) / (nx * ny));
        nx = std::isfinite(scale) ? std::max(1.0, std::floor(nx * scale)) : 1.0;
        ny = std::isfinite(scale) ? std::max(1.0, std::floor(ny * scale)) : 1.0;
        // Only raising a side to 1 can overshoot: the other side then takes the rest.
        if (nx * ny > double(max_samples)) {
            if (nx >= ny)
                nx = std::max(1.0, std::floor(double(max_samples) / ny));
            else
                ny = std::max(1.0, std::floor(double(max_samples) / nx));
        }
    }
    g.along_x = int(nx);
    g.along_y = int(ny);
    return g;
}

}  // namespace mip
