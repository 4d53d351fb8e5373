// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// mipkit's machine-readable outputs and the reports tools read from each
// other: nlohmann-json's ordered_json, whose objects keep their keys in
// insertion order and whose numbers read back exactly (integers as integers,
// doubles in their shortest round-trip form; NaN and infinities as null).

#include <nlohmann/json.hpp>

#include <string_view>

namespace mip {

using Json = nlohmann::ordered_json;

// Strict RFC 8259 text to a value; throws mip::Error("JSON: what is wrong, at
// byte N").
Json parse_json(std::string_view text);

}  // namespace mip
