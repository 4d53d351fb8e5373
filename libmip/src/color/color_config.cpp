// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// Colour spaces by name: the built-in sRGB, linear and raw, and OpenColorIO's
// from the config (OCIO env, a file, or the built-in one), resolved as the
// user names them.

#include "color/builtin_config.h"
#include "color/config_impl.h"
#include "mip/core/names.h"

#include <algorithm>
#include <cstdlib>
#include <sstream>
#include <vector>

namespace mip {

std::string ColorSpace::tag() const
{
    switch (kind) {
    case TransferKind::SRGB: return "sRGB";
    case TransferKind::Linear: return name == "linear" ? "linear" : name;
    case TransferKind::Raw: return name == "raw" ? "Raw" : name;
    case TransferKind::OCIO: return name;
    }
    MIP_UNREACHABLE("unhandled TransferKind");
}

namespace {

std::shared_ptr<const ColorConfig::Impl> make_impl(OCIO::ConstConfigRcPtr config, std::string source)
{
    auto impl = std::make_shared<ColorConfig::Impl>();
    impl->config = std::move(config);
    impl->source = std::move(source);
    const std::string where = impl->source.empty() ? "built-in OCIO config" : impl->source;
    auto linear = impl->config->getColorSpace(OCIO::ROLE_SCENE_LINEAR);
    if (!linear)
        throw Error(where + ": the config has no scene_linear role");
    impl->scene_linear = linear->getName();
    return impl;
}

}  // namespace

ColorConfig::ColorConfig(std::shared_ptr<const Impl> impl) : m_impl(std::move(impl)) {}

ColorConfig::ColorConfig()
{
    std::istringstream text(detail::builtin_ocio_config());
    try {
        m_impl = make_impl(OCIO::Config::CreateFromStream(text), "");
    } catch (const OCIO::Exception& e) {
        throw Error(std::string("built-in OCIO config: ") + e.what());
    }
}

ColorConfig ColorConfig::from_file(const std::string& path)
{
    try {
        return ColorConfig(make_impl(OCIO::Config::CreateFromFile(path.c_str()), path));
    } catch (const OCIO::Exception& e) {
        // OCIO's text names the file again and passes on its YAML parser's
        // words; say what is wrong with the file instead.
        std::string what = e.what();
        what = what.substr(0, what.find('\n'));
        const std::string again = "Error: Loading the OCIO profile '" + path + "' failed. ";
        if (what.rfind(again, 0) == 0)
            what = what.substr(again.size());
        if (what.find("yaml-cpp") != std::string::npos)
            what = "not YAML with an ocio_profile_version";
        throw Error(path + ": not a usable OCIO config: " + what);
    }
}

ColorConfig ColorConfig::load(const std::string& override_path)
{
    if (!override_path.empty())
        return from_file(override_path);
    if (const char* env = std::getenv("OCIO"); env && *env)
        return from_file(env);
    return ColorConfig();
}

const std::string& ColorConfig::source() const { return m_impl->source; }

std::string ColorConfig::cache_id() const { return m_impl->config->getCacheID(); }

namespace {

// srgb, linear and raw in any case; with `tags`, also the spellings of them
// that files' oiio:ColorSpace tags use (which, named with --colorspace, are
// the config's own colour spaces).
std::optional<ColorSpace> builtin_space(std::string_view name, bool tags)
{
    const auto any = [&](std::initializer_list<const char*> names) {
        for (const char* n : names)
            if (same_name(name, n) && (tags || n == *names.begin()))
                return true;
        return false;
    };
    if (any({"srgb", "srgb_texture", "srgb - texture", "srgb_tx"}))
        return ColorSpace{TransferKind::SRGB, "srgb"};
    if (any({"linear", "scene_linear", "lin_srgb", "lin_rec709"}))
        return ColorSpace{TransferKind::Linear, "linear"};
    if (any({"raw", "data", "non-color"}))
        return ColorSpace{TransferKind::Raw, "raw"};
    return std::nullopt;
}

}  // namespace

std::vector<std::string> ColorConfig::names() const
{
    std::vector<std::string> names;
    const OCIO::ConstConfigRcPtr& config = m_impl->config;
    for (int i = 0; i < config->getNumColorSpaces(); ++i)
        names.emplace_back(config->getColorSpaceNameByIndex(i));
    return names;
}

ColorSpace ColorConfig::resolve(std::string_view name) const
{
    if (const std::optional<ColorSpace> builtin = builtin_space(name, false))
        return *builtin;
    const std::string n(name);
    // OCIO matches names and aliases case-insensitively.
    auto cs = m_impl->config->getColorSpace(n.c_str());
    if (!cs) {
        const std::vector<std::string> known = names();
        std::string list;
        for (size_t i = 0; i < known.size() && i < 12; ++i)
            list += (i ? ", " : "") + known[i];
        if (known.size() > 12)
            list += ", ... (" + std::to_string(known.size()) + " in all)";
        std::vector<std::string> candidates{"srgb", "linear", "raw"};
        candidates.insert(candidates.end(), known.begin(), known.end());
        throw UsageError("unknown colour space '" + n + "' (srgb, linear, raw, or one of " +
                         (m_impl->source.empty() ? std::string("the built-in OCIO config") : m_impl->source) +
                         "'s: " + list + ")" + did_you_mean(n, candidates));
    }
    if (cs->isData())
        return {TransferKind::Raw, cs->getName()};
    if (cs->getName() == m_impl->scene_linear)
        return {TransferKind::Linear, cs->getName()};
    return {TransferKind::OCIO, cs->getName()};
}

std::optional<ColorSpace> ColorConfig::from_tag(std::string_view tag) const
{
    if (const std::optional<ColorSpace> builtin = builtin_space(tag, true))
        return builtin;
    const std::string t(tag);
    if (t.empty() || !m_impl->config->getColorSpace(t.c_str()))
        return std::nullopt;
    return resolve(t);
}

}  // namespace mip
