// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/texture/touched_report.h"

#include "mip/core/error.h"
#include "mip/core/json.h"

namespace mip {

TouchedTiles parse_touched_report(std::string_view text, const std::string& name)
{
    const Json report = [&] {
        try {
            return parse_json(text);
        } catch (const Error& e) {
            throw Error(name + ": " + e.what());
        }
    }();
    const auto cache = report.is_object() ? report.find("tile_cache") : report.end();
    if (cache == report.end() || !cache->is_object())
        throw Error(name + ": not a texstrip --json report (no \"tile_cache\" object)");
    // A member of tile_cache, or an error naming it.
    const auto member = [&](const char* key, bool text_value) -> const Json& {
        const auto it = cache->find(key);
        if (it == cache->end())
            throw Error(name + ": tile_cache has no \"" + key + "\"");
        if (text_value ? !it->is_string() : !it->is_number_unsigned())
            throw Error(name + ": tile_cache's \"" + key + "\" is not " + (text_value ? "a string" : "a count"));
        return *it;
    };
    TouchedTiles t;
    t.file = member("file", true).get<std::string>();
    t.tiles_read = member("tiles_read", false).get<uint64_t>();
    t.tiles_in_file = member("tiles_in_file", false).get<uint64_t>();
    t.bytes_read = member("bytes_read", false).get<uint64_t>();
    const auto levels = cache->find("levels");
    if (levels == cache->end())
        return t;
    if (!levels->is_array())
        throw Error(name + ": tile_cache's \"levels\" is not a list");
    for (const Json& l : *levels) {
        const auto count = [&](const char* key) {
            const auto it = l.is_object() ? l.find(key) : l.end();
            if (it == l.end() || !it->is_number_unsigned())
                throw Error(name + ": an entry of tile_cache's \"levels\" has no count \"" + key + "\"");
            return it->get<uint64_t>();
        };
        const uint64_t level = count("level");
        if (level != t.levels.size())
            throw Error(name + ": tile_cache's \"levels\" are not levels 0, 1, 2... in order");
        TouchedLevel tl;
        tl.level = int(level);
        tl.tiles = count("tiles");
        tl.touched = count("tiles_touched");
        if (tl.touched > tl.tiles)
            throw Error(name + ": level " + std::to_string(level) + " touches more tiles than it has");
        t.levels.push_back(tl);
    }
    return t;
}

}  // namespace mip
