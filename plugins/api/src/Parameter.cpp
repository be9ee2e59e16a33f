// Declarative parameters: builders, typed access and validation with messages naming the parameter.
#include "isolab/plugin/Parameter.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <set>
#include <sstream>

namespace isolab::plugin {

namespace {

std::string number(double d) {
    std::ostringstream s;
    s.precision(17);
    s << d;
    // Prefer the short form when it reads back the same value.
    std::ostringstream shortForm;
    shortForm << d;
    return std::stod(shortForm.str()) == d ? shortForm.str() : s.str();
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

std::string joined(const std::vector<std::string>& items, const char* separator = ", ") {
    std::string out;
    for (const auto& item : items) {
        if (!out.empty()) out += separator;
        out += item;
    }
    return out;
}

bool validName(const std::string& name) {
    if (name.empty() || !std::islower(static_cast<unsigned char>(name[0]))) return false;
    return std::all_of(name.begin(), name.end(), [](char c) {
        return std::islower(static_cast<unsigned char>(c)) || std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '_';
    });
}

std::string lower(std::string s) {
    for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

bool endsWith(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// Range check of one number; empty when fine.
std::string rangeProblem(const ParameterSpec& spec, double v) {
    if (!std::isfinite(v)) return "needs a finite number, not " + number(v);
    const bool belowMin = spec.minimum && (spec.exclusiveMinimum ? v <= *spec.minimum : v < *spec.minimum);
    const bool aboveMax = spec.maximum && (spec.exclusiveMaximum ? v >= *spec.maximum : v > *spec.maximum);
    if (belowMin || aboveMax) return number(v) + " is outside the " + describeConstraints(spec);
    return {};
}

Diagnostic problem(const ParameterSpec& spec, const std::string& what, const std::string& owner = {}) {
    return {Severity::Error, "parameter '" + spec.name + "' " + what, owner};
}

}  // namespace

std::string formatValue(const Value& value) {
    struct Visitor {
        std::string operator()(bool b) const { return b ? "true" : "false"; }
        std::string operator()(std::int64_t i) const { return std::to_string(i); }
        std::string operator()(double d) const { return number(d); }
        std::string operator()(const std::string& s) const { return s; }
        std::string operator()(const Vec3& v) const { return number(v[0]) + "," + number(v[1]) + "," + number(v[2]); }
        std::string operator()(const std::vector<double>& list) const {
            std::string out;
            for (double d : list) out += (out.empty() ? "" : ",") + number(d);
            return out;
        }
        std::string operator()(const NodeRef& r) const { return "node " + std::to_string(r.id); }
    };
    return std::visit(Visitor{}, value);
}

const char* valueKindName(const Value& value) {
    static constexpr const char* kNames[] = {"a boolean", "a whole number", "a number", "text",
                                             "a 3-vector", "a list of numbers", "a node"};
    return kNames[value.index()];
}

const char* parameterTypeName(ParameterType type) {
    switch (type) {
        case ParameterType::Bool: return "bool";
        case ParameterType::Int: return "int";
        case ParameterType::Double: return "double";
        case ParameterType::String: return "string";
        case ParameterType::Enum: return "enum";
        case ParameterType::Path: return "path";
        case ParameterType::Vector3: return "vec3";
        case ParameterType::DoubleList: return "double-list";
        case ParameterType::NodeRef: return "node-ref";
    }
    return "?";
}

ParameterSpec& ParameterSpec::withLabel(std::string text) { label = std::move(text); return *this; }
ParameterSpec& ParameterSpec::withHelp(std::string text) { help = std::move(text); return *this; }
ParameterSpec& ParameterSpec::withUnits(std::string text) { units = std::move(text); return *this; }
ParameterSpec& ParameterSpec::withRange(double lo, double hi, bool exclusiveLo, bool exclusiveHi) {
    minimum = lo;
    maximum = hi;
    exclusiveMinimum = exclusiveLo;
    exclusiveMaximum = exclusiveHi;
    return *this;
}
ParameterSpec& ParameterSpec::withMinimum(double lo, bool exclusive) { minimum = lo; exclusiveMinimum = exclusive; return *this; }
ParameterSpec& ParameterSpec::withMaximum(double hi, bool exclusive) { maximum = hi; exclusiveMaximum = exclusive; return *this; }
ParameterSpec& ParameterSpec::withExtensions(std::vector<std::string> list) {
    extensions.clear();
    for (auto& e : list) extensions.push_back(lower(std::move(e)));
    return *this;
}
ParameterSpec& ParameterSpec::withNodeType(std::string typeName) { nodeType = std::move(typeName); return *this; }
ParameterSpec& ParameterSpec::withListShape(std::size_t multiple, std::optional<std::size_t> size) {
    listMultiple = multiple;
    listSize = size;
    return *this;
}
ParameterSpec& ParameterSpec::withShortName(char c) { shortName = c; return *this; }
ParameterSpec& ParameterSpec::makeOptional() { optional = true; return *this; }

namespace param {
namespace {
ParameterSpec make(std::string name, ParameterType type, std::optional<Value> defaultValue) {
    ParameterSpec spec;
    spec.name = std::move(name);
    spec.type = type;
    spec.defaultValue = std::move(defaultValue);
    return spec;
}
template <class T>
std::optional<Value> opt(const std::optional<T>& v) {
    return v ? std::optional<Value>(Value(*v)) : std::nullopt;
}
}  // namespace
ParameterSpec boolean(std::string name, bool defaultValue) { return make(std::move(name), ParameterType::Bool, Value(defaultValue)); }
ParameterSpec integer(std::string name, std::optional<std::int64_t> defaultValue) { return make(std::move(name), ParameterType::Int, opt(defaultValue)); }
ParameterSpec real(std::string name, std::optional<double> defaultValue) { return make(std::move(name), ParameterType::Double, opt(defaultValue)); }
ParameterSpec text(std::string name, std::optional<std::string> defaultValue) { return make(std::move(name), ParameterType::String, opt(defaultValue)); }
ParameterSpec choice(std::string name, std::vector<std::string> choices, std::optional<std::string> defaultValue) {
    auto spec = make(std::move(name), ParameterType::Enum, opt(defaultValue));
    spec.choices = std::move(choices);
    return spec;
}
ParameterSpec path(std::string name, PathRole role, std::optional<std::string> defaultValue) {
    auto spec = make(std::move(name), ParameterType::Path, opt(defaultValue));
    spec.pathRole = role;
    return spec;
}
ParameterSpec vec3(std::string name, std::optional<Vec3> defaultValue) { return make(std::move(name), ParameterType::Vector3, opt(defaultValue)); }
ParameterSpec doubleList(std::string name, std::optional<std::vector<double>> defaultValue) {
    return make(std::move(name), ParameterType::DoubleList, opt(defaultValue));
}
ParameterSpec nodeRef(std::string name, std::string nodeType) {
    auto spec = make(std::move(name), ParameterType::NodeRef, std::nullopt);
    spec.nodeType = std::move(nodeType);
    return spec;
}
}  // namespace param

const Value* ParameterValues::find(const std::string& name) const {
    auto it = m_values.find(name);
    return it == m_values.end() ? nullptr : &it->second;
}

namespace {
template <class T>
const T& typed(const ParameterValues& values, const std::string& name) {
    const Value* v = values.find(name);
    ISOLAB_CHECK(v != nullptr && std::holds_alternative<T>(*v));
    return std::get<T>(*v);
}
}  // namespace

bool ParameterValues::getBool(const std::string& name) const { return typed<bool>(*this, name); }
std::int64_t ParameterValues::getInt(const std::string& name) const { return typed<std::int64_t>(*this, name); }
double ParameterValues::getDouble(const std::string& name) const {
    const Value* v = find(name);
    ISOLAB_CHECK(v != nullptr);
    if (auto i = std::get_if<std::int64_t>(v)) return static_cast<double>(*i);
    return typed<double>(*this, name);
}
const std::string& ParameterValues::getString(const std::string& name) const { return typed<std::string>(*this, name); }
Vec3 ParameterValues::getVec3(const std::string& name) const { return typed<Vec3>(*this, name); }
const std::vector<double>& ParameterValues::getList(const std::string& name) const { return typed<std::vector<double>>(*this, name); }
NodeRef ParameterValues::getNodeRef(const std::string& name) const { return typed<NodeRef>(*this, name); }

const ParameterSpec* findParameter(const std::vector<ParameterSpec>& specs, std::string_view name) {
    for (const auto& s : specs)
        if (s.name == name) return &s;
    return nullptr;
}

std::string describeConstraints(const ParameterSpec& spec) {
    if (spec.type == ParameterType::Enum) return "one of " + joined(spec.choices);
    if (spec.type == ParameterType::Path && !spec.extensions.empty()) return "extension " + joined(spec.extensions, ", ");
    if (spec.type == ParameterType::NodeRef && !spec.nodeType.empty()) return "a '" + spec.nodeType + "' node";
    std::string out;
    if (spec.minimum || spec.maximum) {
        out = "range ";
        out += spec.minimum ? (spec.exclusiveMinimum ? "(" : "[") + number(*spec.minimum) : std::string("(-inf");
        out += ", ";
        out += spec.maximum ? number(*spec.maximum) + (spec.exclusiveMaximum ? ")" : "]") : std::string("inf)");
    }
    if (spec.type == ParameterType::DoubleList) {
        std::string shape;
        if (spec.listSize) shape = std::to_string(*spec.listSize) + " numbers";
        else if (spec.listMultiple > 1) shape = "a multiple of " + std::to_string(spec.listMultiple) + " numbers";
        if (!shape.empty()) out = out.empty() ? shape : shape + ", " + out;
    }
    return out;
}

Result<Value> checkParameterValue(const ParameterSpec& spec, const Value& value) {
    auto wrongType = [&](const char* wanted) {
        return Result<Value>::failure(problem(spec, std::string("needs ") + wanted + ", not " + valueKindName(value) +
                                                       " (" + formatValue(value) + ")").message);
    };
    auto checkNumber = [&](double d) -> std::optional<Result<Value>> {
        if (auto p = rangeProblem(spec, d); !p.empty()) return Result<Value>::failure(problem(spec, p).message);
        return std::nullopt;
    };
    switch (spec.type) {
        case ParameterType::Bool:
            if (!std::holds_alternative<bool>(value)) return wrongType("true or false");
            return value;
        case ParameterType::Int: {
            const auto* i = std::get_if<std::int64_t>(&value);
            if (!i) return wrongType("a whole number");
            if (auto bad = checkNumber(static_cast<double>(*i))) return *bad;
            return value;
        }
        case ParameterType::Double: {
            double d;
            if (const auto* i = std::get_if<std::int64_t>(&value)) d = static_cast<double>(*i);
            else if (const auto* r = std::get_if<double>(&value)) d = *r;
            else return wrongType("a number");
            if (auto bad = checkNumber(d)) return *bad;
            return Value(d);
        }
        case ParameterType::String:
            if (!std::holds_alternative<std::string>(value)) return wrongType("text");
            return value;
        case ParameterType::Enum: {
            const auto* s = std::get_if<std::string>(&value);
            if (!s) return wrongType("a choice");
            if (std::find(spec.choices.begin(), spec.choices.end(), *s) == spec.choices.end())
                return Result<Value>::failure(problem(spec, quoted(*s) + " is not " + describeConstraints(spec)).message);
            return value;
        }
        case ParameterType::Path: {
            const auto* s = std::get_if<std::string>(&value);
            if (!s) return wrongType("a path");
            if (s->empty()) return Result<Value>::failure(problem(spec, "needs a path, not an empty string").message);
            if (!spec.extensions.empty()) {
                const std::string l = lower(*s);
                if (std::none_of(spec.extensions.begin(), spec.extensions.end(), [&](const std::string& e) { return endsWith(l, e); }))
                    return Result<Value>::failure(problem(spec, quoted(*s) + " needs the " + describeConstraints(spec)).message);
            }
            return value;
        }
        case ParameterType::Vector3: {
            Vec3 v;
            if (const auto* p = std::get_if<Vec3>(&value)) v = *p;
            else if (const auto* l = std::get_if<std::vector<double>>(&value); l && l->size() == 3) v = {(*l)[0], (*l)[1], (*l)[2]};
            else return wrongType("three numbers");
            for (double d : v)
                if (auto bad = checkNumber(d)) return *bad;
            return Value(v);
        }
        case ParameterType::DoubleList: {
            std::vector<double> list;
            if (const auto* l = std::get_if<std::vector<double>>(&value)) list = *l;
            else if (const auto* p = std::get_if<Vec3>(&value)) list.assign(p->begin(), p->end());
            else return wrongType("a list of numbers");
            if (spec.listSize && list.size() != *spec.listSize)
                return Result<Value>::failure(problem(spec, "needs " + std::to_string(*spec.listSize) + " numbers, not " + std::to_string(list.size())).message);
            if (spec.listMultiple > 1 && list.size() % spec.listMultiple != 0)
                return Result<Value>::failure(problem(spec, "needs a multiple of " + std::to_string(spec.listMultiple) + " numbers, not " + std::to_string(list.size())).message);
            for (double d : list)
                if (auto bad = checkNumber(d)) return *bad;
            return Value(list);
        }
        case ParameterType::NodeRef:
            if (const auto* i = std::get_if<std::int64_t>(&value); i && *i > 0) return Value(NodeRef{static_cast<NodeId>(*i)});
            if (!std::holds_alternative<NodeRef>(value)) return wrongType("a node");
            return value;
    }
    return wrongType("a value");
}

Result<ParameterValues> validateParameters(const std::vector<ParameterSpec>& specs, const ParameterValues& given,
                                           const std::string& owner) {
    std::vector<Diagnostic> problems;
    ParameterValues out;
    for (const auto& [name, value] : given.all()) {
        const ParameterSpec* spec = findParameter(specs, name);
        if (!spec) {
            std::vector<std::string> known;
            for (const auto& s : specs) known.push_back(s.name);
            problems.push_back({Severity::Error,
                                "unknown parameter " + quoted(name) +
                                    (known.empty() ? std::string(" (it takes none)") : " (known: " + joined(known) + ")"),
                                owner});
            continue;
        }
        auto checked = checkParameterValue(*spec, value);
        if (!checked) {
            for (auto d : checked.diagnostics()) {
                d.location = owner;
                problems.push_back(std::move(d));
            }
            continue;
        }
        out.set(name, std::move(*checked));
    }
    for (const auto& spec : specs) {
        if (out.has(spec.name) || given.has(spec.name)) continue;
        if (spec.defaultValue) out.set(spec.name, *spec.defaultValue);
        else if (!spec.optional) problems.push_back(problem(spec, "is required", owner));
    }
    if (!problems.empty()) return Result<ParameterValues>::failure(std::move(problems));
    return out;
}

Result<Value> parseParameterValue(const ParameterSpec& spec, std::string_view input) {
    const std::string textValue(input);
    auto fail = [&](const std::string& wanted) {
        return Result<Value>::failure(problem(spec, "needs " + wanted + ", not " + quoted(textValue)).message);
    };
    auto parseDouble = [](const std::string& s, double& d) {
        if (s.empty()) return false;
        try {
            std::size_t used = 0;
            d = std::stod(s, &used);
            return used == s.size();
        } catch (...) {
            return false;
        }
    };
    auto parseList = [&](std::vector<double>& list) {
        list.clear();
        if (textValue.empty()) return true;
        std::string item;
        std::istringstream in(textValue);
        while (std::getline(in, item, ',')) {
            while (!item.empty() && std::isspace(static_cast<unsigned char>(item.front()))) item.erase(item.begin());
            while (!item.empty() && std::isspace(static_cast<unsigned char>(item.back()))) item.pop_back();
            double d;
            if (!parseDouble(item, d)) return false;
            list.push_back(d);
        }
        return textValue.back() != ',';
    };
    switch (spec.type) {
        case ParameterType::Bool: {
            const std::string l = lower(textValue);
            if (l == "true" || l == "1" || l == "yes" || l == "on") return Value(true);
            if (l == "false" || l == "0" || l == "no" || l == "off") return Value(false);
            return fail("true or false");
        }
        case ParameterType::Int: {
            std::int64_t i = 0;
            const char* end = textValue.data() + textValue.size();
            auto [ptr, ec] = std::from_chars(textValue.data(), end, i);
            if (ec != std::errc() || ptr != end || textValue.empty()) return fail("a whole number");
            return checkParameterValue(spec, Value(i));
        }
        case ParameterType::Double: {
            double d;
            if (!parseDouble(textValue, d)) return fail("a number");
            return checkParameterValue(spec, Value(d));
        }
        case ParameterType::String:
        case ParameterType::Enum:
        case ParameterType::Path:
            return checkParameterValue(spec, Value(textValue));
        case ParameterType::Vector3: {
            std::vector<double> list;
            if (!parseList(list) || list.size() != 3) return fail("three numbers X,Y,Z");
            return checkParameterValue(spec, Value(Vec3{list[0], list[1], list[2]}));
        }
        case ParameterType::DoubleList: {
            std::vector<double> list;
            if (!parseList(list)) return fail("comma-separated numbers");
            return checkParameterValue(spec, Value(list));
        }
        case ParameterType::NodeRef: {
            std::uint64_t id = 0;
            const char* end = textValue.data() + textValue.size();
            auto [ptr, ec] = std::from_chars(textValue.data(), end, id);
            if (ec != std::errc() || ptr != end || id == kNoNode) return fail("a node id (a positive whole number)");
            return Value(NodeRef{id});
        }
    }
    return fail("a value");
}

Diagnostic parameterError(const std::string& name, const std::string& what, const std::string& owner) {
    return {Severity::Error, "parameter " + quoted(name) + " " + what, owner};
}

bool isParameterError(const Diagnostic& diagnostic) {
    return diagnostic.severity == Severity::Error && diagnostic.message.rfind("parameter '", 0) == 0;
}

Status checkParameterTable(const std::vector<ParameterSpec>& specs, const std::string& owner) {
    std::vector<Diagnostic> problems;
    std::set<std::string> names;
    std::set<char> shortNames;
    for (const auto& spec : specs) {
        auto add = [&](const std::string& what) { problems.push_back(problem(spec, what, owner)); };
        if (!validName(spec.name)) add("has an invalid name (lower case letters, digits, '-' and '_', starting with a letter)");
        if (spec.name == "help" || spec.name == "scene") add("uses a name reserved for the host");
        if (!names.insert(spec.name).second) add("is declared twice");
        if (spec.shortName && (spec.shortName == 'h' || !shortNames.insert(spec.shortName).second))
            add(std::string("has a short name '-") + spec.shortName + "' that is taken");
        if (spec.minimum && spec.maximum && *spec.minimum > *spec.maximum) add("has a minimum above its maximum");
        if (spec.type == ParameterType::Enum && spec.choices.empty()) add("is an enum without choices");
        if (spec.type == ParameterType::NodeRef && spec.defaultValue) add("is a node reference with a default");
        if (spec.defaultValue) {
            auto checked = checkParameterValue(spec, *spec.defaultValue);
            if (!checked) add("has an invalid default: " + checked.errorText());
        }
    }
    if (!problems.empty()) return Status::failure(std::move(problems));
    return Ok{};
}

}  // namespace isolab::plugin
