#pragma once
/// @file SpecReader.h
/// @brief Strict reading of JSON spec files (the CSG and sweep specs, docs/csg-spec.md and
/// docs/sweep-spec.md): every value is checked as it is read, every key an object does not declare
/// is refused, and a problem is one line naming the JSON path ("$.root.children[1].radius: must be
/// > 0 (got -2)"). Shared by the primitives and sweeps plugins; Qt-free.
///
/// Readers throw SpecError on bad input; readSpecFile and the plugins' entry points turn it into a
/// failed Result, so no caller sees an exception.

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "isolab/geom/Point2.h"
#include "isolab/geom/Point3.h"
#include "isolab/geom/Result.h"
#include "isolab/geom/Transform.h"

namespace isolab::spec {

/// A bad value at a JSON path.
struct SpecError {
    std::string path;     ///< "$.root.children[1].radius"
    std::string message;  ///< "must be > 0 (got -2)"
};

/// A number for messages: shortest form that reads back ("0.5", "-2", "1e+06").
inline std::string formatNumber(double value) {
    std::ostringstream s;
    s.precision(15);
    s << value;
    return s.str();
}

/// The JSON type of @p json for messages: "a number", "text", "an array", ...
inline const char* jsonKind(const nlohmann::json& json) {
    switch (json.type()) {
        case nlohmann::json::value_t::null: return "null";
        case nlohmann::json::value_t::boolean: return "a boolean";
        case nlohmann::json::value_t::number_integer:
        case nlohmann::json::value_t::number_unsigned:
        case nlohmann::json::value_t::number_float: return "a number";
        case nlohmann::json::value_t::string: return "text";
        case nlohmann::json::value_t::array: return "an array";
        case nlohmann::json::value_t::object: return "an object";
        default: return "something else";
    }
}

/// Bounds of a number: lo < x (exclusive) or lo <= x, and x <= hi.
struct Range {
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    bool loExclusive = false;
    static Range positive() { return {0, std::numeric_limits<double>::infinity(), true}; }
    static Range nonNegative() { return {0, std::numeric_limits<double>::infinity(), false}; }
    static Range between(double lo, double hi) { return {lo, hi, false}; }
};

/// Checks a number against @p range; the message says which bound it breaks.
inline double checkedNumber(const nlohmann::json& json, const std::string& path, const Range& range) {
    if (!json.is_number()) throw SpecError{path, std::string("must be a number, not ") + jsonKind(json)};
    const double x = json.get<double>();
    if (!std::isfinite(x)) throw SpecError{path, "must be finite"};
    if (range.loExclusive ? !(x > range.lo) : !(x >= range.lo))
        throw SpecError{path, std::string("must be ") + (range.loExclusive ? "> " : ">= ") + formatNumber(range.lo) + " (got " + formatNumber(x) + ")"};
    if (!(x <= range.hi)) throw SpecError{path, "must be <= " + formatNumber(range.hi) + " (got " + formatNumber(x) + ")"};
    return x;
}

/// An array of exactly @p n numbers (n = 0: any length ≥ 1), each in @p range.
inline std::vector<double> checkedNumbers(const nlohmann::json& json, const std::string& path, std::size_t n, const Range& range = {}) {
    if (!json.is_array()) throw SpecError{path, std::string("must be an array of numbers, not ") + jsonKind(json)};
    if (n != 0 && json.size() != n) throw SpecError{path, "must have " + std::to_string(n) + " numbers (got " + std::to_string(json.size()) + ")"};
    if (json.empty()) throw SpecError{path, "must not be empty"};
    std::vector<double> out;
    for (std::size_t i = 0; i < json.size(); ++i) out.push_back(checkedNumber(json[i], path + "[" + std::to_string(i) + "]", range));
    return out;
}

/// Reads one JSON object: each accessor marks its key as known; finish() refuses the others.
class ObjectReader {
public:
    ObjectReader(const nlohmann::json& json, std::string path) : m_json(json), m_path(std::move(path)) {
        if (!json.is_object()) throw SpecError{m_path, std::string("must be an object, not ") + jsonKind(json)};
    }

    const std::string& path() const { return m_path; }
    std::string pathOf(const std::string& key) const { return m_path + "." + key; }

