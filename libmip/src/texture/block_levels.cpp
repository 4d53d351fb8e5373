// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "texture/block_levels.h"

#include "core/temp_file.h"
#include "mip/core/error.h"

#include <Imath/half.h>

#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace mip::detail {

namespace {

// Where each of the format's channels comes from: a texture channel, or -1
// for opaque alpha (255).
std::array<int, 4> channel_sources(BlockFormat format, int channels, int alpha)
{
    if (info(format).channels == 1)
        return {0, -1, -1, -1};
    if (info(format).channels == 2)
        return {0, 1, -1, -1};
    const bool grey = channels - (alpha >= 0) == 1;
    const int a = alpha >= 0 ? alpha : -1;
    return grey ? std::array<int, 4>{0, 0, 0, a} : std::array<int, 4>{0, 1, 2, a};
}

}  // namespace

std::string block_channels_problem(BlockFormat format, int channels, int alpha, bool normal_map)
{
    const std::string name(to_string(format));
    const std::string has = "this texture has " + std::to_string(channels);
    switch (info(format).channels) {
    case 1:
        return channels == 1 ? "" : name + " stores one channel; " + has;
    case 2:
        if (channels == 2 || (channels == 3 && normal_map))
            return "";
        return name + " stores two channels (or a normal map's x and y); " + has;
    default:
        if (channels > 4 || (channels - (alpha >= 0)) == 2)
            return name + " stores grey or RGB, with alpha or not; " + has;
        if (alpha >= 0 && alpha != channels - 1)
            return name + ": the alpha channel must be the last";
        if (alpha >= 0 && format == BlockFormat::BC1)
            return "bc1 keeps no alpha, and this texture has one (bc3 keeps it; --opaque-detect drops an opaque one)";
        if (alpha >= 0 && info(format).channels == 3)
            return name + " keeps no alpha, and this texture has one (--opaque-detect drops an opaque one)";
        return "";
    }
}

BlockLevels::BlockLevels(const ContainerOptions& o, const std::string& shown_path)
    : m_format(*o.block_format), m_effort(o.block_effort), m_channels(o.channels), m_alpha(o.alpha_channel),
      m_tile_width(o.tile_width), m_srgb(o.srgb && info(*o.block_format).colour), m_target(o.block_target_psnr),
      m_coverage(o.coverage_threshold),
      m_linear(o.code_to_linear)
{
    MIP_ASSERT(int(info(o.data_type).bytes) == info(m_format).value_bytes);
    if (std::string problem = block_tile_problem(m_format, o.tile_width, o.tile_height); !problem.empty())
        throw UsageError(shown_path + ": " + problem);
    if (std::string problem = block_channels_problem(m_format, o.channels, o.alpha_channel, o.normal_map);
        !problem.empty())
        throw Error(shown_path + ": " + problem);
}

// The tile's texels (job.cols x job.rows) in the format's channels, each of
// the format's value_bytes (the tile's values are the same size).
void BlockLevels::to_block_texels(const TileJob& job, uint8_t* out) const
{
    const std::array<int, 4> from = channel_sources(m_format, m_channels, m_alpha);
    const int n = info(m_format).channels, vb = info(m_format).value_bytes;
    for (int64_t y = 0; y < job.rows; ++y) {
        const uint8_t* row = job.pixels.data() + size_t(y * m_tile_width * m_channels * vb);
        for (int64_t x = 0; x < job.cols; ++x, out += n * vb)
            for (int c = 0; c < n; ++c) {
                if (from[size_t(c)] < 0)
                    out[c] = 255;  // opaque alpha (8-bit formats only)
                else
                    std::memcpy(out + c * vb, row + (x * m_channels + from[size_t(c)]) * vb, size_t(vb));
            }
    }
}

namespace {

float half_value(const uint8_t* p)
{
    uint16_t bits;
    std::memcpy(&bits, p, 2);
    half h;
    h.setBits(bits);
    return float(h);
}

}  // namespace

// The squared error of the decoded blocks, in codes and in linear light, over
// the channels the texture gives (not an opaque alpha it lacks). Half values
// are linear already; their "codes" are 255 to 1.0, so that the PSNR of a
// half format is against a peak of 1.0 in linear light.
void BlockLevels::measure(TileJob& job, const uint8_t* texels, const uint8_t* blocks) const
{
    const std::array<int, 4> from = channel_sources(m_format, m_channels, m_alpha);
    const int n = info(m_format).channels, vb = info(m_format).value_bytes;
    const size_t count = size_t(job.cols * job.rows) * size_t(n);
    thread_local std::vector<uint8_t> decoded;
    decoded.resize(count * size_t(vb));
    decode_blocks(m_format, blocks, job.cols, job.rows, job.cols * n, decoded.data(), m_srgb);
    double codes = 0, linear = 0;
    for (size_t i = 0; i < count; ++i) {
        const int c = int(i % size_t(n));
        if (from[size_t(c)] < 0)
            continue;
        if (vb == 2) {
            const double l = double(half_value(&decoded[2 * i])) - double(half_value(&texels[2 * i]));
            codes += 255.0 * 255.0 * l * l;
            linear += l * l;
            continue;
        }
        const bool alpha = from[size_t(c)] == m_alpha && n == 4 && c == 3;
        const double d = double(decoded[i]) - double(texels[i]);
        const double l = alpha ? d / 255.0 : double(m_linear[decoded[i]]) - double(m_linear[texels[i]]);
        codes += d * d;
        linear += l * l;
    }
    job.measured[0] = codes;
    job.measured[1] = linear;
    // Alpha-tested coverage: texels whose alpha passes the threshold, before
    // the blocks and after them.
    if (m_coverage > 0 && n == 4 && from[3] >= 0) {
        const int threshold = int(std::ceil(m_coverage * 255.0f - 1e-4f));
        double before = 0, after = 0;
        for (size_t i = 3; i < count; i += 4) {
            before += texels[i] >= threshold;
            after += decoded[i] >= threshold;
        }
        job.measured[4] = before;
        job.measured[5] = after;
    }
}

