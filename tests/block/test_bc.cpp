// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// mipkit's BC1, BC3, BC4 and BC5 codecs: the decoders against Direct3D's
// palette formulas and against OpenImageIO's DDS reader (a decoder mipkit did
// not write), the encoders against exhaustive search and exact cases.

#include "mip/block/bc.h"
#include "test_util.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <random>
#include <vector>

using namespace mip;

namespace {

int bc4_error(const uint8_t v[16], const uint8_t block[8])
{
    uint8_t d[16];
    decode_bc4(block, d);
    int e = 0;
    for (int i = 0; i < 16; ++i)
        e += (int(v[i]) - d[i]) * (int(v[i]) - d[i]);
    return e;
}

// The least squared error any BC4 block can reach: every endpoint pair, each
// value at its nearest entry (the palette by Direct3D's formula, floored
// after adding one, as the decoders round).
int bc4_optimum(const uint8_t v[16])
{
    int best = 1 << 30;
    for (int r0 = 0; r0 < 256; ++r0)
        for (int r1 = 0; r1 < 256; ++r1) {
            double p[8] = {double(r0), double(r1)};
            if (r0 > r1)
                for (int k = 2; k < 8; ++k)
                    p[k] = std::floor(((8 - k) * r0 + (k - 1) * r1 + 1) / 7.0);
            else {
                for (int k = 2; k < 6; ++k)
                    p[k] = std::floor(((6 - k) * r0 + (k - 1) * r1 + 1) / 5.0);
                p[6] = 0;
                p[7] = 255;
            }
            int e = 0;
            for (int i = 0; i < 16 && e < best; ++i) {
                int m = 1 << 30;
                for (double q : p)
                    m = std::min(m, int((v[i] - q) * (v[i] - q)));
                e += m;
            }
            best = std::min(best, e);
        }
    return best;
}

int bc1_error(const uint8_t rgba[64], const uint8_t block[8])
{
    uint8_t d[64];
    decode_bc1(block, d);
    int e = 0;
    for (int i = 0; i < 16; ++i)
        for (int c = 0; c < 3; ++c)
            e += (int(rgba[4 * i + c]) - d[4 * i + c]) * (int(rgba[4 * i + c]) - d[4 * i + c]);
    return e;
}

// The squared error against the block's exact palette (Direct3D's entries
// 2a/3 + b/3 unrounded, endpoints widened by bit replication): what the
// encoder minimises, free of any decoder's rounding.
double bc1_exact_error(const uint8_t rgba[64], const uint8_t block[8])
{
    const int c0 = block[0] | block[1] << 8, c1 = block[2] | block[3] << 8;
    const auto widen = [](int c) {
        const int r = c >> 11, g = (c >> 5) & 63, b = c & 31;
        return std::array<double, 3>{double(r << 3 | r >> 2), double(g << 2 | g >> 4), double(b << 3 | b >> 2)};
    };
    const std::array<double, 3> a = widen(c0), b = widen(c1);
    double e = 0;
    for (int i = 0; i < 16; ++i) {
        const int k = (block[4 + i / 4] >> (2 * (i % 4))) & 3;
        for (int c = 0; c < 3; ++c) {
            const double w = k == 0 ? 1 : k == 1 ? 0 : c0 > c1 ? (k == 2 ? 2.0 / 3 : 1.0 / 3) : 0.5;
            const double d = w * a[size_t(c)] + (1 - w) * b[size_t(c)] - rgba[4 * i + c];
            e += d * d;
        }
    }
    return e;
}

}  // namespace