    /// Whether @p key is present (and marks it known).
    bool has(const std::string& key) {
        m_known.insert(key);
        return m_json.contains(key);
    }
    /// The value of a required key.
    const nlohmann::json& required(const std::string& key) {
        if (!has(key)) throw SpecError{m_path, "missing required key '" + key + "'"};
        return m_json.at(key);
    }
    const nlohmann::json* optional(const std::string& key) { return has(key) ? &m_json.at(key) : nullptr; }

    double number(const std::string& key, std::optional<double> fallback = std::nullopt, const Range& range = {}) {
        if (const auto* j = fallback ? optional(key) : &required(key)) return checkedNumber(*j, pathOf(key), range);
        return *fallback;
    }
    int integer(const std::string& key, std::optional<int> fallback, int lo, int hi) {
        const nlohmann::json* j = fallback ? optional(key) : &required(key);
        if (!j) return *fallback;
        if (!j->is_number_integer() && !(j->is_number_float() && std::floor(j->get<double>()) == j->get<double>()))
            throw SpecError{pathOf(key), std::string("must be a whole number, not ") + (j->is_number() ? formatNumber(j->get<double>()) : jsonKind(*j))};
        return static_cast<int>(checkedNumber(*j, pathOf(key), Range::between(lo, hi)));
    }
    bool boolean(const std::string& key, bool fallback) {
        const nlohmann::json* j = optional(key);
        if (!j) return fallback;
        if (!j->is_boolean()) throw SpecError{pathOf(key), std::string("must be true or false, not ") + jsonKind(*j)};
        return j->get<bool>();
    }
    std::string text(const std::string& key, std::optional<std::string> fallback = std::nullopt) {
        const nlohmann::json* j = fallback ? optional(key) : &required(key);
        if (!j) return *fallback;
        if (!j->is_string()) throw SpecError{pathOf(key), std::string("must be text, not ") + jsonKind(*j)};
        return j->get<std::string>();
    }
    std::string choice(const std::string& key, const std::vector<std::string>& choices, std::optional<std::string> fallback = std::nullopt) {
        const std::string value = text(key, fallback);
        for (const auto& c : choices)
            if (c == value) return value;
        throw SpecError{pathOf(key), "must be one of " + joined(choices) + " (got '" + value + "')"};
    }
    std::vector<double> numbers(const std::string& key, std::size_t n, std::optional<std::vector<double>> fallback = std::nullopt,
                                const Range& range = {}) {
        const nlohmann::json* j = fallback ? optional(key) : &required(key);
        if (!j) return *fallback;
        return checkedNumbers(*j, pathOf(key), n, range);
    }
    /// An array of [u, v] pairs (at least @p minimum).
    std::vector<geom::Point2> points2(const std::string& key, std::size_t minimum) {
        const nlohmann::json& j = required(key);
        const std::string p = pathOf(key);
        if (!j.is_array()) throw SpecError{p, std::string("must be an array of [u, v] points, not ") + jsonKind(j)};
        if (j.size() < minimum) throw SpecError{p, "needs at least " + std::to_string(minimum) + " points (got " + std::to_string(j.size()) + ")"};
        std::vector<geom::Point2> out;
        for (std::size_t i = 0; i < j.size(); ++i) {
            const auto xy = checkedNumbers(j[i], p + "[" + std::to_string(i) + "]", 2);
            out.push_back({xy[0], xy[1]});
        }
        return out;
    }
    /// An array of [x, y, z] points (at least @p minimum).
    std::vector<geom::Point3> points3(const std::string& key, std::size_t minimum) {
        const nlohmann::json& j = required(key);
        const std::string p = pathOf(key);
        if (!j.is_array()) throw SpecError{p, std::string("must be an array of [x, y, z] points, not ") + jsonKind(j)};
        if (j.size() < minimum) throw SpecError{p, "needs at least " + std::to_string(minimum) + " points (got " + std::to_string(j.size()) + ")"};
        std::vector<geom::Point3> out;
        for (std::size_t i = 0; i < j.size(); ++i) {
            const auto xyz = checkedNumbers(j[i], p + "[" + std::to_string(i) + "]", 3);
            out.push_back({xyz[0], xyz[1], xyz[2]});
        }
        return out;
    }