int BlockLevels::counted_channels() const
{
    const std::array<int, 4> from = channel_sources(m_format, m_channels, m_alpha);
    int counted = 0;
    for (int c = 0; c < info(m_format).channels; ++c)
        counted += from[size_t(c)] >= 0;
    return counted;
}

TileCodec BlockLevels::codec()
{
    TileCodec c;
    c.compress = [this](TileJob& job) {
        const auto start = std::chrono::steady_clock::now();
        const int n = info(m_format).channels;
        thread_local std::vector<uint8_t> texels;
        texels.resize(size_t(job.cols * job.rows) * size_t(n * info(m_format).value_bytes));
        to_block_texels(job, texels.data());
        job.compressed.resize(size_t(block_level_bytes(m_format, job.cols, job.rows)));
        // With a target, the ladder's efforts in turn until the tile's blocks
        // reach it (every tile does, so its level does), else the last.
        const double values = double(job.cols * job.rows) * counted_channels();
        for (const int effort : m_target > 0 ? target_ladder : std::vector<int>{m_effort}) {
            encode_blocks(m_format, texels.data(), job.cols, job.rows, job.cols * n, effort,
                          job.compressed.data(), m_srgb);
            measure(job, texels.data(), job.compressed.data());
            job.measured[3] = effort;
            if (job.measured[0] == 0 || 10 * std::log10(255.0 * 255.0 * values / job.measured[0]) >= m_target)
                break;
        }
        job.measured[2] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    c.write = [this](const TileJob& job) {
        BlockLevel& level = m_levels.back();
        const BlockFormatInfo& f = info(m_format);
        const size_t tile_row = size_t(blocks_across(m_format, job.cols)) * size_t(f.block_bytes);
        const size_t level_row = size_t(blocks_across(m_format, level.width)) * size_t(f.block_bytes);
        for (int64_t by = 0; by < blocks_down(m_format, job.rows); ++by)
            std::memcpy(level.blocks.data() + size_t(job.y0 / f.block_height + by) * level_row +
                            size_t(job.x0 / f.block_width * f.block_bytes),
                        job.compressed.data() + size_t(by) * tile_row, tile_row);
        BlockLevelStats& s = m_stats.back();
        s.squared_codes += job.measured[0];
        s.squared_linear += job.measured[1];
        s.encode_seconds += job.measured[2];
        s.effort = std::max(s.effort, int(job.measured[3]));
        s.covered_before += job.measured[4];
        s.covered_after += job.measured[5];
    };
    return c;
}

void BlockLevels::begin_level(int level, int64_t width, int64_t height)
{
    MIP_ASSERT(size_t(level) == m_levels.size());
    BlockLevel& l = m_levels.emplace_back();
    l.width = width;
    l.height = height;
    l.blocks.resize(size_t(block_level_bytes(m_format, width, height)));
    BlockLevelStats& s = m_stats.emplace_back();
    s.width = width;
    s.height = height;
}

void BlockLevels::end_level(int)
{
    // The texels the errors were summed over: the format's channels that come
    // from the texture.
    BlockLevelStats& s = m_stats.back();
    s.values = double(s.width * s.height) * counted_channels();
    if (m_coverage > 0 && info(m_format).channels == 4 && m_alpha >= 0) {
        s.coverage_measured = true;
        s.coverage_before = s.covered_before / double(s.width * s.height);
        s.coverage_after = s.covered_after / double(s.width * s.height);
    }
    s.rmse_linear = std::sqrt(s.squared_linear / s.values);
    const double mse = s.squared_codes / s.values;
    s.psnr = mse > 0 ? 10 * std::log10(255.0 * 255.0 / mse) : INFINITY;
}

void put32(std::vector<uint8_t>& out, uint32_t v)
{
    for (int i = 0; i < 4; ++i)
        out.push_back(uint8_t(v >> (8 * i)));
}

void put64(std::vector<uint8_t>& out, uint64_t v)
{
    put32(out, uint32_t(v));
    put32(out, uint32_t(v >> 32));
}

void write_parts(const std::string& path, const std::string& shown_path,
                 const std::vector<std::pair<const uint8_t*, size_t>>& parts)
{
    std::FILE* f = std::fopen(path.c_str(), "wb");
    const auto fail = [&] {
        const std::error_code ec(errno, std::generic_category());
        if (f)
            std::fclose(f);
        throw Error(shown_path + ": cannot write: " + reason_text(ec));
    };
    if (!f)
        fail();
    for (const auto& [data, size] : parts)
        if (size && std::fwrite(data, 1, size, f) != size)
            fail();
    if (std::fflush(f) != 0 || std::ferror(f))
        fail();
    if (std::fclose(f) != 0) {
        f = nullptr;
        fail();
    }
}

}  // namespace mip::detail
