// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// bench/block/bc_vs_squish.cpp IMAGE: mipkit's BC1 and BC4 encoders against
// libsquish's BC1 fits on the image's top-left 1024x1024 (or less), one
// thread: PSNR over RGB (BC1) or green (BC4) decoded by mipkit's decoder and,
// for BC1, by OpenImageIO's DDS reader, and seconds per megapixel of encoding.
// Built and run by bench/bc_vs_squish.sh.
#include "mip/block/bc.h"
#include <OpenImageIO/imageio.h>
#include <squish.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>
#include <functional>
static float uniform[3] = {1.0f, 1.0f, 1.0f};  // squish: RGB weighed alike, as PSNR does
int main(int argc, char** argv) {
    auto in = OIIO::ImageInput::open(argv[1]);
    const auto& sp = in->spec();
    int W = std::min(sp.width, 1024) & ~3, H = std::min(sp.height, 1024) & ~3;
    std::vector<unsigned char> full(size_t(sp.width) * sp.height * 4, 255);
    in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, full.data(), 4);
    auto run = [&](const char* name, std::function<void(const uint8_t*, uint8_t*)> enc, bool one) {
        double sse = 0; int64_t n = 0;
        auto t0 = std::chrono::steady_clock::now();
        std::vector<std::vector<uint8_t>> blocks;
        std::vector<std::array<uint8_t, 64>> texels;
        for (int by = 0; by < H / 4; ++by) for (int bx = 0; bx < W / 4; ++bx) {
            std::array<uint8_t, 64> t;
            for (int i = 0; i < 16; ++i) std::memcpy(&t[4 * i], &full[(size_t(by * 4 + i / 4) * sp.width + bx * 4 + i % 4) * 4], 4);
            texels.push_back(t);
        }
        std::vector<uint8_t> out(texels.size() * 8);
        t0 = std::chrono::steady_clock::now();
        for (size_t b = 0; b < texels.size(); ++b) {
            if (one) { uint8_t v[16]; for (int i = 0; i < 16; ++i) v[i] = texels[b][4 * i + 1]; enc(v, &out[8 * b]); }
            else enc(texels[b].data(), &out[8 * b]);
        }
        double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        for (size_t b = 0; b < texels.size(); ++b) {
            uint8_t d[64];
            if (one) { mip::decode_bc4(&out[8 * b], d); for (int i = 0; i < 16; ++i) { double e = d[i] - texels[b][4 * i + 1]; sse += e * e; ++n; } }
            else { mip::decode_bc1(&out[8 * b], d); for (int i = 0; i < 16; ++i) for (int c = 0; c < 3; ++c) { double e = d[4 * i + c] - texels[b][4 * i + c]; sse += e * e; ++n; } }
        }
        double psnr = 10 * std::log10(255.0 * 255.0 / (sse / n));
        printf("%-28s %6.2f dB  %6.3f s/MP\n", name, psnr, s / (W * H / 1e6));
        if (!one) {  // the same blocks through OpenImageIO's DDS reader
            unsigned int h[31] = {};
            h[0] = 124; h[1] = 0x1 | 0x2 | 0x4 | 0x1000 | 0x80000; h[2] = H; h[3] = W; h[4] = out.size(); h[18] = 32; h[19] = 4;
            std::memcpy(&h[20], "DXT1", 4); h[26] = 0x1000;
            FILE* f = fopen("bc_vs_squish.dds", "wb"); fwrite("DDS ", 1, 4, f); fwrite(h, 4, 31, f); fwrite(out.data(), 1, out.size(), f); fclose(f);
            auto r = OIIO::ImageInput::open("bc_vs_squish.dds");
            std::vector<uint8_t> px(size_t(W) * H * 4);
            r->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, px.data());
            double s2 = 0; int64_t n2 = 0;
            for (int y = 0; y < H; ++y) for (int x = 0; x < W; ++x) for (int c = 0; c < 3; ++c) { double e = double(px[(size_t(y) * W + x) * 4 + c]) - full[(size_t(y) * sp.width + x) * 4 + c]; s2 += e * e; ++n2; }
            printf("%-28s %6.2f dB  (decoded by OpenImageIO)\n", "", 10 * std::log10(255.0 * 255.0 / (s2 / n2)));
        }
    };
    for (int e : {0, 5, 10, 25, 50, 100}) { char nm[64]; snprintf(nm, 64, "mipkit bc1 effort %d", e); run(nm, [e](const uint8_t* t, uint8_t* o) { mip::encode_bc1(t, o, e); }, false); }
    run("squish range fit", [](const uint8_t* t, uint8_t* o) { squish::Compress(t, o, squish::kDxt1 | squish::kColourRangeFit, uniform); }, false);
    run("squish cluster fit", [](const uint8_t* t, uint8_t* o) { squish::Compress(t, o, squish::kDxt1 | squish::kColourClusterFit, uniform); }, false);
    run("squish iterative cluster", [](const uint8_t* t, uint8_t* o) { squish::Compress(t, o, squish::kDxt1 | squish::kColourIterativeClusterFit, uniform); }, false);
    for (int e : {0, 50, 100}) { char nm[64]; snprintf(nm, 64, "mipkit bc4 effort %d (G)", e); run(nm, [e](const uint8_t* t, uint8_t* o) { mip::encode_bc4(t, o, e); }, true); }
}
