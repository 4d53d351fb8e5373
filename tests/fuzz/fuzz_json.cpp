// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
// The JSON reader behind `mipmem --touched REPORT`: any text is either a
// texstrip report, whose counts come back as written, or an error in one line
// naming the report.
#include "fuzz_util.h"

#include "mip/core/json.h"
#include "mip/texture/memory.h"
#include "mip/texture/touched_report.h"

#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    const std::string name = "report.json";
    mip::TouchedTiles t;
    if (!fuzz::clean(name, [&] { t = mip::parse_touched_report(text, name); }))
        return 0;
    // What was accepted is a report: written out again, it reads back the same.
    mip::Json again = mip::Json::object();
    again["tile_cache"] = {{"file", t.file}, {"tiles_read", t.tiles_read},
                           {"tiles_in_file", t.tiles_in_file}, {"bytes_read", t.bytes_read}};
    const mip::TouchedTiles u = mip::parse_touched_report(again.dump(), name);
    fuzz::check(u.file == t.file && u.tiles_read == t.tiles_read && u.tiles_in_file == t.tiles_in_file &&
                    u.bytes_read == t.bytes_read,
                "a report does not read back as written");
    return 0;
}
