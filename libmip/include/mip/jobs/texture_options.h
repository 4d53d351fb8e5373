// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// mkmip's options, each declared once: its flag, its Python keyword, its kind,
// its help text, how a value is checked and set, and what it records in the
// file. mkmip's command line and --help, the Python keywords, signatures and
// docstrings, validate() and the recorded mipkit:options are all built from
// this table, so they cannot disagree.
//
// The rows are applied in table order (CLI11 runs its callbacks in the order
// the options were added): --wrap before --swrap and --twrap, which override
// it on their axis.

#include "mip/core/pixel_type.h"
#include "mip/jobs/make_texture.h"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace mip {

enum class OptionKind {
    Flag,      // bool
    Choice,    // a name from one of libmip's tables (filters, wraps, ...)
    Text,      // a string
    Number,    // double
    Count,     // a whole number (int64_t)
    Pair,      // two whole numbers (W H; a tuple in Python)
    ByteSize,  // "8G", "512M" (string) or a number of bytes (int64_t)
};

using OptionValue = std::variant<bool, int64_t, double, std::string, std::pair<int64_t, int64_t>>;

struct TextureOption {
    std::string_view python;  // the keyword: "alpha_coverage"
    std::string_view cli;     // the flags as CLI11 takes them: "-d,--data-type"
    OptionKind kind;
    bool cli_negates;         // the flag sets false: --nomipmap is mipmap=False
    std::string_view value_name;  // in --help ("T", "W H"); empty: CLI11's
    std::string help;             // {keyword} marks another option's name: option_help
    // Choice: the names accepted (also in help).
    std::string (*names)();
    // Stores the value; throws mip::UsageError saying what is wrong with it,
    // without the option's name (the caller adds it as it spells it).
    void (*set)(MakeTextureOptions&, const OptionValue&);
    // The value options hold; nullopt when unset (the job's default applies).
    std::optional<OptionValue> (*get)(const MakeTextureOptions&);
    // What is wrong with the value options hold ("'0' is not a positive
    // number"), or "". set() and validate() both ask.
    std::string (*problem)(const MakeTextureOptions&);
    // Appends ",key=value" to the file's mipkit:options (what shapes the file),
    // given the colour space and data type the job resolved; null: the option
    // does not change the file (threads, update, memory cap).
    void (*record)(const MakeTextureOptions&, std::string_view colorspace, PixelType type, std::string& out);
};

const std::vector<TextureOption>& texture_option_table();

// The row of a Python keyword, or null.
const TextureOption* find_texture_option(std::string_view python);

// The row's name as the caller spells it: "--alpha-coverage" or "alpha_coverage".
std::string option_name(const TextureOption& option, OptionSpelling spelling);

// The help text with each {keyword} replaced by that option's name as spelled.
std::string option_help(const TextureOption& option, OptionSpelling spelling);

// option.set, its message prefixed with the option's name as spelled.
void set_option(MakeTextureOptions& options, const TextureOption& option, const OptionValue& value,
                OptionSpelling spelling);

// The value as --help and Python's repr show it: "box", "64 64", "0.5".
std::string option_value_text(const OptionValue& value);

// The canonical mipkit:options string of a job (no spaces: TIFF keeps it in
// its ImageDescription), from every row that records.
std::string recorded_options(const MakeTextureOptions& options, std::string_view colorspace, PixelType type);

}  // namespace mip
