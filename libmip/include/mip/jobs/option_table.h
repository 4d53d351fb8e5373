// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// A job's options as one table: each row declares an option once — its flag,
// its Python keyword, its kind, its help text, how a value is set and checked,
// what it records — and the tools' command lines, the Python keywords,
// signatures and docstrings and the job's validation are built from the rows.
// mkmip's table is mip/jobs/texture_options.h, resample's mip/jobs/resize_options.h.
//
// Rows are applied in table order (CLI11 runs its callbacks in the order the
// options were added, and the Python package follows the table): mkmip's
// --wrap before --swrap and --twrap, which override it on their axis.

#include "mip/core/error.h"
#include "mip/core/pixel_type.h"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace mip {

// How a caller names the options, for errors to name them as it does: the
// tools' flags (--alpha-coverage) or the Python keywords (alpha_coverage).
enum class OptionSpelling { Cli, Python };

enum class OptionKind {
    Flag,      // bool
    Choice,    // a name from one of libmip's tables (filters, wraps, ...)
    Text,      // a string
    Number,    // double
    Count,     // a whole number (int64_t)
    Pair,      // two whole numbers (W H; a tuple in Python)
    ByteSize,  // "8G", "512M" (string) or a number of bytes (int64_t)
    Named,     // NAME VALUE pairs, given again for more (a dict in Python)
    List,      // one string each time it is given (a list in Python)
};

using NamedValues = std::vector<std::pair<std::string, std::string>>;
using OptionValue = std::variant<bool, int64_t, double, std::string, std::pair<int64_t, int64_t>, NamedValues,
                                 std::vector<std::string>>;

template <class Job>
struct OptionRow {
    std::string_view python;  // the keyword ("alpha_coverage"); empty: the tool's alone
    std::string_view cli;     // the flags as CLI11 takes them: "-d,--data-type"
    OptionKind kind;
    bool cli_negates;         // the flag sets false: --nomipmap is mipmap=False
    std::string_view value_name;  // in --help ("T", "SIZE"); empty: CLI11's
    std::string help;             // {keyword} marks another row's name: option_help
    // Choice: the names accepted (also in help).
    std::string (*names)();
    // Stores the value; throws mip::UsageError saying what is wrong with it,
    // without the option's name (the caller adds it as it spells it).
    void (*set)(Job&, const OptionValue&);
    // The value the job holds; nullopt when unset (the job's default applies).
    std::optional<OptionValue> (*get)(const Job&);
    // What is wrong with the value the job holds ("'0' is not a positive
    // number"), or "". set_option() and the job's validation both ask.
    std::string (*problem)(const Job&);
    // Appends ",key=value" to what the output records of its options (mkmip's
    // mipkit:options), given the colour space and data type the job
    // resolved; null: the option does not change the output.
    void (*record)(const Job&, std::string_view colorspace, PixelType type, std::string& out);
};

// The row's name as the caller spells it: "--alpha-coverage" or "alpha_coverage".
template <class Job>
std::string option_name(const OptionRow<Job>& row, OptionSpelling spelling)
{
    if (spelling == OptionSpelling::Python && !row.python.empty())
        return std::string(row.python);
    const size_t comma = row.cli.rfind(',');
    return std::string(comma == std::string_view::npos ? row.cli : row.cli.substr(comma + 1));
}

// The row of `table` with that Python keyword (or, for a tool-only row, that
// long flag without its dashes), or null.
template <class Job>
const OptionRow<Job>* find_option(const std::vector<OptionRow<Job>>& table, std::string_view name)
{
    for (const OptionRow<Job>& row : table)
        if (row.python == name || (row.python.empty() && option_name(row, OptionSpelling::Cli).substr(2) == name))
            return &row;
    return nullptr;
}

// The help text with each {keyword} replaced by that row's name as spelled.
template <class Job>
std::string option_help(const OptionRow<Job>& row, const std::vector<OptionRow<Job>>& table,
                        OptionSpelling spelling)
{
    std::string text = row.help;
    for (size_t open = text.find('{'); open != std::string::npos; open = text.find('{', open + 1)) {
        const size_t close = text.find('}', open);
        if (close == std::string::npos)
            break;
        if (const OptionRow<Job>* other = find_option(table, std::string_view(text).substr(open + 1, close - open - 1)))
            text.replace(open, close - open + 1, option_name(*other, spelling));
    }
    return text;
}

// Throws mip::UsageError("NAME: message"), NAME as spelled.
[[noreturn]] void throw_option_error(const std::string& name, const std::string& message);

// row.set then row.problem; an error's message begins with the row's name as spelled.
template <class Job>
void set_option(Job& job, const OptionRow<Job>& row, const OptionValue& value, OptionSpelling spelling)
{
    std::string problem;
    try {
        row.set(job, value);
        problem = row.problem(job);
    } catch (const UsageError& e) {
        problem = e.what();
    }
    if (!problem.empty())
        throw_option_error(option_name(row, spelling), problem);
}

// The first row's problem with what the job holds, named as spelled.
template <class Job>
void check_options(const Job& job, const std::vector<OptionRow<Job>>& table, OptionSpelling spelling)
{
    for (const OptionRow<Job>& row : table)
        if (const std::string problem = row.problem(job); !problem.empty())
            throw_option_error(option_name(row, spelling), problem);
}

// The value as --help and the docstrings show it: "box", "64 64", "0.5".
std::string option_value_text(const OptionValue& value);

}  // namespace mip
