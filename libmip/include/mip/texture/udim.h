// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// UDIM sets filtered as one surface. Tile UDIM = 1001 + u + 10 v covers
// [u, u + 1] x [v, v + 1] of the surface's UV (u in 0..9 across, v upward),
// so in image terms tile 1011 lies above 1001 and 1002 to its right. Every
// tile has the same size; each level of each tile is filtered from the
// level above of the whole set: a tap beyond a tile's edge reads the texel
// of the tile that lies there, at the same level. A texel outside the set's
// bounding box (of whole tiles) is read as the wrap modes say against that
// box; one in a hole of the box (a tile missing) is read as the wrap modes
// say against the tile being filtered. A set of whole rows and columns
// (no hole) therefore gives every tile exactly the levels of the one image
// they tile when its sizes halve exactly (power-of-two tiles), and seams
// cannot open between neighbours at a distance.

#include "mip/core/image.h"
#include "mip/texture/pyramid.h"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mip {

// 1001..9999; nullopt for another number.
std::optional<int> udim_column(int udim);  // u: 0..9
std::optional<int> udim_row(int udim);     // v: 0..899

struct UdimTile {
    int udim = 1001;
    ConstImageView level0;  // every tile the same size and channel count
};

// Levels 1 and below of every tile, in the tiles' order (level 0 is theirs):
// options.after_level is called on each tile's level 0 and on each new level
// before the next is filtered from it. Throws mip::UsageError for tiles of
// different sizes or channel counts, a number that is not a UDIM, or one
// given twice.
std::vector<std::vector<Image>> build_udim_pyramids(const std::vector<UdimTile>& tiles, const PyramidOptions& options);

// How far a tile's levels read the set: the tiles at most `columns` across
// and `rows` up or down from it (the filter's reach summed over the levels
// of a tile of this size), and only those; 0 for the box filter of
// power-of-two tiles, whose footprints never leave their tile.
struct UdimReach {
    int columns = 0, rows = 0;
};
UdimReach udim_reach(int64_t tile_width, int64_t tile_height, const PyramidOptions& options);

// A path's UDIM number: the last run of exactly four digits, 1001..9999,
// between separators (. _ - or the name's ends) in its file name; nullopt
// when there is none.
std::optional<int> udim_in_name(std::string_view path);

}  // namespace mip
