// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/jobs/resize_options.h"

#include "jobs/option_values.h"
#include "mip/core/filter.h"
#include "mip/core/wrap.h"
#include "mip/io/image_io.h"
#include "mip/io/memory_cap.h"

namespace mip {

namespace {

using O = ResizeOptions;
using namespace detail;  // option_values.h: what the rows share
constexpr auto unset_value = unset<O>;

std::string filter_help()
{
    return "Filter (default lanczos3):" + filter_list_text() +
           "\n  point: nearest neighbour, the input pixel under each output centre";
}

std::string method_list() { return resample_method_names(); }
std::string wrap_list() { return wrap_names(); }
std::string type_list() { return pixel_type_names(); }

// How each output pixel is made: a filter, point sampling or supersampling.
void add_method(std::vector<ResizeOption>& t)
{
    t.push_back({"filter", "--filter", OptionKind::Choice, false, "", filter_help(), method_list,
                 [](O& o, const V& v) {
                     const std::string name = option_text(v);
                     if (!set_resample_method(o.resample, name, 0))
                         detail::unknown_name(name, resample_method_names(), "filter");
                 },
                 [](const O& o) {
                     switch (o.resample.method) {
                     case ResampleMethod::Filter: return Got(std::string(to_string(o.resample.filter)));
                     case ResampleMethod::Point: return Got(std::string("point"));
                     case ResampleMethod::Supersample: break;
                     }
                     return Got();
                 },
                 no_problem<O>, nullptr});
    t.push_back({"supersample", "--supersample", OptionKind::Count, false, "N",
                 "Instead of a filter: the mean of NxN bilinear point samples inside each output pixel", nullptr,
                 [](O& o, const V& v) {
                     o.resample.method = ResampleMethod::Supersample;
                     o.resample.samples = narrow_count(detail::option_as<int64_t>(v, OptionKind::Count));
                 },
                 [](const O& o) {
                     return o.resample.method == ResampleMethod::Supersample ? Got(int64_t(o.resample.samples)) : Got();
                 },
                 [](const O& o) {
                     return o.resample.method == ResampleMethod::Supersample && o.resample.samples <= 0
                                ? quoted_number(o.resample.samples) + " is not a positive number"
                                : std::string();
                 },
                 nullptr});
    t.push_back({"wrap", "--wrap", OptionKind::Choice, false, "", "Edges: " + wrap_names() + " (default clamp)",
                 wrap_list,
                 [](O& o, const V& v) {
                     o.resample.wrap_x = o.resample.wrap_y = option_named(parse_wrap, v, wrap_names(), "wrap mode");
                 },
                 [](const O& o) {
                     return o.resample.wrap_x == o.resample.wrap_y ? Got(std::string(to_string(o.resample.wrap_x)))
                                                                   : Got();
                 },
                 no_problem<O>, nullptr});
}

void add_colour(std::vector<ResizeOption>& t)
{
    t.push_back(text_row<O, &O::colorspace>("colorspace", "--colorspace", detail::colorspace_help()));
    t.push_back(text_row<O, &O::colorconfig>("colorconfig", "--colorconfig",
                                             "OpenColorIO config file (default: $OCIO, else built-in)"));
}

// The output file's: the tool's alone.
void add_output(std::vector<ResizeOption>& t)
{
    t.push_back({"", "-d,--data-type", OptionKind::Choice, false, "",
                 "Output data type: " + pixel_type_names() + " (default: the input's, if the format stores it)",
                 type_list,
                 [](O& o, const V& v) {
                     o.data_type = option_named(parse_pixel_type, v, pixel_type_names(), "data type");
                 },
                 [](const O& o) { return o.data_type ? Got(std::string(to_string(*o.data_type))) : Got(); },
                 no_problem<O>, nullptr});
    t.push_back(text_row<O, &O::format>("", "--format",
                                        "Output format: " + output_format_names() +
                                            " (default: from the output's extension; required for -o -)"));
    t.push_back(text_row<O, &O::compression>(
        "", "--compression", "TIFF or OpenEXR compression, e.g. none, zip, lzw, piz (default: the format's own, zip)"));
}

void add_running(std::vector<ResizeOption>& t)
{
    t.push_back(detail::threads_row<O>([](auto& o) -> auto& { return o.resample.threads; },
                                       "Threads, 0 = all cores (default 0)"));
    t.push_back(detail::memory_cap_row<O, &O::max_memory>());
}

}  // namespace

const std::vector<ResizeOption>& resize_option_table()
{
    static const std::vector<ResizeOption> table = detail::table_of<O>({add_method, add_colour, add_output, add_running});
    return table;
}

const ResizeOption* find_resize_option(std::string_view name) { return find_option(resize_option_table(), name); }

}  // namespace mip