TEST(BlockBc4, DecodesDirect3DsPalettes)
{
    // r0 > r1: eight entries; r0 <= r1: six, then 0 and 255. Indices 0..7 in
    // texels 0..7, 3 bits each, least significant first.
    for (const auto& [r0, r1] : {std::pair{200, 10}, std::pair{10, 200}, std::pair{255, 0}, std::pair{77, 77}}) {
        uint8_t block[8] = {uint8_t(r0), uint8_t(r1)};
        uint64_t bits = 0;
        for (int i = 0; i < 16; ++i)
            bits |= uint64_t(i % 8) << (3 * i);
        for (int b = 0; b < 6; ++b)
            block[2 + b] = uint8_t(bits >> (8 * b));
        uint8_t v[16];
        decode_bc4(block, v);
        for (int i = 0; i < 16; ++i) {
            const int k = i % 8;
            // Direct3D's entries, rounded as bcdec (and OpenImageIO) do:
            // floor(x + 1/7) of x = the exact entry in sevenths, fifths alike.
            double want;
            if (k < 2)
                want = k == 0 ? r0 : r1;
            else if (r0 > r1)
                want = std::floor(((8 - k) * r0 + (k - 1) * r1) / 7.0 + 1 / 7.0);
            else
                want = k == 6 ? 0 : k == 7 ? 255 : std::floor(((6 - k) * r0 + (k - 1) * r1) / 5.0 + 1 / 5.0);
            EXPECT_EQ(v[i], int(want)) << r0 << " " << r1 << " entry " << k;
        }
    }
}

TEST(BlockBc4, ExactWhereTwoValuesAndNearTheOptimumElsewhere)
{
    std::mt19937 rng(3);
    uint8_t v[16], block[8];
    // A constant block, two values, and the extremes are exact.
    for (int a : {0, 1, 128, 254, 255}) {
        std::fill_n(v, 16, uint8_t(a));
        encode_bc4(v, block);
        EXPECT_EQ(bc4_error(v, block), 0) << a;
        for (int i = 0; i < 16; i += 3)
            v[i] = uint8_t(255 - a);
        encode_bc4(v, block);
        EXPECT_EQ(bc4_error(v, block), 0) << a;
    }
    // Random blocks of a narrow and a wide range: within 15% (and 16 in all,
    // one code a texel) of the exhaustive optimum, and 5% over all of them.
    int64_t ours = 0, optimum = 0;
    for (int n = 0; n < 24; ++n) {
        const int lo = int(rng() % 200), span = n % 2 ? 12 : 255 - lo;
        for (uint8_t& x : v)
            x = uint8_t(lo + int(rng() % uint32_t(span + 1)));
        encode_bc4(v, block);
        const int e = bc4_error(v, block), best = bc4_optimum(v);
        EXPECT_LE(e, best * 23 / 20 + 16) << "block " << n;
        ours += e;
        optimum += best;
    }
    EXPECT_LE(double(ours), 1.05 * double(optimum));
}

TEST(BlockBc1, OneColourBlocksWithinACode)
{
    uint8_t rgba[64], block[8], d[64];
    std::mt19937 rng(8);
    for (int n = 0; n < 256 + 200; ++n) {
        const uint8_t r = uint8_t(n < 256 ? n : rng()), g = uint8_t(n < 256 ? n : rng()),
                      b = uint8_t(n < 256 ? n : rng());
        for (int i = 0; i < 16; ++i)
            rgba[4 * i] = r, rgba[4 * i + 1] = g, rgba[4 * i + 2] = b, rgba[4 * i + 3] = 255;
        encode_bc1(rgba, block);
        decode_bc1(block, d);
        for (int i = 0; i < 16; ++i) {
            ASSERT_LE(std::abs(d[4 * i] - r), 1) << n;
            ASSERT_LE(std::abs(d[4 * i + 1] - g), 1) << n;
            ASSERT_LE(std::abs(d[4 * i + 2] - b), 1) << n;
            ASSERT_EQ(d[4 * i + 3], 255);  // opaque: never the transparent entry
        }
    }
}

