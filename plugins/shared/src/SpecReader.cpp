// The strict spec reader (SpecReader.h). nlohmann::json parses and escapes JSON pointers; what is
// written here is what no library gives: range and type checks with messages, and the refusal of
// keys an object does not declare.
#include "isolab/spec/SpecReader.h"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace isolab::spec {

namespace {

using json = nlohmann::json;

std::string joined(const std::vector<std::string>& words) {
    std::string s;
    for (const auto& w : words) s += (s.empty() ? "" : ", ") + w;
    return s;
}

/// Spellings the specs do not use, and the key meant (the specs spell British English).
std::string spellingHint(const std::string& key, const std::set<std::string>& known) {
    static const std::map<std::string, std::string> kMeant{{"center", "centre"}, {"color", "colour"}};
    const auto it = kMeant.find(key);
    return it != kMeant.end() && known.count(it->second) ? " (did you mean \"" + it->second + "\"?)" : "";
}

}  // namespace

std::string childPath(const std::string& path, const std::string& key) { return (json::json_pointer(path) / key).to_string(); }

std::string childPath(const std::string& path, std::size_t index) { return (json::json_pointer(path) / index).to_string(); }

std::string displayPath(const std::string& path) { return path.empty() ? "/" : path; }

std::string formatNumber(double value) {
    std::ostringstream s;
    s.precision(15);
    s << value;
    return s.str();
}

const char* jsonKind(const json& j) {
    switch (j.type()) {
        case json::value_t::null: return "null";
        case json::value_t::boolean: return "a boolean";
        case json::value_t::number_integer:
        case json::value_t::number_unsigned:
        case json::value_t::number_float: return "a number";
        case json::value_t::string: return "a string";
        case json::value_t::array: return "an array";
        case json::value_t::object: return "an object";
        default: return "something else";
    }
}

double checkedNumber(const json& j, const std::string& path, const Range& range) {
    if (!j.is_number()) throw SpecError{path, std::string("must be a number, not ") + jsonKind(j)};
    const double x = j.get<double>();
    if (!std::isfinite(x)) throw SpecError{path, "must be finite"};
    if (range.loExclusive ? !(x > range.lo) : !(x >= range.lo)) {
        const std::string bound = range.lo == 0 && range.loExclusive ? "positive"
                                                                     : (range.loExclusive ? "> " : ">= ") + formatNumber(range.lo);
        throw SpecError{path, "must be " + bound + " (got " + formatNumber(x) + ")"};
    }
    if (!(x <= range.hi)) throw SpecError{path, "must be <= " + formatNumber(range.hi) + " (got " + formatNumber(x) + ")"};
    return x;
}

std::vector<double> checkedNumbers(const json& j, const std::string& path, std::size_t n, const Range& range) {
    if (!j.is_array()) throw SpecError{path, std::string("must be an array of numbers, not ") + jsonKind(j)};
    if (n != 0 && j.size() != n) throw SpecError{path, "must have " + std::to_string(n) + " numbers (got " + std::to_string(j.size()) + ")"};
    if (j.empty()) throw SpecError{path, "must not be empty"};
    std::vector<double> out;
    for (std::size_t i = 0; i < j.size(); ++i) out.push_back(checkedNumber(j[i], childPath(path, i), range));
    return out;
}

std::string checkedText(const json& j, const std::string& path) {
    if (!j.is_string()) throw SpecError{path, std::string("must be a string, not ") + jsonKind(j)};
    return j.get<std::string>();
}

ObjectReader::ObjectReader(const json& j, std::string path) : m_json(j), m_path(std::move(path)) {
    if (!j.is_object()) throw SpecError{m_path, std::string("must be an object, not ") + jsonKind(j)};
}

void ObjectReader::allowOnly(const std::vector<std::string>& keys) {
    m_known.insert(keys.begin(), keys.end());
    finish();
}

bool ObjectReader::has(const std::string& key) {
    m_known.insert(key);
    return m_json.contains(key);
}

const json& ObjectReader::required(const std::string& key) {
    if (!has(key)) throw SpecError{m_path, "missing required key \"" + key + "\""};
    return m_json.at(key);
}

const json* ObjectReader::optional(const std::string& key) { return has(key) ? &m_json.at(key) : nullptr; }

double ObjectReader::number(const std::string& key, std::optional<double> fallback, const Range& range) {
    if (const auto* j = fallback ? optional(key) : &required(key)) return checkedNumber(*j, pathOf(key), range);
    return *fallback;
}

