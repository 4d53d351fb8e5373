// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Per-axis weight plans for separable resampling, built once per (size, filter,
// wrap) and applied to every row or column.
//
// Semantics of n -> m along one axis: r = n/m, kernel scale s = max(1, r), output
// pixel i has centre c_i = (i + 0.5) r. For kernel K of radius R, input pixel j
// takes w_ij = K((j + 0.5 - c_i)/s) where |j + 0.5 - c_i| < R s. Box instead takes
// the exact overlap length of [j, j+1) with [c_i - s/2, c_i + s/2). Weights are
// computed and normalised in double over all taps, then indices outside [0, n)
// are resolved by the wrap mode (black drops the tap without renormalising).

#include "mip/core/filter.h"
#include "mip/core/wrap.h"

#include <cstdint>
#include <functional>
#include <vector>

namespace mip {

// One unwrapped tap: input index j (may lie outside [0, n)) and normalised weight.
struct KernelTap {
    int64_t index;
    double weight;
};

// The normalised, unwrapped taps of output pixel i for n -> m. Zero-weight taps at
// the ends are dropped.
std::vector<KernelTap> kernel_taps(int64_t in_size, int64_t out_size, int64_t i, FilterKind filter);

// Nearest neighbour: the input pixel under c_i = (i + 0.5) r, i.e. floor(c_i).
std::vector<KernelTap> point_taps(int64_t in_size, int64_t out_size, int64_t i);

// Supersampling by N point samples per axis inside output pixel i's footprint:
// sample a at x_a = (i + (a + 0.5)/N) r, each reconstructed bilinearly (texel
// centres at j + 0.5), averaged. The mean of bilinear samples is itself a set of
// per-axis weights, so an N x N grid is exactly this plan applied separably.
std::vector<KernelTap> supersample_taps(int64_t in_size, int64_t out_size, int64_t i, int samples);

// Taps of output i, unwrapped and normalised.
using TapRule = std::function<std::vector<KernelTap>(int64_t i)>;

class AxisWeights {
public:
    // The plan for in_size -> out_size. Throws mip::UsageError for empty sizes.
    AxisWeights(int64_t in_size, int64_t out_size, FilterKind filter, WrapMode wrap);
    // The plan from any rule (point sampling, supersampling).
    AxisWeights(int64_t in_size, int64_t out_size, WrapMode wrap, const TapRule& rule);
    // The identity plan: the axis is left as it is (used for axes that do not
    // change size, e.g. the 1-wide axis at the top of a non-square pyramid).
    static AxisWeights identity(int64_t size);

    int64_t in_size() const { return m_in_size; }
    int64_t out_size() const { return m_out_size; }
    bool is_identity() const { return m_identity; }
    int max_taps() const { return m_max_taps; }

    // Taps of output i: [begin(i), end(i)) into indices() and weights().
    int64_t begin(int64_t i) const { return m_offsets[size_t(i)]; }
    int64_t end(int64_t i) const { return m_offsets[size_t(i) + 1]; }
    const int32_t* indices() const { return m_indices.data(); }
    const int64_t* offsets() const { return m_offsets.data(); }  // begin(i) == offsets()[i]
    const float* weights() const { return m_weights.data(); }
    // Per output i: indices()[begin(i)] when its taps read consecutive inputs
    // (index[begin(i) + k] == index[begin(i)] + k, as every tap away from a
    // wrapped edge does), else -1. Lets the horizontal pass step a pointer
    // instead of loading each tap's index.
    const int32_t* run_starts() const { return m_run_starts.data(); }

private:
    AxisWeights() = default;

    int64_t m_in_size = 0;
    int64_t m_out_size = 0;
    bool m_identity = false;
    int m_max_taps = 0;
    std::vector<int64_t> m_offsets;  // out_size + 1
    std::vector<int32_t> m_indices;  // resolved input index of each tap
    std::vector<float> m_weights;
    std::vector<int32_t> m_run_starts;  // out_size
    void find_runs();
};

}  // namespace mip
