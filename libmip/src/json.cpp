// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "mip/json.h"

#include "mip/error.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace mip {

Json::Json(uint64_t v)
{
    if (v > uint64_t(std::numeric_limits<int64_t>::max()))
        throw Error("JSON: integer " + std::to_string(v) + " is too large");
    m_value = int64_t(v);
}

bool Json::as_bool() const
{
    if (!is_bool())
        throw Error("JSON: expected a boolean");
    return std::get<bool>(m_value);
}

int64_t Json::as_int() const
{
    if (is_integer())
        return std::get<int64_t>(m_value);
    if (std::holds_alternative<double>(m_value)) {
        const double d = std::get<double>(m_value);
        if (d == std::floor(d) && std::abs(d) < 9.2e18)
            return int64_t(d);
    }
    throw Error("JSON: expected an integer");
}

double Json::as_double() const
{
    if (is_integer())
        return double(std::get<int64_t>(m_value));
    if (std::holds_alternative<double>(m_value))
        return std::get<double>(m_value);
    throw Error("JSON: expected a number");
}

const std::string& Json::as_string() const
{
    if (!is_string())
        throw Error("JSON: expected a string");
    return std::get<std::string>(m_value);
}

const Json::Array& Json::as_array() const
{
    if (!is_array())
        throw Error("JSON: expected an array");
    return std::get<Array>(m_value);
}

const Json::Object& Json::as_object() const
{
    if (!is_object())
        throw Error("JSON: expected an object");
    return std::get<Object>(m_value);
}

const Json* Json::find(std::string_view key) const
{
    if (!is_object())
        return nullptr;
    for (const auto& [k, v] : std::get<Object>(m_value))
        if (k == key)
            return &v;
    return nullptr;
}

const Json& Json::at(std::string_view key) const
{
    if (const Json* v = find(key))
        return *v;
    throw Error("JSON: missing \"" + std::string(key) + "\"");
}

Json& Json::push_back(Json value)
{
    if (is_null())
        m_value = Array{};
    if (!is_array())
        throw Error("JSON: push_back on a non-array");
    auto& a = std::get<Array>(m_value);
    a.push_back(std::move(value));
    return a.back();
}

Json& Json::set(std::string key, Json value)
{
    if (is_null())
        m_value = Object{};
    if (!is_object())
        throw Error("JSON: set on a non-object");
    auto& o = std::get<Object>(m_value);
    for (auto& [k, v] : o)
        if (k == key) {
            v = std::move(value);
            return v;
        }
    o.emplace_back(std::move(key), std::move(value));
    return o.back().second;
}

namespace {

void escape(std::string& out, const std::string& s)
{
    out += '"';
    for (unsigned char ch : s) {
        switch (ch) {
        case '"': out += "\\\""; break;
        case '\\': out += "\\\\"; break;
        case '\n': out += "\\n"; break;
        case '\r': out += "\\r"; break;
        case '\t': out += "\\t"; break;
        case '\b': out += "\\b"; break;
        case '\f': out += "\\f"; break;
        default:
            if (ch < 0x20) {
                char buf[8];
                std::snprintf(buf, sizeof buf, "\\u%04x", ch);
                out += buf;
            } else {
                out += char(ch);
            }
        }
    }
    out += '"';
}

void newline(std::string& out, int indent, int depth)
{
    if (indent < 0)
        return;
    out += '\n';
    out.append(size_t(indent * depth), ' ');
}

}  // namespace

