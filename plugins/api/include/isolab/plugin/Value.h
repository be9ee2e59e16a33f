#pragma once
/// @file Value.h
/// @brief The value of an algorithm parameter, a node property or a report entry: one variant shared
/// by the GUI, the CLI, scene files and plugins.

#include <array>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace isolab::plugin {

/// Three doubles (a position, direction or colour; the parameter's units say which).
using Vec3 = std::array<double, 3>;

/// Stable identity of a scene node (never reused within a scene); 0 is "no node".
using NodeId = std::uint64_t;
inline constexpr NodeId kNoNode = 0;

/// A reference to a scene node, as a parameter or property value.
struct NodeRef {
    NodeId id = kNoNode;
    bool operator==(const NodeRef&) const = default;
};

/// bool, whole number, real number, text (also enum choices and paths), Vec3, list of reals, node.
using Value = std::variant<bool, std::int64_t, double, std::string, Vec3, std::vector<double>, NodeRef>;

/// The value for messages and CLI defaults: "true", "3", "2.5", "abc", "1,2,3", "node 7".
/// Parses back with parseParameterValue (Parameter.h) for every kind but NodeRef ("7" there).
std::string formatValue(const Value& value);

/// "a boolean", "a whole number", "a number", "text", "a 3-vector", "a list of numbers", "a node".
const char* valueKindName(const Value& value);

}  // namespace isolab::plugin
