// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/jobs/texture_options.h"

#include "jobs/option_values.h"
#include "mip/core/filter.h"
#include "mip/core/nonfinite.h"
#include "mip/core/wrap.h"
#include "mip/io/memory_cap.h"
#include "mip/texture/texture_writer.h"

#include <algorithm>
#include <cstdio>

namespace mip {

namespace {

using O = MakeTextureOptions;
using namespace detail;  // option_values.h: what the rows share
constexpr auto unset_value = unset<O>;

void record_flag(std::string& out, std::string_view key, bool value)
{
    out += "," + std::string(key) + "=" + (value ? "1" : "0");
}

std::string filter_help() { return "Downsampling filter (default box):" + filter_list_text(); }

std::string compression_help()
{
    std::string text = "Tile compression (default: the first of the format's):";
    for (const FileFormatInfo& f : file_format_table)
        text += "\n  " + std::string(f.name) + ": " + std::string(f.compressions);
    return text;
}

std::string nan_help()
{
    std::string text = "NaN and Inf in the input (default error):";
    for (const NanPolicyInfo& n : nan_policy_table)
        text += "\n  " + std::string(n.name) + ": " + std::string(n.description);
    return text;
}

std::string wrap_list() { return wrap_names(); }
std::string bump_list() { return bump_format_names(); }
std::string bump_list_text()
{
    std::string text;
    for (const BumpFormatInfo& b : bump_format_table)
        text += "\n  " + std::string(b.name) + ": " + std::string(b.description);
    return text;
}
std::string filter_list() { return filter_names(); }
std::string type_list() { return pixel_type_names(); }
std::string nan_list() { return nan_policy_names(); }

TextureOption choice(std::string_view python, std::string_view cli, std::string help, std::string (*names)(),
                     void (*set)(O&, const V&), Got (*get)(const O&),
                     void (*record)(const O&, std::string_view, PixelType, std::string&))
{
    return {python, cli, OptionKind::Choice, false, "", std::move(help), names, set, get, no_problem<O>, record};
}

TextureOption boolean(std::string_view python, std::string_view cli, std::string help, void (*set)(O&, const V&),
                      Got (*get)(const O&),
                      void (*record)(const O&, std::string_view, PixelType, std::string&) = nullptr)
{
    return {python, cli, OptionKind::Flag, false, "", std::move(help), nullptr, set, get, no_problem<O>, record};
}

// The wrap, filter, type and NaN rows.
void add_choices(std::vector<TextureOption>& t)
{
    t.push_back(choice("filter", "--filter", filter_help(), filter_list,
                       [](O& o, const V& v) { o.filter = option_named(parse_filter, v, filter_names(), "filter"); },
                       [](const O& o) { return Got(std::string(to_string(o.filter))); },
                       [](const O& o, std::string_view, PixelType, std::string& out) {
                           out += ",filter=" + std::string(to_string(o.filter));
                       }));
    t.push_back(choice("wrap", "--wrap",
                       "Wrap mode of both axes, used when filtering and recorded in the file: " + wrap_names() +
                           " (default clamp)",
                       wrap_list,
                       [](O& o, const V& v) { o.wrap_s = o.wrap_t = option_named(parse_wrap, v, wrap_names(), "wrap mode"); },
                       [](const O& o) { return o.wrap_s == o.wrap_t ? Got(std::string(to_string(o.wrap_s))) : Got(); },
                       nullptr));
    t.push_back(choice("swrap", "--swrap", "Wrap mode of the horizontal axis (default: that of {wrap})", wrap_list,
                       [](O& o, const V& v) { o.wrap_s = option_named(parse_wrap, v, wrap_names(), "wrap mode"); },
                       unset_value,
                       [](const O& o, std::string_view, PixelType, std::string& out) {
                           out += ",swrap=" + std::string(to_string(o.wrap_s));
                       }));
    t.push_back(choice("twrap", "--twrap", "Wrap mode of the vertical axis (default: that of {wrap})", wrap_list,
                       [](O& o, const V& v) { o.wrap_t = option_named(parse_wrap, v, wrap_names(), "wrap mode"); },
                       unset_value,
                       [](const O& o, std::string_view, PixelType, std::string& out) {
                           out += ",twrap=" + std::string(to_string(o.wrap_t));
                       }));
}

void add_layout(std::vector<TextureOption>& t)
{
    t.push_back({"tile", "--tile", OptionKind::Pair, false, "", "Tile width and height (default 64 64)", nullptr,
                 [](O& o, const V& v) {
                     const auto [w, h] = detail::option_as<std::pair<int64_t, int64_t>>(v, OptionKind::Pair);
                     o.tile_width = narrow_count(w);
                     o.tile_height = narrow_count(h);
                 },
                 [](const O& o) { return Got(std::pair<int64_t, int64_t>(o.tile_width, o.tile_height)); },
                 [](const O& o) {
                     for (int n : {o.tile_width, o.tile_height})
                         if (n <= 0)
                             return quoted_number(n) + " is not a positive number";
                     return std::string();
                 },
                 [](const O& o, std::string_view, PixelType, std::string& out) {
                     out += ",tile=" + std::to_string(o.tile_width) + "x" + std::to_string(o.tile_height);
                 }});
    t.push_back(choice("data_type", "-d,--data-type",
                       "Output data type: " + pixel_type_names() +
                           " (default: the input's; half for .exr from 8/16-bit input)",
                       type_list,
                       [](O& o, const V& v) {
                           o.data_type = option_named(parse_pixel_type, v, pixel_type_names(), "data type");
                       },
                       [](const O& o) { return o.data_type ? Got(std::string(to_string(*o.data_type))) : Got(); },
                       [](const O&, std::string_view, PixelType type, std::string& out) {
                           out += ",type=" + std::string(to_string(type));
                       }));
    t.push_back({"compression", "--compression", OptionKind::Text, false, "", compression_help(), nullptr,
                 [](O& o, const V& v) { o.compression = option_text(v); },
                 [](const O& o) { return o.compression.empty() ? Got() : Got(o.compression); }, no_problem<O>,
                 [](const O& o, std::string_view, PixelType, std::string& out) {
                     out += ",compression=" + output_compression(o);
                 }});
}

std::string block_format_help()
{
    std::string text = "DDS and KTX2: the block format (default, by the channels written: bc6h for half or float "
                       "input of one or three channels without alpha; else bc4 for one channel, bc5 for two or a "
                       "normal map, bc3 with alpha, bc1):";
    for (const BlockFormatInfo& f : block_format_table)
        if (f.encoded)
            text += "\n  " + std::string(f.name) + ": " + std::string(f.description);
    return text;
}

std::string block_format_list() { return encoded_block_format_names(); }

std::string block_quality_help()
{
    std::string text = "DDS and KTX2: the encoders' effort, 0 (fastest) to 100, or a name:";
    for (const BlockQualityPreset& p : block_quality_presets)
        text += " " + std::string(p.name) + " (" + std::to_string(p.effort) + ")";
    return text + " (default normal)";
}

// Whether the job's output holds blocks (the options below apply).
bool block_output(const O& o)
{
    const std::optional<FileFormat> f = format_for_path(o.output);
    return f && info(*f).blocks;
}

void add_blocks(std::vector<TextureOption>& t)
{
    t.push_back(choice("block_format", "--block-format", block_format_help(), block_format_list,
                       [](O& o, const V& v) {
                           const BlockFormat f =
                               option_named(parse_block_format, v, encoded_block_format_names(), "block format");
                           if (!info(f).encoded)
                               throw UsageError("'" + std::string(info(f).name) + "' is not one mipkit encodes (" +
                                                encoded_block_format_names() + ")");
                           o.block_format = f;
                       },
                       [](const O& o) {
                           return o.block_format ? Got(std::string(to_string(*o.block_format))) : Got();
                       },
                       [](const O& o, std::string_view, PixelType, std::string& out) {
                           if (o.block_format)
                               out += ",block=" + std::string(to_string(*o.block_format));
                       }));
    t.push_back({"block_quality", "--block-quality", OptionKind::Text, false, "Q", block_quality_help(), nullptr,
                 [](O& o, const V& v) {
                     const std::string text = option_text(v);
                     for (const BlockQualityPreset& p : block_quality_presets)
                         if (text == p.name) {
                             o.block_quality = p.effort;
                             return;
                         }
                     char* end = nullptr;
                     const long n = std::strtol(text.c_str(), &end, 10);
                     if (text.empty() || *end != '\0' || n < 0 || n > 100)
                         throw UsageError("'" + text + "' is neither 0 to 100 nor fastest, fast, normal or best");
                     o.block_quality = int(n);
                 },
                 [](const O& o) { return o.block_quality ? Got(std::to_string(*o.block_quality)) : Got(); },
                 no_problem<O>,
                 [](const O& o, std::string_view, PixelType, std::string& out) {
                     if (block_output(o) && !o.target_psnr)
                         out += ",block_quality=" + std::to_string(o.block_quality.value_or(bc_default_effort));
                 }});
    t.push_back({"target_psnr", "--target-psnr", OptionKind::Number, false, "DB",
                 "DDS and KTX2: instead of one {block_quality}, each tile the lowest of efforts 0, 10, 25, 50, 75 "
                 "and 100 whose blocks reach DB of PSNR (so every level does), else 100",
                 nullptr,
                 [](O& o, const V& v) {
                     const double db = option_as<double>(v, OptionKind::Number);
                     if (!(db > 0 && db < 200))
                         throw UsageError("'" + std::to_string(db) + "' is not a PSNR in dB (above 0)");
                     o.target_psnr = db;
                 },
                 [](const O& o) { return o.target_psnr ? Got(*o.target_psnr) : Got(); }, no_problem<O>,
                 [](const O& o, std::string_view, PixelType, std::string& out) {
                     if (o.target_psnr) {
                         char buf[32];
                         std::snprintf(buf, sizeof buf, ",target_psnr=%.9g", *o.target_psnr);
                         out += buf;
                     }
                 }});
}

void add_colour(std::vector<TextureOption>& t)
{
    t.push_back(detail::text_row<O, &O::colorspace>(
        "colorspace", "--colorspace", detail::colorspace_help(),
        [](const O&, std::string_view space, PixelType, std::string& out) { out += ",colorspace=" + std::string(space); }));
    t.push_back(detail::text_row<O, &O::colorconfig>(
        "colorconfig", "--colorconfig", "OpenColorIO config file (default: $OCIO, else mipkit's built-in config)"));
}

void add_levels(std::vector<TextureOption>& t)
{
    t.push_back({"mipmap", "--nomipmap", OptionKind::Flag, true, "", "Write level 0 only (tiled, no MIP levels)",
                 nullptr, [](O& o, const V& v) { o.mipmap = option_flag(v); }, [](const O& o) { return Got(o.mipmap); },
                 no_problem<O>,
                 [](const O& o, std::string_view, PixelType, std::string& out) { record_flag(out, "mipmap", o.mipmap); }});
    t.push_back(choice("nan", "--nan", nan_help(), nan_list,
                       [](O& o, const V& v) { o.nan = option_named(parse_nan_policy, v, nan_policy_names(), "NaN policy"); },
                       [](const O& o) { return Got(std::string(nan_policy_table[size_t(o.nan)].name)); },
                       [](const O& o, std::string_view, PixelType, std::string& out) {
                           out += ",nan=" + std::string(nan_policy_table[size_t(o.nan)].name);
                       }));
    t.push_back({"alpha_coverage", "--alpha-coverage", OptionKind::Number, false, "T",
                 "Scale each level's alpha so the fraction of texels with alpha >= T matches level 0's "
                 "(alpha-tested foliage and fences keep their density)",
                 nullptr, [](O& o, const V& v) { o.alpha_coverage = float(detail::option_as<double>(v, OptionKind::Number)); },
                 [](const O& o) { return o.alpha_coverage ? Got(double(*o.alpha_coverage)) : Got(); },
                 [](const O& o) {
                     if (o.alpha_coverage && !(*o.alpha_coverage > 0.0f && *o.alpha_coverage <= 1.0f))
                         return quoted_number(*o.alpha_coverage) + " is not a threshold in (0, 1]";
                     return std::string();
                 },
                 [](const O& o, std::string_view, PixelType, std::string& out) {
                     char coverage[32] = "none";
                     if (o.alpha_coverage)
                         std::snprintf(coverage, sizeof coverage, "%.9g", double(*o.alpha_coverage));
                     out += ",coverage=" + std::string(coverage);
                 }});
    t.push_back(boolean("normal_map", "--normal-map",
                        "RGB are unit vectors ((n+1)/2 in integer files, signed in float files): filtered as vectors "
                        "and renormalised in every level; no colour transfer",
                        [](O& o, const V& v) { o.normal_map = option_flag(v); },
                        [](const O& o) { return Got(o.normal_map); },
                        [](const O& o, std::string_view, PixelType, std::string& out) {
                            record_flag(out, "normal", o.normal_map);
                        }));
}

// A bump-slopes job records its fields only when on: every other job's
// string is the one earlier versions wrote.
void add_bump(std::vector<TextureOption>& t)
{
    t.push_back(boolean("bumpslopes", "--bumpslopes",
                        "Write six channels of bump slopes instead of the image: b0_h (height), b1_dhds, b2_dhdt "
                        "(its slopes) and b3_dhds2, b4_dhdt2, b5_dh2dsdt (their products), float (or half), as "
                        "maketx does; filtered linearly, so a coarse level's b3_dhds2 - b1_dhds^2 is the slope "
                        "variance under its texel",
                        [](O& o, const V& v) { o.bump_slopes = option_flag(v); },
                        [](const O& o) { return Got(o.bump_slopes); },
                        [](const O& o, std::string_view, PixelType, std::string& out) {
                            if (o.bump_slopes)
                                out += ",bump=" + std::string(to_string(o.bump_format));
                        }));
    t.push_back(choice("bumpformat", "--bumpformat", "With {bumpslopes}, the input (default auto):" + bump_list_text(),
                       bump_list,
                       [](O& o, const V& v) {
                           o.bump_format = option_named(parse_bump_format, v, bump_format_names(), "bump format");
                       },
                       [](const O& o) { return Got(std::string(to_string(o.bump_format))); }, nullptr));
    t.push_back({"uvslopes_scale", "--uvslopes_scale,--uvslopes-scale", OptionKind::Number, false, "S",
                 "With {bumpslopes}, slopes per unit of s and t divided by S (256 keeps a 32k texture's slopes in "
                 "half's range) instead of per texel",
                 nullptr, [](O& o, const V& v) { o.uvslopes_scale = detail::option_as<double>(v, OptionKind::Number); },
                 [](const O& o) { return o.uvslopes_scale != 0 ? Got(o.uvslopes_scale) : Got(); },
                 [](const O& o) {
                     return !(o.uvslopes_scale >= 0 && o.uvslopes_scale < 1e30)
                                ? quoted_number(o.uvslopes_scale) + " is not 0 (per texel) or a positive scale"
                                : std::string();
                 },
                 [](const O& o, std::string_view, PixelType, std::string& out) {
                     if (o.bump_slopes && o.uvslopes_scale > 0)
                         out += ",uvscale=" + option_value_text(o.uvslopes_scale);
                 }});
}

// An environment records its field only when on, as bump slopes do.
void add_environment(std::vector<TextureOption>& t)
{
    t.push_back(boolean("envlatl", "--envlatl",
                        "A lat-long environment map (s: longitude, a full turn; t: the north pole down to the "
                        "south): every level filtered on the sphere, each texel the solid-angle mean of what lies "
                        "under it and taps beyond a pole read across it; wrap periodic,clamp and textureformat "
                        "\"LatLong Environment\", as TextureSystem::environment() reads it",
                        [](O& o, const V& v) { o.envlatl = option_flag(v); },
                        [](const O& o) { return Got(o.envlatl); },
                        [](const O& o, std::string_view, PixelType, std::string& out) {
                            if (o.envlatl || o.lightprobe)
                                out += std::string(",env=") + (o.lightprobe ? "lightprobe" : "latlong");
                        }));
    t.push_back(boolean("lightprobe", "--lightprobe",
                        "The input is a light probe (an angular map, as maketx --lightprobe takes it): made into "
                        "a lat-long map as wide as the probe and half as high, then as {envlatl}",
                        [](O& o, const V& v) { o.lightprobe = option_flag(v); },
                        [](const O& o) { return Got(o.lightprobe); }));
}

// Recorded only when on, as the environment is.
void add_highlights(std::vector<TextureOption>& t)
{
    t.push_back(boolean("hicomp", "--hicomp",
                        "With a filter that has negative lobes, filter colour compressed to a log scale and expand "
                        "it after (maketx's --hicomp): no dark rings around HDR highlights, at the cost of their "
                        "energy in the coarse levels",
                        [](O& o, const V& v) { o.hicomp = option_flag(v); },
                        [](const O& o) { return Got(o.hicomp); },
                        [](const O& o, std::string_view, PixelType, std::string& out) {
                            if (o.hicomp)
                                out += ",hicomp=1";
                        }));
}

// More of maketx's options; each records a field only when set.
void add_maketx(std::vector<TextureOption>& t)
{
    t.push_back({"sharpen", "--sharpen", OptionKind::Number, false, "S",
                 "Sharpen every smaller level by S: level + S (level - its 3x3 gaussian blur), colour only, "
                 "as maketx's --sharpen (unsharp mask)",
                 nullptr, [](O& o, const V& v) { o.sharpen = detail::option_as<double>(v, OptionKind::Number); },
                 [](const O& o) { return o.sharpen != 0 ? Got(o.sharpen) : Got(); },
                 [](const O& o) {
                     return !(o.sharpen >= 0 && o.sharpen <= 1e6) ? quoted_number(o.sharpen) + " is not 0 (none) or a positive amount"
                                                                  : std::string();
                 },
                 [](const O& o, std::string_view, PixelType, std::string& out) {
                     if (o.sharpen > 0)
                         out += ",sharpen=" + option_value_text(o.sharpen);
                 }});
    t.push_back(boolean("resize", "--resize",
                        "Resample level 0 up to the next power of two on each axis first, with {filter} and the "
                        "wrap modes, in linear light (maketx's --resize)",
                        [](O& o, const V& v) { o.resize = option_flag(v); }, [](const O& o) { return Got(o.resize); },
                        [](const O& o, std::string_view, PixelType, std::string& out) {
                            if (o.resize)
                                out += ",resize=1";
                        }));
    t.push_back({"nchannels", "--nchannels", OptionKind::Count, false, "N",
                 "Write the first N channels, zeros added past the input's (an alpha beyond N is dropped)", nullptr,
                 [](O& o, const V& v) { o.nchannels = narrow_count(detail::option_as<int64_t>(v, OptionKind::Count)); },
                 [](const O& o) { return o.nchannels ? Got(int64_t(o.nchannels)) : Got(); },
                 [](const O& o) {
                     return o.nchannels < 0 || o.nchannels > 1024 ? quoted_number(o.nchannels) + " is not a channel count"
                                                                  : std::string();
                 },
                 [](const O& o, std::string_view, PixelType, std::string& out) {
                     if (o.nchannels)
                         out += ",nchannels=" + std::to_string(o.nchannels);
                 }});
    t.push_back(detail::text_row<O, &O::chnames>(
        "chnames", "--chnames", "The channels' names, comma-separated, one per channel written (OpenEXR stores them)",
        [](const O& o, std::string_view, PixelType, std::string& out) {
            if (!o.chnames.empty())
                out += ",chnames=" + o.chnames;
        }));
    t.push_back({"attributes", "--attrib,--sattrib,--attributes", OptionKind::Named, false, "NAME VALUE",
                 "Store the string attribute NAME = VALUE in the file, again for more (maketx's --attrib and "
                 "--sattrib; every value is a string): OpenEXR stores any name, TIFF Artist, Copyright, "
                 "DocumentName, HostComputer, Make and Model, in their tags",
                 nullptr, [](O& o, const V& v) { o.attributes = detail::option_as<NamedValues>(v, OptionKind::Named); },
                 [](const O& o) { return o.attributes.empty() ? Got() : Got(o.attributes); },
                 [](const O& o) {
                     for (const auto& [name, value] : o.attributes)
                         if (std::string p = attribute_problem(FileFormat::OpenEXR, name); !p.empty())
                             return p;
                     return std::string();
                 },
                 [](const O& o, std::string_view, PixelType, std::string& out) {
                     for (const auto& [name, value] : o.attributes)
                         out += ",attrib:" + name + "=" + value;
                 }});
    t.push_back({"mipimages", "--mipimage,--mipimages", OptionKind::List, false, "FILE",
                 "The caller's own level 1, then 2, ... (again for each, maketx's --mipimage): each the size its "
                 "level has, read in the input's colour space; the levels after the last are filtered from it",
                 nullptr,
                 [](O& o, const V& v) {
                     o.mipimages = detail::option_as<std::vector<std::string>>(v, OptionKind::List);
                 },
                 [](const O& o) { return o.mipimages.empty() ? Got() : Got(o.mipimages); }, no_problem<O>,
                 nullptr});
    t.push_back(boolean("shadow", "--shadow",
                        "A shadow map: one channel of depth, stored as float, one level, textureformat \"Shadow\" "
                        "(maketx's --shadow)",
                        [](O& o, const V& v) { o.shadow = option_flag(v); }, [](const O& o) { return Got(o.shadow); },
                        [](const O& o, std::string_view, PixelType, std::string& out) {
                            if (o.shadow)
                                out += ",shadow=1";
                        }));
}

// The three detections record as one field, detect=com (each letter when on).
void add_detections(std::vector<TextureOption>& t)
{
    t.push_back(boolean("constant_detect", "--constant-color-detect,--constant-detect",
                        "A constant image becomes one small level with oiio:ConstantColor",
                        [](O& o, const V& v) { o.constant_detect = option_flag(v); },
                        [](const O& o) { return Got(o.constant_detect); },
                        [](const O& o, std::string_view, PixelType, std::string& out) {
                            out += std::string(",detect=") + (o.constant_detect ? "c" : "");
                        }));
    t.push_back(boolean("opaque_detect", "--opaque-detect", "Drop an alpha channel that is 1 everywhere",
                        [](O& o, const V& v) { o.opaque_detect = option_flag(v); },
                        [](const O& o) { return Got(o.opaque_detect); },
                        [](const O& o, std::string_view, PixelType, std::string& out) {
                            out += o.opaque_detect ? "o" : "";
                        }));
    t.push_back(boolean("monochrome_detect", "--monochrome-detect", "Write an image whose R = G = B as one channel",
                        [](O& o, const V& v) { o.monochrome_detect = option_flag(v); },
                        [](const O& o) { return Got(o.monochrome_detect); },
                        [](const O& o, std::string_view, PixelType, std::string& out) {
                            out += o.monochrome_detect ? "m" : "";
                        }));
}

void add_running(std::vector<TextureOption>& t)
{
    t.push_back(boolean("update", "-u,--update",
                        "Skip a conversion whose output records the same hash of input pixels, options and "
                        "mipkit version (file times are never compared); a skipped output older than its newest "
                        "input takes that input's modification time, so make sees it current",
                        [](O& o, const V& v) { o.update = option_flag(v); },
                        [](const O& o) { return Got(o.update); }));
    t.push_back(boolean("keep_mtime", "--keep-mtime",
                        "With {update}, leave a skipped output's modification time as it is (for ninja's "
                        "restat = 1)",
                        [](O& o, const V& v) { o.keep_mtime = option_flag(v); },
                        [](const O& o) { return Got(o.keep_mtime); }));
    t.push_back(detail::threads_row<O>([](auto& o) -> auto& { return o.threads; },
                                       "Worker threads, 0 = all cores (default 0)"));
    t.push_back(detail::memory_cap_row<O, &O::max_memory>());
}

}  // namespace

const std::vector<TextureOption>& texture_option_table()
{
    static const std::vector<TextureOption> table = detail::table_of<O>({add_choices, add_layout, add_blocks, add_colour, add_levels, add_bump, add_environment, add_highlights, add_maketx, add_detections, add_running});
    return table;
}

const TextureOption* find_texture_option(std::string_view python)
{
    return find_option(texture_option_table(), python);
}

std::string recorded_options(const MakeTextureOptions& options, std::string_view colorspace, PixelType type)
{
    std::string s;
    for (const TextureOption& option : texture_option_table())
        if (option.record)
            option.record(options, colorspace, type, s);
    s.erase(0, 1);  // the first field's comma
    std::replace(s.begin(), s.end(), ' ', '_');
    return s;
}

}  // namespace mip
