// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Just enough JSON for mipkit's machine-readable outputs and for tools reading
// each other's: a value type, a strict parser (RFC 8259, UTF-8 passed through)
// and a serializer that writes keys in insertion order and numbers so they read
// back exactly (integers as integers, doubles with 17 significant digits).

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace mip {

class Json {
public:
    using Array = std::vector<Json>;
    using Object = std::vector<std::pair<std::string, Json>>;  // insertion order

    Json() = default;  // null
    Json(std::nullptr_t) {}
    Json(bool b) : m_value(b) {}
    Json(int v) : m_value(int64_t(v)) {}
    Json(int64_t v) : m_value(v) {}
    Json(uint64_t v);  // throws mip::Error above INT64_MAX
    Json(double v) : m_value(v) {}
    Json(const char* s) : m_value(std::string(s)) {}
    Json(std::string s) : m_value(std::move(s)) {}
    Json(std::string_view s) : m_value(std::string(s)) {}
    Json(Array a) : m_value(std::move(a)) {}
    Json(Object o) : m_value(std::move(o)) {}

    static Json object() { return Json(Object{}); }
    static Json array() { return Json(Array{}); }

    bool is_null() const { return std::holds_alternative<std::monostate>(m_value); }
    bool is_bool() const { return std::holds_alternative<bool>(m_value); }
    bool is_number() const
    {
        return std::holds_alternative<int64_t>(m_value) || std::holds_alternative<double>(m_value);
    }
    bool is_integer() const { return std::holds_alternative<int64_t>(m_value); }
    bool is_string() const { return std::holds_alternative<std::string>(m_value); }
    bool is_array() const { return std::holds_alternative<Array>(m_value); }
    bool is_object() const { return std::holds_alternative<Object>(m_value); }

    // Accessors throw mip::Error on a type mismatch.
    bool as_bool() const;
    int64_t as_int() const;
    double as_double() const;
    const std::string& as_string() const;
    const Array& as_array() const;
    const Object& as_object() const;

    // Object member, or nullptr.
    const Json* find(std::string_view key) const;
    // Object member; throws mip::Error naming the key when missing.
    const Json& at(std::string_view key) const;

    // Appends to an array / sets (or adds) an object member.
    Json& push_back(Json value);
    Json& set(std::string key, Json value);

    // Compact when indent < 0, else pretty with that many spaces.
    std::string dump(int indent = 2) const;
    // Throws mip::Error("JSON: ... at line L column C").
    static Json parse(std::string_view text);

private:
    void dump_to(std::string& out, int indent, int depth) const;
    std::variant<std::monostate, bool, int64_t, double, std::string, Array, Object> m_value;
};

}  // namespace mip