    /// Refuses keys no accessor asked for.
    void finish() const {
        for (auto it = m_json.begin(); it != m_json.end(); ++it)
            if (!m_known.count(it.key())) {
                std::vector<std::string> known(m_known.begin(), m_known.end());
                throw SpecError{pathOf(it.key()), "unknown key (expected " + joined(known) + ")"};
            }
    }

private:
    static std::string joined(const std::vector<std::string>& words) {
        std::string s;
        for (const auto& w : words) s += (s.empty() ? "" : ", ") + w;
        return s;
    }
    const nlohmann::json& m_json;
    std::string m_path;
    std::set<std::string> m_known;
};

/// A placement (worldFromObject) from
///   {"translate": [x, y, z], "rotate": {"axis": [x, y, z], "angle_deg": a}, "scale": s | [sx, sy, sz]}
/// applied scale first, then rotate, then translate; "rotate" may also be an array of such
/// rotations, applied in order. Or {"matrix": [16 numbers, row-major]} alone (must be invertible).
inline geom::Transform readTransform(const nlohmann::json& json, const std::string& path) {
    ObjectReader r(json, path);
    if (r.has("matrix")) {
        const auto m = r.numbers("matrix", 16);
        if (r.has("translate") || r.has("rotate") || r.has("scale"))
            throw SpecError{r.pathOf("matrix"), "cannot be combined with translate, rotate or scale"};
        r.finish();
        geom::Matrix4 matrix;
        for (int row = 0; row < 4; ++row)
            for (int col = 0; col < 4; ++col) matrix(row, col) = m[static_cast<std::size_t>(row * 4 + col)];
        auto t = geom::Transform::fromMatrix(matrix);
        if (!t) throw SpecError{r.pathOf("matrix"), "is singular (no inverse)"};
        return *t;
    }
    geom::Transform scale;
    if (const auto* s = r.optional("scale")) {
        const Range nonZero{};
        std::vector<double> f = s->is_number() ? std::vector<double>(3, checkedNumber(*s, r.pathOf("scale"), nonZero))
                                               : checkedNumbers(*s, r.pathOf("scale"), 3, nonZero);
        for (double x : f)
            if (x == 0) throw SpecError{r.pathOf("scale"), "must not be zero"};
        scale = geom::Transform::scale(f[0], f[1], f[2]);
    }
    geom::Transform rotate;
    if (const auto* rot = r.optional("rotate")) {
        auto one = [](const nlohmann::json& j, const std::string& p) {
            ObjectReader rr(j, p);
            const auto axis = rr.numbers("axis", 3);
            const double angle = rr.number("angle_deg");
            rr.finish();
            if (axis[0] == 0 && axis[1] == 0 && axis[2] == 0) throw SpecError{rr.pathOf("axis"), "must not be zero"};
            return geom::Transform::rotate(angle * 3.14159265358979323846 / 180, {axis[0], axis[1], axis[2]});
        };
        if (rot->is_array()) {
            for (std::size_t i = 0; i < rot->size(); ++i) rotate = one((*rot)[i], r.pathOf("rotate") + "[" + std::to_string(i) + "]") * rotate;
        } else {
            rotate = one(*rot, r.pathOf("rotate"));
        }
    }
    geom::Transform translate;
    if (r.has("translate")) {
        const auto d = r.numbers("translate", 3);
        translate = geom::Transform::translate({d[0], d[1], d[2]});
    }
    r.finish();
    return translate * rotate * scale;
}

/// Parses a spec file: a missing file, unreadable text or malformed JSON is one diagnostic naming
/// the file (and line and column for syntax errors).
inline Result<nlohmann::json> readSpecFile(const std::filesystem::path& file) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) return Result<nlohmann::json>::failure("no such spec file", file.string());
    std::ifstream in(file);
    if (!in) return Result<nlohmann::json>::failure("cannot open the spec file", file.string());
    try {
        return nlohmann::json::parse(in);
    } catch (const nlohmann::json::parse_error& e) {
        return Result<nlohmann::json>::failure(std::string("not valid JSON: ") + e.what(), file.string());
    }
}

/// The diagnostic for a SpecError in @p file: "file.json: $.path: message".
inline Diagnostic specDiagnostic(const std::filesystem::path& file, const SpecError& error) {
    return {Severity::Error, error.message, file.string() + ": " + error.path};
}

}  // namespace isolab::spec
