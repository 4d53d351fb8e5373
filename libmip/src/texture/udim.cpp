// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/texture/udim.h"

#include "mip/core/error.h"
#include "mip/core/parallel.h"
#include "mip/resample/axis_weights.h"
#include "texture/pyramid_step.h"

#include <algorithm>
#include <cctype>
#include <cstring>

namespace mip {

namespace {

// How far the taps of one level step reach beyond the tile, in its texels.
struct Margins {
    int64_t before = 0, after = 0;
};

Margins margins(int64_t n, FilterKind filter)
{
    const int64_t m = next_level_size(n);
    Margins g;
    if (m == n)
        return g;
    // The first and the last output reach furthest.
    for (const int64_t i : {int64_t(0), m - 1})
        for (const KernelTap& t : kernel_taps(n, m, i, filter)) {
            g.before = std::max(g.before, -t.index);
            g.after = std::max(g.after, t.index - (n - 1));
        }
    return g;
}

// The step's plan over the tile with its margins: the filter's own taps
// (the whole image's, shifted), none wrapped.
AxisWeights plan_with_margins(int64_t n, FilterKind filter, const Margins& g)
{
    const int64_t m = next_level_size(n);
    if (m == n)
        return AxisWeights::identity(n);
    return AxisWeights(n + g.before + g.after, m, WrapMode::Clamp, [&](int64_t i) {
        std::vector<KernelTap> taps = kernel_taps(n, m, i, filter);
        for (KernelTap& t : taps)
            t.index += g.before;
        return taps;
    });
}

// One level of the whole set, in the set's texel coordinates: X across from
// the bounding box's left edge, Y down from its top.
class SetLevel {
public:
    SetLevel(const std::vector<UdimTile>& tiles, const std::vector<ConstImageView>& level, const PyramidOptions& options)
        : m_level(level), m_options(options)
    {
        m_u0 = m_v0 = 1 << 30;
        m_u1 = m_v1 = -1;
        for (const UdimTile& t : tiles) {
            m_u0 = std::min(m_u0, *udim_column(t.udim)), m_u1 = std::max(m_u1, *udim_column(t.udim));
            m_v0 = std::min(m_v0, *udim_row(t.udim)), m_v1 = std::max(m_v1, *udim_row(t.udim));
        }
        m_grid.assign(size_t(m_u1 - m_u0 + 1) * size_t(m_v1 - m_v0 + 1), -1);
        for (size_t i = 0; i < tiles.size(); ++i)
            m_grid[cell(*udim_column(tiles[i].udim), *udim_row(tiles[i].udim))] = int(i);
        m_tw = level.front().width, m_th = level.front().height;
        m_udims.reserve(tiles.size());
        for (const UdimTile& t : tiles)
            m_udims.push_back(t.udim);
    }

    // Tile i's level with `g` more texels on each side, as read across its edges.
    Image extended(size_t i, const Margins& gx, const Margins& gy) const
    {
        const int c = m_level[i].channels;
        const int64_t x0 = origin_x(i) - gx.before, y0 = origin_y(i) - gy.before;
        Image out(m_tw + gx.before + gx.after, m_th + gy.before + gy.after, c);
        const ConstImageView& own = m_level[i];
        const auto looked_up = [&](int64_t x, int64_t y) {
            if (const float* p = texel(i, x0 + x, y0 + y))
                std::memcpy(out.row(y) + size_t(x) * size_t(c), p, size_t(c) * sizeof(float));
        };
        parallel_for(out.height(), m_options.threads, [&](int64_t r0, int64_t r1) {
            for (int64_t y = r0; y < r1; ++y) {
                const int64_t ty = y - gy.before;
                if (ty < 0 || ty >= m_th || own.pixel_stride != c) {
                    for (int64_t x = 0; x < out.width(); ++x)
                        looked_up(x, y);
                    continue;
                }
                // Inside the tile's own rows: the margins looked up, the tile's
                // own texels (what texel() finds there) copied as one run.
                for (int64_t x = 0; x < gx.before; ++x)
                    looked_up(x, y);
                std::memcpy(out.row(y) + size_t(gx.before) * size_t(c), own.row(ty),
                            size_t(m_tw) * size_t(c) * sizeof(float));
                for (int64_t x = gx.before + m_tw; x < out.width(); ++x)
                    looked_up(x, y);
            }
        });
        return out;
    }

private:
    size_t cell(int u, int v) const { return size_t(v - m_v0) * size_t(m_u1 - m_u0 + 1) + size_t(u - m_u0); }
    int64_t origin_x(size_t i) const { return int64_t(*udim_column(m_udims[i]) - m_u0) * m_tw; }
    int64_t origin_y(size_t i) const { return int64_t(m_v1 - *udim_row(m_udims[i])) * m_th; }

