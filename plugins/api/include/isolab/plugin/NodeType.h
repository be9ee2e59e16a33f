#pragma once
/// @file NodeType.h
/// @brief Scene node types: a type name, its typed properties (the same ParameterSpec tables as
/// algorithms) and the payload it carries. The host registers the core types (coreNodeTypes());
/// plugins add their own ("raytracer.area-light", ...).

#include <map>
#include <string>
#include <vector>

#include "isolab/geom/Result.h"
#include "isolab/plugin/Parameter.h"

namespace isolab::plugin {

/// Data a node carries besides its properties.
enum class NodePayload {
    None,
    Mesh,    ///< a TriangleMesh (saved inside the scene file)
    Volume,  ///< a Volume, referenced by the "path" property (not saved; the host reloads it)
};

struct NodeTypeSpec {
    std::string type;  ///< "mesh", "csg", or "plugin.name" for plugin types
    std::string label;
    std::string help;
    std::vector<ParameterSpec> properties;  ///< besides the common ones (commonNodeProperties())
    NodePayload payload = NodePayload::None;
    bool allowsChildren = true;  ///< animation nodes are taken whatever it says (acceptsChild)
};

/// Whether a node of type @p parent takes a child of type @p child: any child where the type
/// allows children, and an "animation" child everywhere (any node's numeric properties can be
/// animated, SceneTime.h).
inline bool acceptsChild(const NodeTypeSpec& parent, const std::string& child) { return parent.allowsChildren || child == "animation"; }

/// Properties every node has: "visible" (bool, true) and "transform" (16 doubles, row-major
/// parent-from-local matrix, identity); optional "algorithm" and "parameters" (text: the algorithm
/// id and the JSON parameter values of the run that made the node, for re-editing).
const std::vector<ParameterSpec>& commonNodeProperties();

/// The property table of a type: commonNodeProperties() followed by spec.properties.
std::vector<ParameterSpec> allProperties(const NodeTypeSpec& spec);

/// The types every scene understands: group, volume, mesh, primitive, csg, sweep, curve, light,
/// camera, material. Later plugins (primitives & CSG, sweeps, splines, ray tracer) use these or
/// register refinements of their own.
std::vector<NodeTypeSpec> coreNodeTypes();

/// A set of node types by name.
class NodeTypes {
public:
    /// Adds a type; fails when the name is taken or its property table is malformed.
    Status add(NodeTypeSpec spec);
    const NodeTypeSpec* find(const std::string& type) const;
    std::vector<std::string> names() const;
    std::size_t size() const { return m_types.size(); }

private:
    std::map<std::string, NodeTypeSpec> m_types;
};

}  // namespace isolab::plugin
