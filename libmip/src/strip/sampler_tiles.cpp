// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// sample() over a file's tiles: in mip_strip, beside TileCache (OpenImageIO).
#include "strip/sampler_kernel.h"
#include "mip/strip/sampler.h"
#include "mip/strip/tile_cache.h"

namespace mip {

void sample(const TileCache& source, SampleMethod method, const SamplerOptions& options, const Footprint& fp,
            float* out, uint64_t* fetches)
{
    detail::sample_any(source, method, options, fp, out, fetches);
}

void sample_points(const TileCache& source, std::span<const PixelPoint> points, const SamplerOptions& options,
                   const Footprint& fp, float* out, uint64_t* fetches)
{
    detail::sample_points_any(source, points, options, fp, out, fetches);
}

}  // namespace mip
