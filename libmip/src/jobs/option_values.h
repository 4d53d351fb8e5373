// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// What the option tables' rows share: a value taken as its kind, names looked
// up in libmip's tables, numbers quoted in messages.

#include "mip/core/error.h"
#include "mip/core/names.h"
#include "mip/io/memory_cap.h"
#include "mip/jobs/option_table.h"

#include <algorithm>
#include <climits>
#include <cstdint>
#include <string>
#include <initializer_list>
#include <optional>
#include <string_view>
#include <type_traits>
#include <vector>

namespace mip::detail {

// The rows' own shorthand.
using V = OptionValue;
using Got = std::optional<OptionValue>;

// "True or False", "a string", ...: what a kind takes, in Python's words.
const char* expected_value(OptionKind kind);

// The value as T (a whole number serves as a Number); else "expected ...".
template <class T>
T option_as(const OptionValue& v, OptionKind kind)
{
    if (const T* p = std::get_if<T>(&v))
        return *p;
    if constexpr (std::is_same_v<T, double>)
        if (const int64_t* i = std::get_if<int64_t>(&v))
            return double(*i);
    throw UsageError(std::string("expected ") + expected_value(kind));
}

inline std::string option_text(const OptionValue& v) { return option_as<std::string>(v, OptionKind::Text); }
inline bool option_flag(const OptionValue& v) { return option_as<bool>(v, OptionKind::Flag); }

// A whole number as an int field holds it (out-of-range values stay out of range).
inline int narrow_count(int64_t n) { return int(std::clamp<int64_t>(n, INT32_MIN, INT32_MAX)); }

// Throws "unknown WHAT 'NAME' (one of: NAMES) (did you mean ...)".
[[noreturn]] void unknown_name(const std::string& name, const std::string& names, const char* what);

// The name looked up by parse; else unknown_name.
template <class Parse>
auto option_named(Parse parse, const OptionValue& v, const std::string& names, const char* what)
{
    const std::string name = option_as<std::string>(v, OptionKind::Choice);
    const auto value = parse(name);
    if (!value)
        unknown_name(name, names, what);
    return *value;
}

// '2', '0.300000012': a number as messages quote it.
std::string quoted_number(double value);

// The memory cap from "8G" or a number of bytes.
int64_t option_byte_size(const OptionValue& v);

template <class Job>
std::string no_problem(const Job&)
{
    return {};
}
template <class Job>
std::optional<OptionValue> unset(const Job&)
{
    return std::nullopt;
}
inline std::optional<OptionValue> text_or_unset(const std::string& s)
{
    return s.empty() ? std::optional<OptionValue>() : std::optional<OptionValue>(s);
}

// The rows both tables have, on a member of the job's options.
template <class Job, std::string Job::*member>
OptionRow<Job> text_row(std::string_view python, std::string_view cli, std::string help,
                        void (*record)(const Job&, std::string_view, PixelType, std::string&) = nullptr)
{
    return {python, cli, OptionKind::Text, false, "", std::move(help), nullptr,
            [](Job& o, const OptionValue& v) { o.*member = option_text(v); },
            [](const Job& o) { return text_or_unset(o.*member); }, no_problem<Job>, record};
}

template <class Job, int64_t Job::*member>
OptionRow<Job> memory_cap_row()
{
    return {"max_memory", "--max-memory", OptionKind::ByteSize, false, "SIZE", memory_cap_help(), nullptr,
            [](Job& o, const OptionValue& v) { o.*member = option_byte_size(v); },
            [](const Job& o) { return o.*member ? std::optional<OptionValue>(o.*member) : std::nullopt; },
            [](const Job& o) {
                return o.*member < 0 ? quoted_number(double(o.*member)) + " is not a number of bytes (0: the default cap)"
                                     : std::string();
            },
            nullptr};
}

// A table made once from its parts, in order.
template <class Job>
std::vector<OptionRow<Job>> table_of(std::initializer_list<void (*)(std::vector<OptionRow<Job>>&)> parts)
{
    std::vector<OptionRow<Job>> table;
    for (const auto part : parts)
        part(table);
    return table;
}

// --threads, on the field `Field{}(options)` names (a captureless lambda
// such as [](auto& o) -> auto& { return o.threads; }).
template <class Job, class Field>
OptionRow<Job> threads_row(Field, std::string help)
{
    return {"threads", "--threads", OptionKind::Count, false, "", std::move(help), nullptr,
            [](Job& o, const OptionValue& v) { Field{}(o) = narrow_count(option_as<int64_t>(v, OptionKind::Count)); },
            [](const Job& o) { return std::optional<OptionValue>(int64_t(Field{}(o))); },
            [](const Job& o) {
                return Field{}(o) < 0 ? quoted_number(Field{}(o)) + " is not 0 (all cores) or more" : std::string();
            },
            nullptr};
}

// "Colour space of the input: ..." (mkmip and resample take it alike).
inline const char* colorspace_help()
{
    return "Colour space of the input: srgb, linear, raw, or a name in the OCIO config "
           "(default: the file's tag; else srgb for 8/16-bit, linear for half/float)";
}

}  // namespace mip::detail