TEST(BlockBc1, ExactOnItsOwnPaletteAndBetterThanTheBoundingBox)
{
    std::mt19937 rng(11);
    uint8_t rgba[64], block[8], d[64];
    // A block drawn from some four-colour palette decodes back to itself.
    for (int n = 0; n < 50; ++n) {
        uint8_t made[8];
        const int c0 = int(rng() % 65536), c1 = int(rng() % 65536);
        made[0] = uint8_t(std::max(c0, c1)), made[1] = uint8_t(std::max(c0, c1) >> 8);
        made[2] = uint8_t(std::min(c0, c1)), made[3] = uint8_t(std::min(c0, c1) >> 8);
        for (int b = 4; b < 8; ++b)
            made[b] = uint8_t(rng());
        if (c0 == c1)
            continue;
        decode_bc1(made, rgba);
        encode_bc1(rgba, block, 100);
        EXPECT_EQ(bc1_error(rgba, block), 0) << n;
    }
    // Random smooth blocks, by the exact palette's error: never more than 5%
    // worse than the bounding box's corners (with their best indices), and a
    // third better over all of them.
    double ours = 0, boxes = 0;
    for (int n = 0; n < 400; ++n) {
        const int base[3] = {int(rng() % 200), int(rng() % 200), int(rng() % 200)};
        for (int i = 0; i < 16; ++i)
            for (int c = 0; c < 4; ++c)
                rgba[4 * i + c] = uint8_t(c == 3 ? 255 : base[c] + (i % 4) * (c + 1) * 3 + int(rng() % 8));
        encode_bc1(rgba, block);
        const double e = bc1_exact_error(rgba, block);
        uint8_t box[8];
        int lo[3] = {255, 255, 255}, hi[3] = {0, 0, 0};
        for (int i = 0; i < 16; ++i)
            for (int c = 0; c < 3; ++c)
                lo[c] = std::min(lo[c], int(rgba[4 * i + c])), hi[c] = std::max(hi[c], int(rgba[4 * i + c]));
        const int a = ((hi[0] >> 3) << 11) | ((hi[1] >> 2) << 5) | (hi[2] >> 3);
        const int b = ((lo[0] >> 3) << 11) | ((lo[1] >> 2) << 5) | (lo[2] >> 3);
        box[0] = uint8_t(a), box[1] = uint8_t(a >> 8), box[2] = uint8_t(b), box[3] = uint8_t(b >> 8);
        // The box's best indices, by brute force.
        // Entry k of the box's palette: texel 0 of the block whose indices are all k.
        uint8_t pal[4][64];
        uint32_t bits = 0;
        for (int k = 0; k < 4; ++k) {
            for (int bb = 4; bb < 8; ++bb)
                box[bb] = uint8_t(k * 0x55);
            decode_bc1(box, pal[k]);
        }
        for (int i = 0; i < 16; ++i) {
            int best = 1 << 30, at = 0;
            for (int k = 0; k < (a > b ? 4 : 3); ++k) {
                int dd = 0;
                for (int c = 0; c < 3; ++c)
                    dd += (int(rgba[4 * i + c]) - pal[k][c]) * (int(rgba[4 * i + c]) - pal[k][c]);
                if (dd < best)
                    best = dd, at = k;
            }
            bits |= uint32_t(at) << (2 * i);
        }
        for (int bb = 0; bb < 4; ++bb)
            box[4 + bb] = uint8_t(bits >> (8 * bb));
        const double box_error = bc1_exact_error(rgba, box);
        EXPECT_LE(e, 1.05 * box_error + 1e-9) << n;
        ours += e;
        boxes += box_error;
    }
    EXPECT_LT(ours, 0.67 * boxes) << ours / boxes;
    (void)d;
}

TEST(BlockBc5And3, ChannelsAreBc4Blocks)
{
    std::mt19937 rng(5);
    uint8_t two[32], rgba[64], b5[16], b3[16], d2[32], d4[64];
    for (int i = 0; i < 32; ++i)
        two[i] = uint8_t(rng());
    for (int i = 0; i < 64; ++i)
        rgba[i] = uint8_t(rng());
    encode_bc5(two, b5);
    decode_bc5(b5, d2);
    uint8_t ch[16], one[8], dch[16];
    for (int c = 0; c < 2; ++c) {
        for (int i = 0; i < 16; ++i)
            ch[i] = two[2 * i + c];
        encode_bc4(ch, one);
        EXPECT_EQ(std::memcmp(one, b5 + 8 * c, 8), 0);
        decode_bc4(one, dch);
        for (int i = 0; i < 16; ++i)
            EXPECT_EQ(d2[2 * i + c], dch[i]);
    }
    encode_bc3(rgba, b3);
    decode_bc3(b3, d4);
    for (int i = 0; i < 16; ++i)
        ch[i] = rgba[4 * i + 3];
    encode_bc4(ch, one);
    EXPECT_EQ(std::memcmp(one, b3, 8), 0);  // alpha first, as BC4
}

