// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/strip/oiio_lookup.h"

#include "core/enum_table.h"
#include "io/error_text.h"
#include "mip/core/error.h"
#include "mip/core/names.h"

#include <OpenImageIO/texture.h>

#include <algorithm>
#include <cmath>

namespace mip {

static_assert(oiio_mip_table.size() == 5, "one row per OiioMip");
static_assert(oiio_interp_table.size() == 4, "one row per OiioInterp");

namespace {

constexpr std::string_view oiio_prefix = "oiio-";

std::string_view mip_name(OiioMip m) { return detail::find_row(oiio_mip_table, &OiioMipInfo::mip, m)->name; }
std::string_view interp_name(OiioInterp i)
{
    return detail::find_row(oiio_interp_table, &OiioInterpInfo::interp, i)->name;
}

// "aniso" or "anisoN": the anisotropy, or empty for another word.
std::optional<int> aniso_word(std::string_view word)
{
    if (word.size() < 5 || !same_name(word.substr(0, 5), "aniso"))
        return std::nullopt;
    const std::string_view digits = word.substr(5);
    if (digits.empty())
        return oiio_default_anisotropy;
    if (digits.size() > 4 || digits.find_first_not_of("0123456789") != std::string_view::npos)
        return std::nullopt;
    return std::stoi(std::string(digits));
}

OIIO::TextureOpt::Wrap oiio_wrap(WrapMode m)
{
    switch (m) {
    case WrapMode::Black: return OIIO::TextureOpt::WrapBlack;
    case WrapMode::Clamp: return OIIO::TextureOpt::WrapClamp;
    case WrapMode::Periodic: return OIIO::TextureOpt::WrapPeriodic;
    case WrapMode::Mirror: return OIIO::TextureOpt::WrapMirror;
    }
    MIP_UNREACHABLE("unhandled WrapMode");
}

OIIO::TextureOpt::MipMode oiio_mip(OiioMip m)
{
    switch (m) {
    case OiioMip::Default: return OIIO::TextureOpt::MipModeDefault;
    case OiioMip::NoMip: return OIIO::TextureOpt::MipModeNoMIP;
    case OiioMip::OneLevel: return OIIO::TextureOpt::MipModeOneLevel;
    case OiioMip::Trilinear: return OIIO::TextureOpt::MipModeTrilinear;
    case OiioMip::Aniso: return OIIO::TextureOpt::MipModeAniso;
    }
    MIP_UNREACHABLE("unhandled OiioMip");
}

OIIO::TextureOpt::InterpMode oiio_interp(OiioInterp i)
{
    switch (i) {
    case OiioInterp::Closest: return OIIO::TextureOpt::InterpClosest;
    case OiioInterp::Bilinear: return OIIO::TextureOpt::InterpBilinear;
    case OiioInterp::Bicubic: return OIIO::TextureOpt::InterpBicubic;
    case OiioInterp::SmartBicubic: return OIIO::TextureOpt::InterpSmartBicubic;
    }
    MIP_UNREACHABLE("unhandled OiioInterp");
}

// What texstrip passes for a coordinate and a derivative (oiio_lookup.h).
float coordinate(double v) { return std::isfinite(v) ? float(v) : 0.0f; }
float derivative(double v)
{
    constexpr double most = 1e6;
    return std::isnan(v) ? float(most) : float(std::clamp(v, -most, most));
}

}  // namespace

std::string OiioLookup::full_name() const
{
    std::string mode(mip_name(mip));
    if (mip == OiioMip::Aniso && anisotropy != oiio_default_anisotropy)
        mode += std::to_string(anisotropy);
    return std::string(oiio_prefix) + mode + "-" + std::string(interp_name(interp));
}

std::optional<OiioLookup> parse_oiio_lookup(std::string_view name)
{
    if (name.size() < oiio_prefix.size() || !same_name(name.substr(0, oiio_prefix.size()), oiio_prefix))
        return std::nullopt;
    for (const OiioMethodInfo& row : oiio_method_table)
        if (same_name(row.name, name))
            return row.lookup;
    const std::string_view rest = name.substr(oiio_prefix.size());
    const size_t dash = rest.find('-');
    const std::string_view mip_word = rest.substr(0, dash);
    const auto fail = [&](const std::string& why) -> std::optional<OiioLookup> {
        throw UsageError("method '" + std::string(name) + "': " + why + " (OpenImageIO's methods: " +
                         oiio_lookup_names() + ")");
    };
    OiioLookup out;
    out.interp = OiioInterp::Bilinear;  // oiio-anisoN, as oiio-aniso
    if (const auto n = aniso_word(mip_word)) {
        if (*n < 1 || *n > 1024)
            return fail("anisotropy from 1 to 1024");
        out.mip = OiioMip::Aniso;
        out.anisotropy = *n;
    } else if (const auto* m = detail::find_by_name(oiio_mip_table, mip_word)) {
        out.mip = m->mip;
    } else {
        return fail("unknown MIP mode '" + std::string(mip_word) + "'");
    }
    if (dash == std::string_view::npos) {
        if (out.mip != OiioMip::Aniso)
            return fail("give the interpolation: oiio-" + std::string(mip_word) + "-INTERP");
        return out;
    }
    const std::string_view interp_word = rest.substr(dash + 1);
    const auto* i = detail::find_by_name(oiio_interp_table, interp_word);
    if (!i)
        return fail("unknown interpolation '" + std::string(interp_word) + "'");
    out.interp = i->interp;
    return out;
}

std::string oiio_lookup_names()
{
    std::string out;
    for (const OiioMethodInfo& row : oiio_method_table)
        out += std::string(row.name) + ", ";
    out += "oiio-anisoN, oiio-MIP-INTERP (MIP: " + detail::join_names(oiio_mip_table, ", ") +
           ", anisoN; INTERP: " + detail::join_names(oiio_interp_table, ", ") + ")";
    return out;
}

struct OiioTextures::Impl {
    OIIO::TextureSystem* ts = nullptr;
    OIIO::TextureSystem::TextureHandle* handle = nullptr;
    ~Impl()
    {
        if (ts)
            OIIO::TextureSystem::destroy(ts);
    }
};

OiioTextures::OiioTextures(const std::string& path, uint64_t cache_bytes) : m_impl(std::make_unique<Impl>())
{
    m_impl->ts = OIIO::TextureSystem::create(false);
    m_impl->ts->attribute("max_memory_MB", float(double(cache_bytes) / double(1 << 20)));
    m_impl->handle = m_impl->ts->get_texture_handle(OIIO::ustring(path));
    const OIIO::ImageSpec* spec = m_impl->handle ? m_impl->ts->imagespec(m_impl->handle, nullptr, 0) : nullptr;
    if (!spec)
        throw Error(path + ": OpenImageIO's TextureSystem cannot open it: " +
                    detail::first_line(m_impl->ts->geterror()));
    m_channels = spec->nchannels;
}

OiioTextures::~OiioTextures() = default;

void OiioTextures::lookup(const OiioLookup& how, WrapMode wrap_s, WrapMode wrap_t, const Footprint& fp,
                          float* out) const
{
    OIIO::TextureOpt opt;
    opt.mipmode = oiio_mip(how.mip);
    opt.interpmode = oiio_interp(how.interp);
    opt.anisotropic = how.anisotropy;
    opt.swrap = oiio_wrap(wrap_s);
    opt.twrap = oiio_wrap(wrap_t);
    OIIO::TextureSystem::Perthread* thread = m_impl->ts->get_perthread_info();
    if (!m_impl->ts->texture(m_impl->handle, thread, opt, coordinate(fp.s), coordinate(fp.t), derivative(fp.dsdx),
                             derivative(fp.dtdx), derivative(fp.dsdy), derivative(fp.dtdy), m_channels, out))
        throw Error("OpenImageIO's TextureSystem: " + detail::first_line(m_impl->ts->geterror()));
    for (int c = 0; c < m_channels; ++c)
        if (!std::isfinite(out[c]))
            out[c] = 0.0f;
}

TileCacheStats OiioTextures::stats(uint64_t tiles_in_file, uint64_t tile_bytes) const
{
    int created = 0, current = 0, peak = 0;
    long long bytes = 0;
    OIIO::TextureSystem& ts = *m_impl->ts;
    ts.getattribute("stat:tiles_created", OIIO::TypeInt, &created);
    ts.getattribute("stat:tiles_current", OIIO::TypeInt, &current);
    ts.getattribute("stat:tiles_peak", OIIO::TypeInt, &peak);
    ts.getattribute("stat:bytes_read", OIIO::TypeInt64, &bytes);
    TileCacheStats s;
    s.tiles_read = uint64_t(std::max(0, created));
    s.tiles_in_file = tiles_in_file;
    s.bytes_read = uint64_t(std::max(0LL, bytes));
    s.peak_resident_bytes = uint64_t(std::max(0, peak)) * tile_bytes;
    s.evictions = uint64_t(std::max(0, created - current));
    return s;
}

}  // namespace mip
