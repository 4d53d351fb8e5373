// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// What texstrip makes of a StripResult: the stacked image, the table, the JSON
// report and the error-versus-time chart.

#include "mip/core/choice.h"
#include "mip/core/image.h"
#include "mip/core/json.h"
#include "mip/strip/strip.h"

#include <array>
#include <optional>
#include <string>

namespace mip {

struct StripImageOptions {
    bool labels = true;        // a margin at the left with each band's name and error
    bool error_bands = false;  // |method - reference| under each method's band
};

inline constexpr int64_t strip_label_width = 176;
// The heat map's full scale: an error of this much (linear) is white.
inline constexpr double strip_error_scale = 0.5;

// The bands stacked top to bottom in method order, then the reference band;
// linear RGB. Labels are drawn with OpenImageIO's text rendering; throws
// mip::Error when no font can be found.
Image compose_strip(const StripResult& result, const StripImageOptions& options);

// The cheapest band meeting the target (mip/core/choice.h) over every measured
// row, and over each third (StripResult::part_names) by that third's error.
// No choice is named when the reference was cut short for more than this
// share of the measured pixels: the errors it ranks by are not the methods'.
constexpr double choice_capped_share = 0.01;

struct StripChoice {
    std::optional<size_t> whole;
    std::array<std::optional<size_t>, 3> parts;
    bool declined = false;  // the reference was capped for more than choice_capped_share
};
StripChoice strip_choice(const StripResult& result, const ErrorTarget& target);

// The table texstrip prints, with the choice when the target is active.
std::string strip_table(const StripResult& result, const ErrorTarget& target = {});

// The --json report (documented in man/texstrip.1), with "choice" when the
// target is active.
Json strip_json(const StripResult& result, const StripOptions& options, const ErrorTarget& target = {});

// RMSE against render time, log-log, one labelled point per method, the Pareto
// front (no other method is both faster and more accurate) joined.
std::string strip_plot_svg(const StripResult& result);

// The indices of result.bands on the Pareto front, fastest first.
std::vector<size_t> pareto_front(const StripResult& result);

}  // namespace mip