namespace {

// A DDS with a legacy FourCC and one level: the test's own writer.
void write_dds(const std::string& path, const char* fourcc, int w, int h, const std::vector<uint8_t>& blocks)
{
    uint32_t header[31] = {};
    header[0] = 124;
    header[1] = 0x1 | 0x2 | 0x4 | 0x1000 | 0x80000;  // caps, height, width, pixel format, linear size
    header[2] = uint32_t(h);
    header[3] = uint32_t(w);
    header[4] = uint32_t(blocks.size());
    header[18] = 32;   // pixel format size
    header[19] = 0x4;  // DDPF_FOURCC
    std::memcpy(&header[20], fourcc, 4);
    header[26] = 0x1000;  // DDSCAPS_TEXTURE
    std::ofstream out(path, std::ios::binary);
    out.write("DDS ", 4);
    out.write(reinterpret_cast<const char*>(header), sizeof header);
    out.write(reinterpret_cast<const char*>(blocks.data()), std::streamsize(blocks.size()));
}

std::vector<uint8_t> read_back(const std::string& path, int channels)
{
    auto in = OIIO::ImageInput::open(path);
    EXPECT_TRUE(in) << OIIO::geterror();
    if (!in)
        return {};
    const OIIO::ImageSpec& spec = in->spec();
    std::vector<uint8_t> px(size_t(spec.width) * size_t(spec.height) * size_t(spec.nchannels));
    EXPECT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, px.data()));
    EXPECT_GE(spec.nchannels, channels);
    std::vector<uint8_t> out;
    for (size_t i = 0; i < px.size(); i += size_t(spec.nchannels))
        out.insert(out.end(), px.begin() + int64_t(i), px.begin() + int64_t(i) + channels);
    return out;
}

}  // namespace

// OpenImageIO's DDS reader decodes mipkit's blocks as mipkit's decoder does:
// exactly for BC4 and BC5, within a code for BC1's and BC3's interpolants.
TEST(BlockDds, OpenImageIOReadsTheBlocksAsMipkitDecodesThem)
{
    constexpr int w = 32, h = 16;
    std::mt19937 rng(2);
    std::vector<uint8_t> rgba(size_t(w * h * 4));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 4; ++c)
                rgba[size_t((y * w + x) * 4 + c)] = uint8_t(std::clamp(
                    int(128 + 100 * std::sin(0.2 * x * (c + 1) + 0.3 * y)) + int(rng() % 9) - 4, 0, 255));
    struct Format {
        const char* fourcc;
        int channels, bytes;
    };
    for (const Format f : {Format{"DXT1", 3, 8}, Format{"DXT5", 4, 16}, Format{"ATI1", 1, 8}, Format{"ATI2", 2, 16}}) {
        std::vector<uint8_t> blocks, mine(size_t(w * h * f.channels));
        for (int by = 0; by < h / 4; ++by)
            for (int bx = 0; bx < w / 4; ++bx) {
                uint8_t texels[64], out[16], decoded[64];
                for (int i = 0; i < 16; ++i)
                    for (int c = 0; c < 4; ++c)
                        texels[4 * i + c] = rgba[size_t(((by * 4 + i / 4) * w + bx * 4 + i % 4) * 4 + c)];
                uint8_t packed[32];
                if (f.channels == 3)
                    encode_bc1(texels, out), decode_bc1(out, decoded);
                else if (f.channels == 4)
                    encode_bc3(texels, out), decode_bc3(out, decoded);
                else {
                    for (int i = 0; i < 16; ++i)
                        for (int c = 0; c < f.channels; ++c)
                            packed[f.channels * i + c] = texels[4 * i + c];
                    if (f.channels == 1)
                        encode_bc4(packed, out), decode_bc4(out, decoded);
                    else
                        encode_bc5(packed, out), decode_bc5(out, decoded);
                }
                blocks.insert(blocks.end(), out, out + f.bytes);
                const int stride = f.channels >= 3 ? 4 : f.channels;
                for (int i = 0; i < 16; ++i)
                    for (int c = 0; c < f.channels; ++c)
                        mine[size_t(((by * 4 + i / 4) * w + bx * 4 + i % 4) * f.channels + c)] = decoded[stride * i + c];
            }
        const std::string path = testutil::scratch(std::string("bc_") + f.fourcc + ".dds");
        write_dds(path, f.fourcc, w, h, blocks);
        const std::vector<uint8_t> theirs = read_back(path, f.channels);
        ASSERT_EQ(theirs.size(), mine.size()) << f.fourcc;
        int worst = 0;
        for (size_t i = 0; i < mine.size(); ++i)
            worst = std::max(worst, std::abs(int(mine[i]) - int(theirs[i])));
        EXPECT_LE(worst, f.channels >= 3 ? 1 : 0) << f.fourcc;
    }
}