    // The texel at (X, Y) as tile i's filter reads it; null: black.
    const float* texel(size_t i, int64_t X, int64_t Y) const
    {
        const int64_t w = int64_t(m_u1 - m_u0 + 1) * m_tw, h = int64_t(m_v1 - m_v0 + 1) * m_th;
        const int64_t x = wrap_index(m_options.wrap_s, X, w), y = wrap_index(m_options.wrap_t, Y, h);
        if (x < 0 || y < 0)
            return nullptr;
        const int at = m_grid[cell(m_u0 + int(x / m_tw), m_v1 - int(y / m_th))];
        if (at >= 0)
            return m_level[size_t(at)].pixel(x % m_tw, y % m_th);
        // A hole: the tile's own texels, as its wrap modes read them.
        const int64_t ox = wrap_index(m_options.wrap_s, X - origin_x(i), m_tw);
        const int64_t oy = wrap_index(m_options.wrap_t, Y - origin_y(i), m_th);
        return ox < 0 || oy < 0 ? nullptr : m_level[i].pixel(ox, oy);
    }

    const std::vector<ConstImageView>& m_level;
    const PyramidOptions& m_options;
    std::vector<int> m_udims;
    int m_u0, m_u1, m_v0, m_v1;
    int64_t m_tw = 0, m_th = 0;
    std::vector<int> m_grid;  // tile index per cell of the bounding box, -1: none
};

void check_tiles(const std::vector<UdimTile>& tiles)
{
    if (tiles.empty())
        throw UsageError("a UDIM set needs at least one tile");
    std::vector<int> seen;
    for (const UdimTile& t : tiles) {
        if (!udim_column(t.udim))
            throw UsageError(std::to_string(t.udim) + " is not a UDIM number (1001..9999)");
        if (std::find(seen.begin(), seen.end(), t.udim) != seen.end())
            throw UsageError("UDIM " + std::to_string(t.udim) + " is given twice");
        seen.push_back(t.udim);
        const ConstImageView& a = tiles.front().level0;
        if (t.level0.width != a.width || t.level0.height != a.height || t.level0.channels != a.channels)
            throw UsageError("the tiles of a UDIM set must have one size and channel count: " +
                             std::to_string(tiles.front().udim) + " is " + std::to_string(a.width) + "x" +
                             std::to_string(a.height) + "x" + std::to_string(a.channels) + ", " +
                             std::to_string(t.udim) + " is " + std::to_string(t.level0.width) + "x" +
                             std::to_string(t.level0.height) + "x" + std::to_string(t.level0.channels));
    }
}

}  // namespace

std::optional<int> udim_column(int udim)
{
    return udim >= 1001 && udim <= 9999 ? std::optional<int>((udim - 1001) % 10) : std::nullopt;
}

std::optional<int> udim_row(int udim)
{
    return udim >= 1001 && udim <= 9999 ? std::optional<int>((udim - 1001) / 10) : std::nullopt;
}

std::vector<std::vector<Image>> build_udim_pyramids(const std::vector<UdimTile>& tiles, const PyramidOptions& options)
{
    check_tiles(tiles);
    const ConstImageView& first = tiles.front().level0;
    const size_t count = level_sizes(first.width, first.height).size();
    const size_t wanted = options.max_levels > 0 ? std::min(count, size_t(options.max_levels)) : count;
    std::vector<std::vector<Image>> levels(tiles.size());
    std::vector<ConstImageView> current;
    for (const UdimTile& t : tiles)
        current.push_back(t.level0);
    for (size_t k = 1; k < wanted; ++k) {
        const int64_t w = current.front().width, h = current.front().height;
        const Margins gx = margins(w, options.filter), gy = margins(h, options.filter);
        const AxisWeights wx = plan_with_margins(w, options.filter, gx), wy = plan_with_margins(h, options.filter, gy);
        const SetLevel set(tiles, current, options);
        for (size_t i = 0; i < tiles.size(); ++i) {
            const Image source = set.extended(i, gx, gy);
            levels[i].push_back(detail::filter_level(source.view(), wx, wy, options));
            if (options.after_level)
                options.after_level(levels[i].back().view(), int(k));
        }
        for (size_t i = 0; i < tiles.size(); ++i)
            current[i] = levels[i].back().view();
    }
    return levels;
}

UdimReach udim_reach(int64_t tile_width, int64_t tile_height, const PyramidOptions& options)
{
    // A level-k texel of a w-texel tile stands for ceil(w0 / w) level-0
    // texels; each step reads its margins further out.
    const auto reach = [&](int64_t n0) {
        int64_t texels = 0;
        for (int64_t n = n0; next_level_size(n) != n; n = next_level_size(n)) {
            const Margins g = margins(n, options.filter);
            texels += std::max(g.before, g.after) * ((n0 + n - 1) / n);
        }
        return int((texels + n0 - 1) / n0);
    };
    return {reach(tile_width), reach(tile_height)};
}

std::optional<int> udim_in_name(std::string_view path)
{
    const size_t slash = path.find_last_of('/');
    const std::string_view name = slash == std::string_view::npos ? path : path.substr(slash + 1);
    const auto separator = [&](size_t i) {
        return i >= name.size() || name[i] == '.' || name[i] == '_' || name[i] == '-';
    };
    std::optional<int> found;
    for (size_t i = 0; i + 4 <= name.size(); ++i) {
        if ((i > 0 && !separator(i - 1)) || !separator(i + 4))
            continue;
        bool digits = true;
        for (size_t k = i; k < i + 4; ++k)
            digits = digits && std::isdigit(static_cast<unsigned char>(name[k]));
        const int value = digits ? std::stoi(std::string(name.substr(i, 4))) : 0;
        if (digits && udim_column(value))
            found = value;
    }
    return found;
}

}  // namespace mip
