// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// Uses libmip as an installed library: resamples in memory and makes a
// texture file, and checks what must hold whatever the build.
// consumer INPUT.png OUTPUT.tx
#include <mip/jobs/make_texture.h>
#include <mip/resample/resample.h>

#include <cmath>
#include <cstdio>

int main(int argc, char** argv)
{
    if (argc != 3) {
        std::fprintf(stderr, "usage: consumer INPUT.png OUTPUT.tx\n");
        return 2;
    }
    // A constant image stays constant through a normalised filter.
    mip::Image flat(37, 23, 3);
    for (size_t i = 0; i < flat.size(); ++i)
        flat.data()[i] = 0.25f;
    mip::ResampleOptions options;
    options.filter = mip::FilterKind::Lanczos3;
    const mip::Image small = mip::resample(flat.view(), 11, 5, options);
    for (size_t i = 0; i < small.size(); ++i)
        if (std::fabs(small.data()[i] - 0.25f) > 1e-6f) {
            std::fprintf(stderr, "consumer: resampled value %g, not 0.25\n", double(small.data()[i]));
            return 1;
        }
    mip::MakeTextureOptions job;
    job.input = argv[1];
    job.output = argv[2];
    const mip::MakeTextureResult result = mip::make_texture(job);
    std::printf("consumer: %zu levels, level 0 %lldx%lld\n", result.level_sizes.size(),
                static_cast<long long>(result.level_sizes.front().first),
                static_cast<long long>(result.level_sizes.front().second));
    return 0;
}