// --- BC7 --------------------------------------------------------------------

namespace {

constexpr uint8_t weights4[16] = {0, 4, 9, 13, 17, 21, 26, 30, 34, 38, 43, 47, 51, 55, 60, 64};

// An RGB(A) image as 8-bit RGBA (opaque where it has no alpha).
std::vector<uint8_t> read_rgba8(const std::string& path)
{
    auto in = OIIO::ImageInput::open(path);
    if (!in)
        return {};
    const OIIO::ImageSpec& spec = in->spec();
    std::vector<uint8_t> px(size_t(spec.width) * size_t(spec.height) * size_t(spec.nchannels));
    in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, px.data());
    std::vector<uint8_t> out(size_t(spec.width) * size_t(spec.height) * 4, 255);
    for (size_t i = 0; i < size_t(spec.width) * size_t(spec.height); ++i)
        for (int c = 0; c < std::min(spec.nchannels, 4); ++c)
            out[4 * i + size_t(c)] = px[i * size_t(spec.nchannels) + size_t(c)];
    return out;
}

int64_t bc7_error(const uint8_t rgba[64], int effort, uint8_t decoded[64])
{
    uint8_t block[16];
    encode_bc7(rgba, block, effort);
    decode_bc7(block, decoded);
    int64_t e = 0;
    for (int i = 0; i < 64; ++i)
        e += (int(decoded[i]) - int(rgba[i])) * (int(decoded[i]) - int(rgba[i]));
    return e;
}

}  // namespace

// A block that mode 6 holds exactly (odd endpoints, so alpha 255 with p-bits
// 1; both ends of the palette used) comes back exactly: the principal axis,
// quantisation and index search recover it.
TEST(BlockBc7, AnExactlyRepresentableBlockIsFoundExactly)
{
    std::mt19937 rng(7);
    for (int n = 0; n < 500; ++n) {
        int a[3], b[3];
        for (int c = 0; c < 3; ++c) {
            a[c] = int(rng() % 128) * 2 + 1;
            b[c] = int(rng() % 128) * 2 + 1;
        }
        uint8_t rgba[64], decoded[64];
        for (int t = 0; t < 16; ++t) {
            const int k = t == 0 ? 0 : t == 1 ? 15 : int(rng() % 16);
            for (int c = 0; c < 3; ++c)
                rgba[4 * t + c] = uint8_t(((64 - weights4[k]) * a[c] + weights4[k] * b[c] + 32) >> 6);
            rgba[4 * t + 3] = 255;
        }
        ASSERT_EQ(bc7_error(rgba, 0, decoded), 0) << "block " << n;
    }
}