void Json::dump_to(std::string& out, int indent, int depth) const
{
    if (is_null()) {
        out += "null";
    } else if (is_bool()) {
        out += std::get<bool>(m_value) ? "true" : "false";
    } else if (is_integer()) {
        out += std::to_string(std::get<int64_t>(m_value));
    } else if (std::holds_alternative<double>(m_value)) {
        const double d = std::get<double>(m_value);
        if (!std::isfinite(d)) {
            out += "null";  // JSON has no NaN or infinity
        } else {
            char buf[32];
            std::snprintf(buf, sizeof buf, "%.17g", d);
            std::string s = buf;
            if (s.find_first_of(".eE") == std::string::npos)
                s += ".0";
            out += s;
        }
    } else if (is_string()) {
        escape(out, std::get<std::string>(m_value));
    } else if (is_array()) {
        const Array& a = std::get<Array>(m_value);
        out += '[';
        for (size_t i = 0; i < a.size(); ++i) {
            if (i)
                out += ',';
            newline(out, indent, depth + 1);
            a[i].dump_to(out, indent, depth + 1);
        }
        if (!a.empty())
            newline(out, indent, depth);
        out += ']';
    } else {
        const Object& o = std::get<Object>(m_value);
        out += '{';
        for (size_t i = 0; i < o.size(); ++i) {
            if (i)
                out += ',';
            newline(out, indent, depth + 1);
            escape(out, o[i].first);
            out += indent < 0 ? ":" : ": ";
            o[i].second.dump_to(out, indent, depth + 1);
        }
        if (!o.empty())
            newline(out, indent, depth);
        out += '}';
    }
}

std::string Json::dump(int indent) const
{
    std::string out;
    dump_to(out, indent, 0);
    return out;
}

namespace {

class Parser {
public:
    explicit Parser(std::string_view text) : m_text(text) {}

    Json document()
    {
        Json v = value(0);
        skip_space();
        if (m_pos != m_text.size())
            fail("trailing characters");
        return v;
    }

private:
    [[noreturn]] void fail(const std::string& what) const
    {
        size_t line = 1, column = 1;
        for (size_t i = 0; i < m_pos && i < m_text.size(); ++i) {
            if (m_text[i] == '\n') {
                ++line;
                column = 1;
            } else {
                ++column;
            }
        }
        throw Error("JSON: " + what + " at line " + std::to_string(line) + " column " +
                    std::to_string(column));
    }

    void skip_space()
    {
        while (m_pos < m_text.size() && (m_text[m_pos] == ' ' || m_text[m_pos] == '\t' ||
                                         m_text[m_pos] == '\n' || m_text[m_pos] == '\r'))
            ++m_pos;
    }

    bool take(char c)
    {
        skip_space();
        if (m_pos < m_text.size() && m_text[m_pos] == c) {
            ++m_pos;
            return true;
        }
        return false;
    }

    void expect(char c)
    {
        if (!take(c))
            fail(std::string("expected '") + c + "'");
    }

    bool keyword(std::string_view word)
    {
        if (m_text.substr(m_pos, word.size()) == word) {
            m_pos += word.size();
            return true;
        }
        return false;
    }

    Json value(int depth)
    {
        if (depth > 256)
            fail("nesting too deep");
        skip_space();
        if (m_pos >= m_text.size())
            fail("unexpected end");
        const char c = m_text[m_pos];
        if (c == '{') {
            ++m_pos;
            Json o = Json::object();
            if (take('}'))
                return o;
            do {
                skip_space();
                if (m_pos >= m_text.size() || m_text[m_pos] != '"')
                    fail("expected a string key");
                std::string key = string();
                expect(':');
                o.set(std::move(key), value(depth + 1));
            } while (take(','));
            expect('}');
            return o;
        }
        if (c == '[') {
            ++m_pos;
            Json a = Json::array();
            if (take(']'))
                return a;
            do
                a.push_back(value(depth + 1));
            while (take(','));
            expect(']');
            return a;
        }
        if (c == '"')
            return Json(string());
        if (keyword("true"))
            return Json(true);
        if (keyword("false"))
            return Json(false);
        if (keyword("null"))
            return Json();
        return number();
    }

