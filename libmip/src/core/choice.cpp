// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/core/choice.h"

#include <cmath>
#include <cstdio>

namespace mip {

double psnr_of(double rmse)
{
    return rmse > 0 ? -20.0 * std::log10(rmse) : INFINITY;
}

bool ErrorTarget::met_by(double error) const
{
    if (!std::isfinite(error) || error < 0)
        return false;
    if (rmse && !(error <= *rmse))
        return false;
    // PSNR >= D exactly when RMSE <= 10^(-D/20); an RMSE of 0 meets any.
    if (psnr && !(psnr_of(error) >= *psnr))
        return false;
    return true;
}

std::string ErrorTarget::text() const
{
    char buf[96];
    std::string out;
    if (rmse) {
        std::snprintf(buf, sizeof buf, "rmse <= %g", *rmse);
        out = buf;
    }
    if (psnr) {
        std::snprintf(buf, sizeof buf, "psnr >= %g dB", *psnr);
        out += (out.empty() ? "" : " and ") + std::string(buf);
    }
    return out;
}

std::optional<size_t> cheapest_meeting(const std::vector<Candidate>& candidates, const ErrorTarget& target)
{
    std::optional<size_t> best;
    for (size_t i = 0; i < candidates.size(); ++i) {
        const Candidate& c = candidates[i];
        if (!target.met_by(c.rmse))
            continue;
        if (!best || c.ms < candidates[*best].ms || (c.ms == candidates[*best].ms && c.cost < candidates[*best].cost))
            best = i;
    }
    return best;
}

}  // namespace mip
