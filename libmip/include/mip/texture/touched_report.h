// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Reading what texstrip's --json report says a render touched (mipmem
// --touched): the tiles its cache read, level by level.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace mip {

// What a texstrip --json report says a render touched: its "tile_cache"
// object {"file", "tiles_read", "tiles_in_file", "bytes_read", ...}, with
// "levels" [{"level", "tiles", "tiles_touched", ...}] when the report has it.
struct TouchedLevel {
    int level = 0;
    uint64_t tiles = 0, touched = 0;
};
struct TouchedTiles {
    std::string file;
    uint64_t tiles_read = 0, tiles_in_file = 0, bytes_read = 0;
    std::vector<TouchedLevel> levels;
};
// From the report's text; `name` (the report's path) starts every error:
// mip::Error("NAME: ...") in one line for text that is not JSON or not such a
// report.
TouchedTiles parse_touched_report(std::string_view text, const std::string& name);

}  // namespace mip