    static void put_utf8(std::string& out, uint32_t cp)
    {
        if (cp < 0x80) {
            out += char(cp);
        } else if (cp < 0x800) {
            out += char(0xC0 | (cp >> 6));
            out += char(0x80 | (cp & 0x3F));
        } else if (cp < 0x10000) {
            out += char(0xE0 | (cp >> 12));
            out += char(0x80 | ((cp >> 6) & 0x3F));
            out += char(0x80 | (cp & 0x3F));
        } else {
            out += char(0xF0 | (cp >> 18));
            out += char(0x80 | ((cp >> 12) & 0x3F));
            out += char(0x80 | ((cp >> 6) & 0x3F));
            out += char(0x80 | (cp & 0x3F));
        }
    }

    uint32_t hex4()
    {
        if (m_pos + 4 > m_text.size())
            fail("short \\u escape");
        uint32_t v = 0;
        for (int i = 0; i < 4; ++i) {
            const char h = m_text[m_pos++];
            v <<= 4;
            if (h >= '0' && h <= '9')
                v |= uint32_t(h - '0');
            else if (h >= 'a' && h <= 'f')
                v |= uint32_t(h - 'a' + 10);
            else if (h >= 'A' && h <= 'F')
                v |= uint32_t(h - 'A' + 10);
            else
                fail("bad \\u escape");
        }
        return v;
    }

    std::string string()
    {
        ++m_pos;  // opening quote
        std::string out;
        while (true) {
            if (m_pos >= m_text.size())
                fail("unterminated string");
            const char c = m_text[m_pos++];
            if (c == '"')
                return out;
            if (static_cast<unsigned char>(c) < 0x20)
                fail("control character in string");
            if (c != '\\') {
                out += c;
                continue;
            }
            if (m_pos >= m_text.size())
                fail("unterminated escape");
            const char e = m_text[m_pos++];
            switch (e) {
            case '"': out += '"'; break;
            case '\\': out += '\\'; break;
            case '/': out += '/'; break;
            case 'b': out += '\b'; break;
            case 'f': out += '\f'; break;
            case 'n': out += '\n'; break;
            case 'r': out += '\r'; break;
            case 't': out += '\t'; break;
            case 'u': {
                uint32_t cp = hex4();
                if (cp >= 0xD800 && cp < 0xDC00 && m_text.substr(m_pos, 2) == "\\u") {
                    m_pos += 2;
                    const uint32_t low = hex4();
                    cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
                }
                put_utf8(out, cp);
                break;
            }
            default: fail("bad escape");
            }
        }
    }

    Json number()
    {
        const size_t start = m_pos;
        if (m_pos < m_text.size() && m_text[m_pos] == '-')
            ++m_pos;
        bool is_int = true;
        auto digits = [&] {
            const size_t d0 = m_pos;
            while (m_pos < m_text.size() && m_text[m_pos] >= '0' && m_text[m_pos] <= '9')
                ++m_pos;
            return m_pos > d0;
        };
        if (!digits())
            fail("expected a value");
        if (m_pos < m_text.size() && m_text[m_pos] == '.') {
            ++m_pos;
            is_int = false;
            if (!digits())
                fail("bad number");
        }
        if (m_pos < m_text.size() && (m_text[m_pos] == 'e' || m_text[m_pos] == 'E')) {
            ++m_pos;
            is_int = false;
            if (m_pos < m_text.size() && (m_text[m_pos] == '+' || m_text[m_pos] == '-'))
                ++m_pos;
            if (!digits())
                fail("bad number");
        }
        const std::string token(m_text.substr(start, m_pos - start));
        if (is_int) {
            errno = 0;
            char* end = nullptr;
            const long long v = std::strtoll(token.c_str(), &end, 10);
            if (errno == 0)
                return Json(int64_t(v));
        }
        return Json(std::strtod(token.c_str(), nullptr));
    }

    std::string_view m_text;
    size_t m_pos = 0;
};

}  // namespace

Json Json::parse(std::string_view text) { return Parser(text).document(); }

}  // namespace mip
