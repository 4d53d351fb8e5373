// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// A tool's options from its libmip option table (mip/jobs/option_table.h):
// one CLI11 option per row, storing into the job's options as it is parsed
// (CLI11 runs the callbacks in the table's order). A value the row refuses is
// CLI11's usage error: "tool: --NAME: what is wrong (see tool --help)".

#include "mip/jobs/option_table.h"

#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace mip::cli {

template <class Job>
void add_table_options(CLI::App& app, Job& job, const std::vector<OptionRow<Job>>& table)
{
    for (const OptionRow<Job>& row : table) {
        const auto store = [&job, &row](OptionValue value) {
            try {
                set_option(job, row, value, OptionSpelling::Cli);
            } catch (const UsageError& e) {
                throw CLI::ValidationError(e.what());
            }
        };
        const std::string name(row.cli), help = option_help(row, table, OptionSpelling::Cli);
        CLI::Option* option = nullptr;
        switch (row.kind) {
        case OptionKind::Flag:
            option = app.add_flag_function(name, [store, &row](int64_t) { store(!row.cli_negates); }, help);
            break;
        case OptionKind::Choice:
        case OptionKind::Text:
        case OptionKind::ByteSize:
            option = app.add_option_function<std::string>(name, store, help);
            break;
        case OptionKind::Number:
            option = app.add_option_function<double>(name, store, help);
            break;
        case OptionKind::Count:
            option = app.add_option_function<int64_t>(name, store, help);
            break;
        case OptionKind::Named:
            // NAME VALUE, again for more: every pair at once, in order.
            option = app.add_option_function<std::vector<std::string>>(
                             name,
                             [store](const std::vector<std::string>& v) {
                                 NamedValues named;
                                 for (size_t i = 0; i + 1 < v.size(); i += 2)
                                     named.emplace_back(v[i], v[i + 1]);
                                 store(named);
                             },
                             help)
                         ->expected(2)
                         ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
            break;
        case OptionKind::List:
            // One value each time, every one at once, in order.
            option = app.add_option_function<std::vector<std::string>>(
                             name, [store](const std::vector<std::string>& v) { store(v); }, help)
                         ->expected(1)
                         ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
            break;
        case OptionKind::Pair:
            option = app.add_option_function<std::vector<int64_t>>(
                             name, [store](const std::vector<int64_t>& v) { store(std::pair(v[0], v[1])); }, help)
                         ->expected(2);
            break;
        }
        if (!row.value_name.empty())
            option->type_name(std::string(row.value_name));
    }
}

}  // namespace mip::cli
