// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// Micro-benchmarks of libmip's hot kernels (Google Benchmark): the separable
// resampler per filter and channel count, the 2:1 pyramid step, sRGB decode and
// encode, and texture lookups per method. Each reports pixels (or lookups) per
// second and the bytes it reads and writes per second, to set beside the
// machine's memory bandwidth.
//   build/bench/micro/mip_micro --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include "mip/color/color.h"
#include "mip/texture/pyramid.h"
#include "mip/resample/resample.h"
#include "mip/strip/sampler.h"

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

namespace {

mip::Image random_image(int64_t w, int64_t h, int channels)
{
    mip::Image img(w, h, channels);
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (size_t i = 0; i < img.size(); ++i)
        img.data()[i] = u(rng);
    return img;
}

// Resample 2048x2048 to 768x768 (a rational ratio), one filter and channel count.
void BM_Resample(benchmark::State& state)
{
    const auto filter = mip::filter_table[size_t(state.range(0))].kind;
    const int channels = int(state.range(1));
    const mip::Image in = random_image(2048, 2048, channels);
    const mip::AxisWeights wx(2048, 768, filter, mip::WrapMode::Clamp);
    const mip::AxisWeights wy(2048, 768, filter, mip::WrapMode::Clamp);
    mip::Image out(768, 768, channels);
    for (auto _ : state) {
        mip::resample(in.view(), out.view(), wx, wy, 1);
        benchmark::DoNotOptimize(out.data());
    }
    state.SetLabel(std::string(mip::filter_table[size_t(state.range(0))].name));
    state.SetItemsProcessed(state.iterations() * 2048 * 2048);
    state.SetBytesProcessed(state.iterations() * int64_t(in.size() + out.size()) * int64_t(sizeof(float)));
}
BENCHMARK(BM_Resample)->ArgsProduct({benchmark::CreateDenseRange(0, 8, 1), {1, 3, 4}})->Unit(benchmark::kMillisecond);

// One 2:1 pyramid step of a 4096x4096 RGBA level (box and lanczos3), 1 and 2 threads.
void BM_PyramidStep(benchmark::State& state)
{
    const mip::Image level = random_image(4096, 4096, 4);
    mip::PyramidOptions options;
    options.filter = state.range(0) ? mip::FilterKind::Lanczos3 : mip::FilterKind::Box;
    options.threads = int(state.range(1));
    for (auto _ : state)
        benchmark::DoNotOptimize(mip::next_level(level.view(), options).data());
    state.SetLabel(state.range(0) ? "lanczos3" : "box");
    state.SetItemsProcessed(state.iterations() * 4096 * 4096);
    state.SetBytesProcessed(state.iterations() * int64_t(level.size() * 5 / 4) * int64_t(sizeof(float)));
}
BENCHMARK(BM_PyramidStep)->ArgsProduct({{0, 1}, {1, 2}})->Unit(benchmark::kMillisecond);

void BM_SrgbDecode8(benchmark::State& state)
{
    const mip::ColorConfig colors;
    std::vector<unsigned char> codes(size_t(2048 * 2048 * 3));
    for (size_t i = 0; i < codes.size(); ++i)
        codes[i] = (unsigned char)(i * 37);
    mip::Image out(2048, 2048, 3);
    const mip::ColorSpace srgb = colors.resolve("srgb");
    for (auto _ : state) {
        colors.decode_codes(codes.data(), 8, out.view(), -1, srgb, 1);
        benchmark::DoNotOptimize(out.data());
    }
    state.SetItemsProcessed(state.iterations() * int64_t(codes.size()));
    state.SetBytesProcessed(state.iterations() * int64_t(codes.size() * 5));
}
BENCHMARK(BM_SrgbDecode8)->Unit(benchmark::kMillisecond);

void BM_SrgbEncode8(benchmark::State& state)
{
    const mip::ColorConfig colors;
    const mip::Image in = random_image(2048, 2048, 3);
    std::vector<unsigned char> out(in.size());
    const mip::ColorSpace srgb = colors.resolve("srgb");
    for (auto _ : state) {
        colors.encode(in.view(), -1, srgb, mip::PixelType::UInt8, out.data(), 1);
        benchmark::DoNotOptimize(out.data());
    }
    state.SetItemsProcessed(state.iterations() * int64_t(in.size()));
    state.SetBytesProcessed(state.iterations() * int64_t(in.size() * 5));
}
BENCHMARK(BM_SrgbEncode8)->Unit(benchmark::kMillisecond);

// Lookups with footprints of a receding plane: anisotropy up to ~30.
void BM_Sample(benchmark::State& state)
{
    const auto method = mip::sample_method_table[size_t(state.range(0))].method;
    static const std::vector<mip::Image> levels = mip::build_pyramid(random_image(1024, 1024, 3), {});
    const mip::MipLevels source(levels);
    std::vector<mip::Footprint> prints;
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int i = 0; i < 4096; ++i) {
        const double depth = 1.0 + 30.0 * u(rng);
        prints.push_back({u(rng), u(rng), 0.0005 * depth, 0, 0, 0.0005 * depth * depth});
    }
    float out[3];
    uint64_t fetches = 0;
    for (auto _ : state)
        for (const mip::Footprint& fp : prints) {
            mip::sample(source, method, {}, fp, out, &fetches);
            benchmark::DoNotOptimize(out[0]);
        }
    state.SetLabel(std::string(mip::sample_method_table[size_t(state.range(0))].name));
    state.SetItemsProcessed(state.iterations() * int64_t(prints.size()));
    state.counters["texels_per_lookup"] =
        double(fetches) / double(state.iterations() * prints.size());
}
BENCHMARK(BM_Sample)->DenseRange(0, int(mip::sample_method_table.size()) - 1, 1)->Unit(benchmark::kMicrosecond);

}  // namespace