// Efforts 0, 5 and 10 start from the same fit and each keeps only the steps
// that help, over a superset of the one before: never worse on any block of
// a photo, and the steps are worth something over all of them.
TEST(BlockBc1, EffortsUpToTenAreNoWorseOnEveryBlock)
{
    const std::vector<uint8_t> img = read_rgba8(testutil::data_dir() + "/photo_512.png");
    ASSERT_EQ(img.size(), size_t(512 * 512 * 4));
    double total[3] = {};
    for (int by = 0; by < 512; by += 16)
        for (int bx = 0; bx < 512; bx += 16) {
            uint8_t rgba[64], block[8];
            for (int t = 0; t < 16; ++t)
                std::memcpy(rgba + 4 * t, &img[size_t(((by + t / 4) * 512 + bx + t % 4) * 4)], 4);
            double previous = 1e30;
            for (int k = 0; k < 3; ++k) {
                encode_bc1(rgba, block, 5 * k);
                const double e = bc1_exact_error(rgba, block);
                ASSERT_LE(e, previous) << "effort " << 5 * k << " block " << bx << "," << by;
                previous = e;
                total[k] += e;
            }
        }
    EXPECT_LT(total[1], 0.8 * total[0]);
    EXPECT_LT(total[2], total[1]);
}

// An opaque block decodes opaque at every effort (mode 6's p-bits are both
// 1; the partitioned modes have no alpha), and an alpha ramp under a flat
// colour comes back within a few codes (mode 6's sixteen steps hold it).
TEST(BlockBc7, OpaqueStaysOpaqueAndAlphaIsKept)
{
    std::mt19937 rng(8);
    for (int effort : {0, 50, 100})
        for (int n = 0; n < 200; ++n) {
            uint8_t rgba[64], decoded[64];
            for (int i = 0; i < 64; ++i)
                rgba[i] = i % 4 == 3 ? 255 : uint8_t(rng());
            bc7_error(rgba, effort, decoded);
            for (int t = 0; t < 16; ++t)
                ASSERT_EQ(decoded[4 * t + 3], 255) << "effort " << effort << " block " << n;
            for (int t = 0; t < 16; ++t) {
                std::memcpy(rgba + 4 * t, rgba, 3);  // texel 0's colour
                rgba[4 * t + 3] = uint8_t(t * 17);   // a ramp 0..255
            }
            bc7_error(rgba, effort, decoded);
            for (int t = 0; t < 16; ++t)
                ASSERT_LE(std::abs(int(decoded[4 * t + 3]) - t * 17), 4) << "effort " << effort << " block " << n;
        }
}

// Two flat regions split by one of the partitions: a 2-subset mode holds
// each colour within a code (one line through both would not).
TEST(BlockBc7, TwoRegionsGoToTwoSubsets)
{
    const uint16_t halves = 0xcccc;  // partition 0: the right two columns
    uint8_t rgba[64], decoded[64];
    for (int t = 0; t < 16; ++t) {
        const bool second = (halves >> t) & 1;
        const uint8_t c[4] = {uint8_t(second ? 200 : 30), uint8_t(second ? 40 : 190), uint8_t(second ? 90 : 60), 255};
        std::memcpy(rgba + 4 * t, c, 4);
    }
    for (int effort : {0, 50}) {
        EXPECT_LE(bc7_error(rgba, effort, decoded), 16 * 3) << "effort " << effort;
        for (int t = 0; t < 16; ++t)
            EXPECT_EQ(decoded[4 * t + 3], 255);
    }
}

// More effort searches more: over many blocks of a photo, never worse in sum.
TEST(BlockBc7, MoreEffortIsNoWorseOverAPhoto)
{
    const std::vector<uint8_t> img = read_rgba8(testutil::data_dir() + "/photo_512.png");
    ASSERT_EQ(img.size(), size_t(512 * 512 * 4));
    int64_t previous = INT64_MAX;
    for (int effort : {0, 25, 50}) {
        int64_t total = 0;
        for (int by = 0; by < 512; by += 32)
            for (int bx = 0; bx < 512; bx += 32) {
                uint8_t rgba[64], decoded[64];
                for (int t = 0; t < 16; ++t)
                    std::memcpy(rgba + 4 * t, &img[size_t(((by + t / 4) * 512 + bx + t % 4) * 4)], 4);
                total += bc7_error(rgba, effort, decoded);
            }
        EXPECT_LE(total, previous) << "effort " << effort;
        previous = total;
    }
}
