#pragma once
/// @file Scene.h
/// @brief The scene/document tree shared by every plugin and view: typed nodes (volumes, meshes,
/// primitives, CSG, sweeps, curves, lights, cameras, materials, plugin types) with properties and
/// children. Qt-free.
///
/// Change the scene through commands on an UndoStack (Command.h) so every change can be undone;
/// the low-level edits below are what commands are made of.

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "isolab/geom/Result.h"
#include "isolab/geom/TriangleMesh.h"
#include "isolab/plugin/Value.h"

namespace isolab::volume {
class Volume;
}

namespace isolab::plugin {

class NodeTypes;

struct Node {
    NodeId id = kNoNode;
    std::string type;  ///< a NodeTypes name: "group", "mesh", "csg", ...
    std::string name;  ///< shown in the scene tree
    std::map<std::string, Value> properties;
    std::vector<NodeId> children;  ///< in order (CSG operands, sweep section then path, ...)
    NodeId parent = kNoNode;       ///< maintained by the scene
    /// Mesh payload (LPS mm). Shared and immutable: edits replace it (SetMeshCommand).
    std::shared_ptr<const geom::TriangleMesh> mesh;
    /// Volume payload, loaded by the host from the "path" property; not saved.
    std::shared_ptr<const volume::Volume> volume;

    const Value* property(const std::string& key) const;
    /// Equal ids, type, name, properties, children, parent and mesh contents (positions, normals,
    /// colours and triangles; not corner normals, which scene files do not keep; volumes by pointer).
    bool operator==(const Node& other) const;
};

/// A detached subtree: nodes[0] is its root; the others are its descendants, each listed after its
/// parent. Used to add, remove (for undo) and import several nodes at once.
struct NodeTree {
    std::vector<Node> nodes;
};

/// Checks that a tree is self-contained: node ids unique (only nodes[0] may have id 0), every child
/// in the tree and listed once, every node below nodes[0], no cycles.
Status checkTreeShape(const NodeTree& tree);

/// Makes a one-node tree.
NodeTree singleNode(std::string type, std::string name, std::map<std::string, Value> properties = {},
                    std::shared_ptr<const geom::TriangleMesh> mesh = nullptr);

class Scene {
public:
    /// An empty scene: one root "group" node named "Scene".
    Scene();

    NodeId rootId() const { return m_root; }
    const Node* find(NodeId id) const;
    /// The node; a bad id is a programming error (checked).
    const Node& node(NodeId id) const;
    bool contains(NodeId id) const { return m_nodes.count(id) != 0; }
    std::size_t size() const { return m_nodes.size(); }
    /// Every node id, parents before children (depth first, child order).
    std::vector<NodeId> nodeIds() const;
    std::vector<NodeId> findByType(const std::string& type) const;
    /// True when @p id is @p ancestor or below it.
    bool isInSubtree(NodeId id, NodeId ancestor) const;
    /// The next id a new node will get (saved, so ids stay unique after a reload).
    NodeId nextId() const { return m_nextId; }

    /// Types used to validate commands (optional; the scene keeps it by pointer).
    void setNodeTypes(const NodeTypes* types) { m_types = types; }
    const NodeTypes* nodeTypes() const { return m_types; }

    /// Incremented by every change; views compare it to know when to refresh.
    std::uint64_t revision() const { return m_revision; }
    using Observer = std::function<void(NodeId changed)>;
    /// Called after every change with the node that changed (the parent for adds and removes).
    int addObserver(Observer observer);
    void removeObserver(int token);

    // Low-level edits (used by commands and loaders). Each fails without changing anything.

    /// Fresh ids for every node of @p tree (children and NodeRef properties inside it remapped).
    void assignIds(NodeTree& tree);
    /// Inserts a tree whose ids are unused, under @p parent at @p index (npos: at the end).
    Status insertTree(NodeTree tree, NodeId parent, std::size_t index = npos);
    /// Detaches the subtree of @p id (not the root) and returns it, with its former place.
    struct Extracted {
        NodeTree tree;
        NodeId parent = kNoNode;
        std::size_t index = 0;
    };
    Result<Extracted> extractTree(NodeId id);
    /// Sets (or, with nullopt, removes) a property; returns the previous value.
    Result<std::optional<Value>> setProperty(NodeId id, const std::string& key, std::optional<Value> value);
    Result<std::string> rename(NodeId id, std::string name);
    /// Moves a node (not the root) under another parent; fails for a move into its own subtree.
    /// Returns its former parent and index.
    Result<std::pair<NodeId, std::size_t>> move(NodeId id, NodeId newParent, std::size_t index = npos);
    Result<std::shared_ptr<const geom::TriangleMesh>> setMesh(NodeId id, std::shared_ptr<const geom::TriangleMesh> mesh);
    Result<std::shared_ptr<const volume::Volume>> setVolume(NodeId id, std::shared_ptr<const volume::Volume> volume);

    /// Replaces all nodes (loaders): @p nodes must form one tree under @p root; parents derived.
    Status reset(std::vector<Node> nodes, NodeId root, NodeId nextId);

    /// Every node (parents first), the root and the next id: what reset() takes back. Meshes and
    /// volumes are shared, so a state is cheap to keep (undo of whole-scene changes).
    struct State {
        std::vector<Node> nodes;
        NodeId root = kNoNode;
        NodeId nextId = 1;
    };
    State state() const;
    Status restore(const State& state) { return reset(state.nodes, state.root, state.nextId); }
    /// The same nodes, root, next id and node types in a scene of its own: no observers (a plain
    /// copy would call this scene's observers when the copy changes), revision 0.
    Scene detachedCopy() const;

    static constexpr std::size_t npos = static_cast<std::size_t>(-1);

    /// Same nodes (Node::operator==), root and next id.
    bool operator==(const Scene& other) const;

private:
    void changed(NodeId id);
    Node* findMutable(NodeId id);
    /// Puts @p value in node @p id's @p field and returns what was there (rename, setMesh, setVolume).
    template <typename T>
    Result<T> exchange(NodeId id, T Node::*field, T value);

    std::unordered_map<NodeId, Node> m_nodes;
    NodeId m_root = kNoNode;
    NodeId m_nextId = 1;
    const NodeTypes* m_types = nullptr;
    std::uint64_t m_revision = 0;
    std::map<int, Observer> m_observers;
    int m_nextObserver = 1;
};

}  // namespace isolab::plugin
