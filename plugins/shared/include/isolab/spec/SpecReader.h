#pragma once
/// @file SpecReader.h
/// @brief The one strict reader of JSON spec files (the CSG, sweep and implicit-surface specs:
/// docs/csg-spec.md, docs/sweep-spec.md, docs/implicit-spec.md). nlohmann::json parses; this adds
/// what it lacks: every value is checked as it is read, every key an object does not declare is
/// refused, and a problem is one line naming the file and the JSON pointer (RFC 6901) of the value:
///
///     spec.json: /root/children/1/radius: must be positive (got -2)
///
/// Readers throw SpecError on bad input; readSpecFile and the readers' entry points turn it into a
/// failed Result, so no caller of a spec reader sees an exception. Qt-free.

#include <cstddef>
#include <filesystem>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "isolab/geom/Point2.h"
#include "isolab/geom/Point3.h"
#include "isolab/geom/Result.h"

namespace isolab::spec {

/// A bad value at a JSON pointer.
struct SpecError {
    std::string path;     ///< JSON pointer: "/root/children/1/radius"; "" is the whole document
    std::string message;  ///< "must be positive (got -2)"
};

/// The JSON pointer of member @p key of the value at @p path (escaped: "~" is "~0", "/" is "~1").
std::string childPath(const std::string& path, const std::string& key);
/// The JSON pointer of element @p index of the array at @p path.
std::string childPath(const std::string& path, std::size_t index);
/// A JSON pointer for messages: the whole document ("") reads "/".
std::string displayPath(const std::string& path);

/// A number for messages: shortest form that reads back ("0.5", "-2", "1e+06").
std::string formatNumber(double value);

/// The JSON type of @p json for messages: "a number", "a string", "an array", ...
const char* jsonKind(const nlohmann::json& json);

/// Bounds of a number: lo < x (exclusive) or lo <= x, and x <= hi.
struct Range {
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    bool loExclusive = false;
    static Range positive() { return {0, std::numeric_limits<double>::infinity(), true}; }
    static Range nonNegative() { return {0, std::numeric_limits<double>::infinity(), false}; }
    static Range between(double lo, double hi) { return {lo, hi, false}; }
};

/// A finite number in @p range; the message says which bound it breaks.
double checkedNumber(const nlohmann::json& json, const std::string& path, const Range& range = {});
/// An array of exactly @p n numbers (n = 0: any length >= 1), each in @p range.
std::vector<double> checkedNumbers(const nlohmann::json& json, const std::string& path, std::size_t n, const Range& range = {});
/// A string.
std::string checkedText(const nlohmann::json& json, const std::string& path);

/// Reads one JSON object: each accessor marks its key as known; finish() refuses the others.
class ObjectReader {
public:
    /// Fails unless @p json is an object.
    ObjectReader(const nlohmann::json& json, std::string path);

    const std::string& path() const { return m_path; }
    std::string pathOf(const std::string& key) const { return childPath(m_path, key); }

    /// Declares the object's keys up front and refuses any other now, before a value is read (so an
    /// unknown key is reported before the required key it may be a misspelling of).
    void allowOnly(const std::vector<std::string>& keys);

    /// Whether @p key is present (and marks it known).
    bool has(const std::string& key);
    /// The value of a required key.
    const nlohmann::json& required(const std::string& key);
    const nlohmann::json* optional(const std::string& key);

    double number(const std::string& key, std::optional<double> fallback = std::nullopt, const Range& range = {});
    int integer(const std::string& key, std::optional<int> fallback, int lo, int hi);
    bool boolean(const std::string& key, bool fallback);
    std::string text(const std::string& key, std::optional<std::string> fallback = std::nullopt);
    std::string choice(const std::string& key, const std::vector<std::string>& choices, std::optional<std::string> fallback = std::nullopt);
    std::vector<double> numbers(const std::string& key, std::size_t n, std::optional<std::vector<double>> fallback = std::nullopt,
                                const Range& range = {});
    /// An array of [u, v] pairs (at least @p minimum).
    std::vector<geom::Point2> points2(const std::string& key, std::size_t minimum);
    /// An array of [x, y, z] points (at least @p minimum).
    std::vector<geom::Point3> points3(const std::string& key, std::size_t minimum);

    /// Refuses keys no accessor asked for ("center": did you mean "centre"?).
    void finish() const;

private:
    /// An array of at least @p minimum arrays of @p n numbers.
    std::vector<std::vector<double>> tuples(const std::string& key, std::size_t minimum, std::size_t n, const char* what);

    const nlohmann::json& m_json;
    std::string m_path;
    std::set<std::string> m_known;
};

/// Parses a spec file: a missing file, unreadable text or malformed JSON is one diagnostic naming
/// the file (and line and column for syntax errors): "spec.json: not valid JSON: parse error at
/// line 3, column 1: ...".
Result<nlohmann::json> readSpecFile(const std::filesystem::path& file);

/// The diagnostic for a SpecError in @p file: message, location "file.json: /json/pointer".
Diagnostic specDiagnostic(const std::filesystem::path& file, const SpecError& error);

}  // namespace isolab::spec
