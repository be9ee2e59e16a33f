#pragma once
/// @file Parameter.h
/// @brief Declarative parameters (MeshLab's filter parameters, Mitsuba's property tables): an
/// algorithm or node type lists its parameters once, and the GUI form, the CLI options and --help,
/// scene-file validation and the plugin report are all generated from that table.
///
/// Validation rejects unknown names, wrong types, values out of range and missing required
/// parameters, with messages that name the parameter; it fills in defaults.

#include <cstddef>
#include <initializer_list>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "isolab/geom/Result.h"
#include "isolab/plugin/Value.h"

namespace isolab::plugin {

enum class ParameterType { Bool, Int, Double, String, Enum, Path, Vector3, DoubleList, NodeRef };

/// "bool", "int", "double", "string", "enum", "path", "vec3", "double-list", "node-ref".
const char* parameterTypeName(ParameterType type);

/// What a Path parameter names: a file to read, a file to write, or a folder.
enum class PathRole { Input, Output, Folder };

/// One parameter: its name (also the CLI option, "--name"), type, default, range and documentation.
/// Use the builders in namespace param and chain the with...() setters:
///   param::real("factor", 2.0).withRange(0, 1e6, true).withUnits("").withHelp("scale factor")
struct ParameterSpec {
    std::string name;  ///< lower case, digits, '-' or '_'; unique within its table
    ParameterType type = ParameterType::Double;
    std::string label;  ///< GUI label (default: the name)
    std::string help;   ///< one sentence for tooltips and --help
    std::string units;  ///< "mm", "deg", "HU", or empty
    std::optional<Value> defaultValue;  ///< none: the parameter is required (unless optional)
    bool optional = false;              ///< may be absent without a default (e.g. an optional node)

    /// Int, Double, and every component of Vec3 and DoubleList.
    std::optional<double> minimum, maximum;
    bool exclusiveMinimum = false, exclusiveMaximum = false;

    std::vector<std::string> choices;  ///< Enum: the allowed values
    PathRole pathRole = PathRole::Input;
    std::vector<std::string> extensions;  ///< Path: allowed extensions, lower case with the dot (".ply"); empty = any
    std::string nodeType;  ///< NodeRef: the node type it must refer to ("mesh"); empty = any
    std::size_t listMultiple = 1;           ///< DoubleList: the size must be a multiple of this (3 for points)
    std::optional<std::size_t> listSize;    ///< DoubleList: exact size (16 for a 4x4 matrix)
    char shortName = 0;  ///< CLI short option, e.g. 'o'

    bool required() const { return !defaultValue && !optional; }
    std::string displayLabel() const { return label.empty() ? name : label; }

    ParameterSpec& withLabel(std::string text);
    ParameterSpec& withHelp(std::string text);
    ParameterSpec& withUnits(std::string text);
    ParameterSpec& withRange(double lo, double hi, bool exclusiveLo = false, bool exclusiveHi = false);
    ParameterSpec& withMinimum(double lo, bool exclusive = false);
    ParameterSpec& withMaximum(double hi, bool exclusive = false);
    ParameterSpec& withExtensions(std::vector<std::string> list);
    ParameterSpec& withNodeType(std::string type);
    ParameterSpec& withListShape(std::size_t multiple, std::optional<std::size_t> size = std::nullopt);
    ParameterSpec& withShortName(char c);
    ParameterSpec& makeOptional();
};

/// Builders for each type. A missing default makes the parameter required.
namespace param {
ParameterSpec boolean(std::string name, bool defaultValue);
ParameterSpec integer(std::string name, std::optional<std::int64_t> defaultValue = std::nullopt);
ParameterSpec real(std::string name, std::optional<double> defaultValue = std::nullopt);
ParameterSpec text(std::string name, std::optional<std::string> defaultValue = std::nullopt);
ParameterSpec choice(std::string name, std::vector<std::string> choices, std::optional<std::string> defaultValue = std::nullopt);
ParameterSpec path(std::string name, PathRole role, std::optional<std::string> defaultValue = std::nullopt);
ParameterSpec vec3(std::string name, std::optional<Vec3> defaultValue = std::nullopt);
ParameterSpec doubleList(std::string name, std::optional<std::vector<double>> defaultValue = std::nullopt);
ParameterSpec nodeRef(std::string name, std::string nodeType = {});
}  // namespace param

/// Named values for a parameter table. After validateParameters every parameter with a default is
/// present and has its declared type, so the typed getters below cannot fail for those.
class ParameterValues {
public:
    ParameterValues() = default;
    ParameterValues(std::initializer_list<std::pair<const std::string, Value>> values) : m_values(values) {}

    void set(const std::string& name, Value value) { m_values[name] = std::move(value); }
    void erase(const std::string& name) { m_values.erase(name); }
    bool has(const std::string& name) const { return m_values.count(name) != 0; }
    const Value* find(const std::string& name) const;
    const std::map<std::string, Value>& all() const { return m_values; }
    bool empty() const { return m_values.empty(); }

    /// Typed access; asking for an absent name or the wrong type is a programming error (checked).
    bool getBool(const std::string& name) const;
    std::int64_t getInt(const std::string& name) const;
    double getDouble(const std::string& name) const;
    const std::string& getString(const std::string& name) const;  ///< String, Enum and Path
    Vec3 getVec3(const std::string& name) const;
    const std::vector<double>& getList(const std::string& name) const;
    NodeRef getNodeRef(const std::string& name) const;

    bool operator==(const ParameterValues&) const = default;

private:
    std::map<std::string, Value> m_values;
};

/// The spec named @p name, or nullptr.
const ParameterSpec* findParameter(const std::vector<ParameterSpec>& specs, std::string_view name);

/// Checks one value against its spec, converting where no information is lost (a whole number
/// for a Double, a 3-element list for a Vec3). The message names the parameter.
Result<Value> checkParameterValue(const ParameterSpec& spec, const Value& value);

/// Validates @p given against @p specs: unknown names, types, ranges, choices, extensions and
/// required parameters; fills in defaults. @p owner (an algorithm id or node type) is the location
/// of the diagnostics. All problems are reported, not only the first.
Result<ParameterValues> validateParameters(const std::vector<ParameterSpec>& specs, const ParameterValues& given,
                                           const std::string& owner);

/// Parses command-line text for a parameter ("2.5", "true", "1,2,3", a node id) and checks it.
Result<Value> parseParameterValue(const ParameterSpec& spec, std::string_view text);

/// For a check of a value that a table cannot express (a memory size such as "2G"), made by the
/// algorithm's run: the diagnostic in validation's own form, "parameter 'NAME' WHAT" at @p owner.
/// A run that fails with it is a usage error to hosts, as a failed validation is (isolab-cli: exit 2).
Diagnostic parameterError(const std::string& name, const std::string& what, const std::string& owner);
/// Whether @p diagnostic is an error about a parameter's value (validation's or parameterError's).
bool isParameterError(const Diagnostic& diagnostic);

/// Checks a table itself (for plugin registration): names well formed and unique, defaults valid,
/// enum choices present, ranges ordered. Fails with every problem found.
Status checkParameterTable(const std::vector<ParameterSpec>& specs, const std::string& owner);

/// "range (0, 1e+06]", "one of centroid, origin", ... for help texts; empty when unconstrained.
std::string describeConstraints(const ParameterSpec& spec);

}  // namespace isolab::plugin
