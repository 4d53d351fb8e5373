// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/texture/texture_writer.h"

#include "core/enum_table.h"
#include "io/description_hint.h"
#include "io/exr_reader.h"
#include "io/file_magic.h"
#include "io/oiio_backend.h"
#include "io/stored_extent.h"
#include "io/tiff_reader.h"
#include "mip/core/error.h"
#include "mip/texture/block_texture.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <sstream>

namespace mip {

static_assert(file_format_table.size() == 4, "one row per FileFormat");

const FileFormatInfo& info(FileFormat format)
{
    if (const auto* row = detail::find_row(file_format_table, &FileFormatInfo::format, format))
        return *row;
    MIP_UNREACHABLE("FileFormat missing from file_format_table");
}

namespace {

bool word_in(std::string_view list, std::string_view word)
{
    std::istringstream in{std::string(list)};
    std::string w;
    while (in >> w)
        if (w == word)
            return true;
    return false;
}



}  // namespace

std::optional<FileFormat> format_for_path(const std::string& path)
{
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char ch) { return char(std::tolower(ch)); });
    if (ext.empty())
        return std::nullopt;
    for (const FileFormatInfo& f : file_format_table)
        if (word_in(f.extensions, ext))
            return f.format;
    return std::nullopt;
}

bool supports_compression(FileFormat format, std::string_view compression)
{
    return word_in(info(format).compressions, compression);
}

PixelType block_value_type(BlockFormat format)
{
    return info(format).value_bytes == 2 ? PixelType::Half : PixelType::UInt8;
}

PixelType storable_type(FileFormat format, PixelType wanted)
{
    if (info(format).blocks)
        return PixelType::UInt8;
    return info(wanted).is_integer && !info(format).integer_types ? PixelType::Half : wanted;
}

std::string attribute_problem(FileFormat format, std::string_view name)
{
    // What mkmip writes itself, and what OpenEXR's header requires.
    static const std::string_view own[] = {"textureformat", "wrapmodes", "Software", "capDate", "DateTime",
                                           "channels", "compression", "dataWindow", "displayWindow", "lineOrder",
                                           "pixelAspectRatio", "screenWindowCenter", "screenWindowWidth", "tiles",
                                           "type", "name", "version", "chunkCount", "envmap", "ImageDescription"};
    if (name.empty() || name.find_first_of(" \t\n=") != std::string_view::npos)
        return "'" + std::string(name) + "' is not an attribute name";
    if (std::find(std::begin(own), std::end(own), name) != std::end(own) || name.rfind("oiio:", 0) == 0 ||
        name.rfind("mipkit:", 0) == 0)
        return "'" + std::string(name) + "' is mkmip's to write";
    if (format == FileFormat::Tiff &&
        std::find(tiff_attribute_tags.begin(), tiff_attribute_tags.end(), name) == tiff_attribute_tags.end())
        return "TIFF has no place for '" + std::string(name) + "' (OpenEXR stores any name; TIFF " +
               "Artist, Copyright, DocumentName, HostComputer, Make, Model)";
    return "";
}

FileFormat check_output(const std::string& path, const std::string& compression, int tile_width,
                        int tile_height)
{
    const std::optional<FileFormat> format = format_for_path(path);
    if (!format)
        throw UsageError(path + ": unknown output format (use .tx, .tif, .tiff, .exr, .dds or .ktx2)");
    const FileFormatInfo& fmt = info(*format);
    if (!supports_compression(*format, compression))
        throw UsageError(path + ": " + std::string(fmt.name) + " has no compression '" +
                         compression + "' (" + std::string(fmt.compressions) + ")");
    if (tile_width <= 0 || tile_height <= 0 || tile_width % fmt.tile_multiple ||
        tile_height % fmt.tile_multiple)
        throw UsageError(path + ": tile size " + std::to_string(tile_width) + "x" +
                         std::to_string(tile_height) + " is not possible in " +
                         std::string(fmt.name) + " (positive multiples of " +
                         std::to_string(fmt.tile_multiple) + ")");
    return *format;
}

BlockFormat default_block_format(int channels, int alpha_channel, bool normal_map, PixelType type)
{
    if (!info(type).is_integer && !normal_map && alpha_channel < 0 && (channels == 1 || channels == 3))
        return BlockFormat::BC6H;
    if (normal_map || channels == 2)
        return BlockFormat::BC5;
    if (channels == 1)
        return BlockFormat::BC4;
    return alpha_channel >= 0 ? BlockFormat::BC3 : BlockFormat::BC1;
}

std::string read_recorded(const std::string& path, const std::string& key)
{
    // A file cut after its header (a copy interrupted) records nothing: -u
    // makes it again. KTX2's header read checks its levels the same way.
    try {
        detail::check_stored_extent(path);
    } catch (const Error&) {
        return "";
    }
    // mipkit's own files are read without OIIO; others (maketx's, say) through it.
    std::optional<std::string> value;
    if (format_for_path(path) == FileFormat::Ktx2) {
        try {
            for (const auto& [name, text] : read_block_header(path).metadata)
                if (name == key)
                    return text;
        } catch (const Error&) {
        }
        return "";
    }
    switch (detail::sniff_format(path)) {
    case detail::Magic::Tiff:
        if (const std::optional<std::string> text = detail::read_tiff_description(path))
            return detail::description_hint(*text, key);
        break;
    case detail::Magic::OpenExr: value = detail::read_exr_string_attribute(path, key); break;
    case detail::Magic::Png:
    case detail::Magic::Jpeg:
    case detail::Magic::Bmp:
    case detail::Magic::Psd:
    case detail::Magic::Hdr:
    case detail::Magic::Targa:
    case detail::Magic::Other: break;
    }
    if (value)
        return *value;
    try {
        return detail::oiio_backend().read_recorded(path, key);
    } catch (const Error&) {
        return "";
    }
}

}  // namespace mip
