// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/jobs/option_table.h"

#include "jobs/option_values.h"
#include "mip/io/memory_cap.h"

#include <cstdio>

namespace mip {

void throw_option_error(const std::string& name, const std::string& message)
{
    throw UsageError(name + ": " + message);
}

std::string option_value_text(const OptionValue& value)
{
    struct Text {
        std::string operator()(bool b) const { return b ? "true" : "false"; }
        std::string operator()(int64_t n) const { return std::to_string(n); }
        std::string operator()(double d) const
        {
            const std::string q = detail::quoted_number(d);
            return q.substr(1, q.size() - 2);
        }
        std::string operator()(const std::string& s) const { return s; }
        std::string operator()(const std::pair<int64_t, int64_t>& p) const
        {
            return std::to_string(p.first) + " " + std::to_string(p.second);
        }
        std::string operator()(const std::vector<std::string>& list) const
        {
            std::string text;
            for (const std::string& item : list)
                text += (text.empty() ? "" : " ") + item;
            return text;
        }
        std::string operator()(const NamedValues& named) const
        {
            std::string text;
            for (const auto& [name, value] : named)
                text += (text.empty() ? "" : " ") + name + "=" + value;
            return text;
        }
    };
    return std::visit(Text{}, value);
}

namespace detail {

const char* expected_value(OptionKind kind)
{
    switch (kind) {
    case OptionKind::Flag: return "True or False";
    case OptionKind::Choice:
    case OptionKind::Text: return "a string";
    case OptionKind::Number: return "a number";
    case OptionKind::Count: return "a whole number";
    case OptionKind::Pair: return "(width, height)";
    case OptionKind::ByteSize: return "a size such as \"8G\" or a number of bytes";
    case OptionKind::Named: return "a dict of strings";
    case OptionKind::List: return "a list of strings";
    }
    return "";
}

void unknown_name(const std::string& name, const std::string& names, const char* what)
{
    throw UsageError("unknown " + std::string(what) + " '" + name + "' (one of: " + names + ")" +
                     did_you_mean(name, split_names(names)));
}

std::string quoted_number(double value)
{
    char text[40];
    std::snprintf(text, sizeof text, "'%.9g'", value);
    return text;
}

int64_t option_byte_size(const OptionValue& v)
{
    if (const std::string* s = std::get_if<std::string>(&v)) {
        const auto bytes = parse_byte_size(*s);
        if (!bytes)
            throw UsageError("not a size: '" + *s + "' (such as 8G or 512M)");
        return *bytes;
    }
    return option_as<int64_t>(v, OptionKind::ByteSize);
}

}  // namespace detail

}  // namespace mip