int ObjectReader::integer(const std::string& key, std::optional<int> fallback, int lo, int hi) {
    const json* j = fallback ? optional(key) : &required(key);
    if (!j) return *fallback;
    if (!j->is_number_integer() && !(j->is_number_float() && std::floor(j->get<double>()) == j->get<double>()))
        throw SpecError{pathOf(key), std::string("must be a whole number, not ") + (j->is_number() ? formatNumber(j->get<double>()) : jsonKind(*j))};
    return static_cast<int>(checkedNumber(*j, pathOf(key), Range::between(lo, hi)));
}

bool ObjectReader::boolean(const std::string& key, bool fallback) {
    const json* j = optional(key);
    if (!j) return fallback;
    if (!j->is_boolean()) throw SpecError{pathOf(key), std::string("must be true or false, not ") + jsonKind(*j)};
    return j->get<bool>();
}

std::string ObjectReader::text(const std::string& key, std::optional<std::string> fallback) {
    const json* j = fallback ? optional(key) : &required(key);
    if (!j) return *fallback;
    return checkedText(*j, pathOf(key));
}

std::string ObjectReader::choice(const std::string& key, const std::vector<std::string>& choices, std::optional<std::string> fallback) {
    const std::string value = text(key, fallback);
    for (const auto& c : choices)
        if (c == value) return value;
    throw SpecError{pathOf(key), "must be one of " + joined(choices) + " (got \"" + value + "\")"};
}

std::vector<double> ObjectReader::numbers(const std::string& key, std::size_t n, std::optional<std::vector<double>> fallback,
                                          const Range& range) {
    const json* j = fallback ? optional(key) : &required(key);
    if (!j) return *fallback;
    return checkedNumbers(*j, pathOf(key), n, range);
}

std::vector<std::vector<double>> ObjectReader::tuples(const std::string& key, std::size_t minimum, std::size_t n, const char* what) {
    const json& j = required(key);
    const std::string p = pathOf(key);
    if (!j.is_array()) throw SpecError{p, std::string("must be an array of ") + what + " points, not " + jsonKind(j)};
    if (j.size() < minimum) throw SpecError{p, "needs at least " + std::to_string(minimum) + " points (got " + std::to_string(j.size()) + ")"};
    std::vector<std::vector<double>> out;
    for (std::size_t i = 0; i < j.size(); ++i) out.push_back(checkedNumbers(j[i], childPath(p, i), n));
    return out;
}

std::vector<geom::Point2> ObjectReader::points2(const std::string& key, std::size_t minimum) {
    std::vector<geom::Point2> out;
    for (const auto& xy : tuples(key, minimum, 2, "[u, v]")) out.push_back({xy[0], xy[1]});
    return out;
}

std::vector<geom::Point3> ObjectReader::points3(const std::string& key, std::size_t minimum) {
    std::vector<geom::Point3> out;
    for (const auto& xyz : tuples(key, minimum, 3, "[x, y, z]")) out.push_back({xyz[0], xyz[1], xyz[2]});
    return out;
}

void ObjectReader::finish() const {
    for (auto it = m_json.begin(); it != m_json.end(); ++it)
        if (!m_known.count(it.key())) {
            const std::vector<std::string> known(m_known.begin(), m_known.end());
            throw SpecError{pathOf(it.key()), "unknown key" + spellingHint(it.key(), m_known) + " (expected " + joined(known) + ")"};
        }
}

Result<json> readSpecFile(const std::filesystem::path& file) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) return Result<json>::failure("no such spec file", file.string());
    std::ifstream in(file, std::ios::binary);
    if (!in) return Result<json>::failure("cannot open the spec file", file.string());
    try {
        return json::parse(in);
    } catch (const json::parse_error& e) {
        // what() is "[json.exception.parse_error.101] parse error at line 1, ...": keep the part for people.
        std::string what = e.what();
        if (const auto p = what.find("] "); what.rfind("[json.exception", 0) == 0 && p != std::string::npos) what = what.substr(p + 2);
        return Result<json>::failure("not valid JSON: " + what, file.string());
    }
}

Diagnostic specDiagnostic(const std::filesystem::path& file, const SpecError& error) {
    return {Severity::Error, error.message, file.string() + ": " + displayPath(error.path)};
}

}  // namespace isolab::spec
