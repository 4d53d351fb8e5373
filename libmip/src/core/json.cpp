// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/core/json.h"

#include "mip/core/error.h"

#include <string>

namespace mip {

Json parse_json(std::string_view text)
{
    try {
        return Json::parse(text);
    } catch (const Json::exception& e) {
        // parse_error, and out_of_range for a number too large for a double
        // ("number overflow parsing '1e999'").
        // e.what() is "[json.exception.parse_error.101] parse error at line 1,
        // column 15: syntax error while parsing value - unexpected end of
        // input; expected '[', '{', or a literal": the part after the tag.
        std::string what = e.what();
        const size_t tag = what.find("] ");
        if (tag != std::string::npos)
            what = what.substr(tag + 2);
        throw Error("JSON: " + what);
    }
}

}  // namespace mip
