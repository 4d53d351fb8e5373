// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "options.h"

#include "mip/core/error.h"
#include "mip/core/filter.h"
#include "mip/core/nonfinite.h"
#include "mip/core/pixel_type.h"
#include "mip/core/wrap.h"
#include "mip/io/memory_cap.h"
#include "mip/jobs/resize_options.h"
#include "mip/jobs/texture_options.h"

#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <algorithm>
#include <variant>

#include <vector>

namespace nb = nanobind;

namespace mipkit {

namespace {

template <class T>
T cast(const nb::handle& value, const std::string& key, const char* expected)
{
    try {
        return nb::cast<T>(value);
    } catch (const nb::cast_error&) {
        throw mip::UsageError(key + ": expected " + expected + ", not " +
                              nb::cast<std::string>(nb::str(value.type().attr("__name__"))));
    }
}

// The Python value as the row's kind takes it.
template <class Job>
mip::OptionValue option_value(const mip::OptionRow<Job>& row, const nb::handle& v, const std::string& key)
{
    switch (row.kind) {
    case mip::OptionKind::Flag:
        return cast<bool>(v, key, "True or False");
    case mip::OptionKind::Choice:
    case mip::OptionKind::Text:
        return cast<std::string>(v, key, "a string");
    case mip::OptionKind::Number:
        return cast<double>(v, key, "a number");
    case mip::OptionKind::Count:
        return cast<int64_t>(v, key, "a whole number");
    case mip::OptionKind::Pair:
        return cast<std::pair<int64_t, int64_t>>(v, key, "(width, height)");
    case mip::OptionKind::Named: {
        if (!nb::isinstance<nb::dict>(v))
            throw mip::UsageError(key + ": expected a dict of strings, not " +
                                  nb::cast<std::string>(nb::str(v.type().attr("__name__"))));
        mip::NamedValues named;
        for (auto [name, value] : nb::borrow<nb::dict>(v))
            named.emplace_back(cast<std::string>(name, key, "string names"), cast<std::string>(value, key, "string values"));
        return named;
    }
    case mip::OptionKind::List: {
        if (nb::isinstance<nb::str>(v) || !nb::isinstance<nb::sequence>(v))
            throw mip::UsageError(key + ": expected a list of strings, not " +
                                  nb::cast<std::string>(nb::str(v.type().attr("__name__"))));
        std::vector<std::string> list;
        for (nb::handle item : nb::borrow<nb::sequence>(v))
            list.push_back(nb::isinstance<nb::str>(item) ? nb::cast<std::string>(item)
                                                         : nb::cast<std::string>(nb::str(item)));
        return list;
    }
    case mip::OptionKind::ByteSize:
        if (nb::isinstance<nb::str>(v))
            return nb::cast<std::string>(v);
        return cast<int64_t>(v, key, "a size such as \"8G\" or a number of bytes");
    }
    throw mip::UsageError(key + ": unknown kind of option");
}

// The job's options from keywords: each checked by its row and applied in
// the table's order, as the tool's flags are (mkmip's wrap before swrap and
// twrap); None leaves the default.
template <class Job>
Job options_from(const std::vector<mip::OptionRow<Job>>& table, const nb::dict& options)
{
    std::vector<std::string> names;
    for (const mip::OptionRow<Job>& row : table)
        if (!row.python.empty())
            names.emplace_back(row.python);
    for (auto [key, value] : options) {
        const std::string name = nb::cast<std::string>(key);
        if (std::find(names.begin(), names.end(), name) == names.end())
            throw mip::UsageError("unknown option '" + name + "'" + mip::did_you_mean(name, names));
    }
    Job job;
    for (const mip::OptionRow<Job>& row : table) {
        const std::string key(row.python);
        if (key.empty() || !options.contains(key.c_str()))
            continue;
        const nb::handle value = options[key.c_str()];
        if (!value.is_none())
            mip::set_option(job, row, option_value(row, value, key), mip::OptionSpelling::Python);
    }
    return job;
}

template <class Job>
nb::list rows_of(const std::vector<mip::OptionRow<Job>>& table)
{
    struct ToPython {
        nb::object operator()(bool b) const { return nb::bool_(b); }
        nb::object operator()(int64_t n) const { return nb::int_(n); }
        nb::object operator()(double d) const { return nb::float_(d); }
        nb::object operator()(const std::string& s) const { return nb::str(s.c_str()); }
        nb::object operator()(const std::pair<int64_t, int64_t>& p) const
        {
            return nb::make_tuple(p.first, p.second);
        }
        nb::object operator()(const std::vector<std::string>& list) const { return nb::cast(list); }
        nb::object operator()(const mip::NamedValues& named) const
        {
            nb::dict d;
            for (const auto& [name, value] : named)
                d[name.c_str()] = value;
            return d;
        }
    };
    static const char* kinds[] = {"flag", "choice", "text", "number", "count", "pair", "size", "named", "list"};
    const Job fresh;
    nb::list rows;
    for (const mip::OptionRow<Job>& row : table) {
        if (row.python.empty())
            continue;  // the tool's alone
        nb::dict d;
        d["name"] = std::string(row.python);
        d["flag"] = mip::option_name(row, mip::OptionSpelling::Cli);
        d["kind"] = kinds[size_t(row.kind)];
        d["negates"] = row.cli_negates;
        d["help"] = mip::option_help(row, table, mip::OptionSpelling::Python);
        d["choices"] = row.names ? nb::cast(mip::split_names(row.names())) : nb::none();
        const auto value = row.get(fresh);
        d["default"] = value ? std::visit(ToPython{}, *value) : nb::none();
        rows.append(d);
    }
    return rows;
}

}  // namespace

mip::MakeTextureOptions texture_options(const nb::dict& options)
{
    return options_from(mip::texture_option_table(), options);
}

mip::ResizeOptions resize_options(const nb::dict& options) { return options_from(mip::resize_option_table(), options); }

nb::list texture_option_rows() { return rows_of(mip::texture_option_table()); }

nb::list resize_option_rows() { return rows_of(mip::resize_option_table()); }

}  // namespace mipkit
