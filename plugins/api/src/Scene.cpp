// The scene tree: nodes by id, parent links kept consistent, every change observed.
#include "isolab/plugin/Scene.h"

#include "isolab/plugin/NodeType.h"

#include <algorithm>
#include <set>
#include <unordered_map>

namespace isolab::plugin {

namespace {
std::string nodeText(NodeId id) { return "node " + std::to_string(id); }

bool sameMesh(const std::shared_ptr<const geom::TriangleMesh>& a, const std::shared_ptr<const geom::TriangleMesh>& b) {
    if (a == b) return true;
    if (!a || !b) return false;
    return a->positions == b->positions && a->normals == b->normals && a->colours == b->colours && a->triangles == b->triangles;
}
}  // namespace

const Value* Node::property(const std::string& key) const {
    auto it = properties.find(key);
    return it == properties.end() ? nullptr : &it->second;
}

bool Node::operator==(const Node& o) const {
    return id == o.id && type == o.type && name == o.name && properties == o.properties && children == o.children &&
           parent == o.parent && sameMesh(mesh, o.mesh) && volume == o.volume;
}

Status checkTreeShape(const NodeTree& tree) {
    if (tree.nodes.empty()) return Status::failure("the tree has no nodes");
    std::set<NodeId> ids;
    for (std::size_t i = 0; i < tree.nodes.size(); ++i) {
        const NodeId id = tree.nodes[i].id;
        if (id == kNoNode && i > 0) return Status::failure("node " + std::to_string(i) + " of the tree has no id for its parent to list");
        if (id != kNoNode && !ids.insert(id).second) return Status::failure(nodeText(id) + " appears twice in the tree");
    }
    const NodeId rootId = tree.nodes.front().id;
    std::unordered_map<NodeId, NodeId> parentOf;
    for (const auto& n : tree.nodes)
        for (NodeId c : n.children) {
            if (!ids.count(c)) return Status::failure(nodeText(n.id) + " lists child " + std::to_string(c) + ", which is not in the tree");
            if (c == rootId || !parentOf.emplace(c, n.id).second) return Status::failure(nodeText(c) + " has more than one parent");
        }
    if (parentOf.size() + 1 != tree.nodes.size()) return Status::failure("the nodes do not form one tree");
    for (const auto& [child, unused] : parentOf) {
        std::size_t steps = 0;
        for (NodeId up = child; up != rootId; up = parentOf.at(up))
            if (++steps > tree.nodes.size()) return Status::failure("the nodes form a cycle");
    }
    return Ok{};
}

NodeTree singleNode(std::string type, std::string name, std::map<std::string, Value> properties,
                    std::shared_ptr<const geom::TriangleMesh> mesh) {
    Node node;
    node.type = std::move(type);
    node.name = std::move(name);
    node.properties = std::move(properties);
    node.mesh = std::move(mesh);
    NodeTree tree;
    tree.nodes.push_back(std::move(node));
    return tree;
}

Scene::Scene() {
    Node root;
    root.id = m_nextId++;
    root.type = "group";
    root.name = "Scene";
    for (const auto& property : commonNodeProperties())
        if (property.defaultValue && !property.optional) root.properties[property.name] = *property.defaultValue;
    m_root = root.id;
    m_nodes.emplace(root.id, std::move(root));
}

const Node* Scene::find(NodeId id) const {
    auto it = m_nodes.find(id);
    return it == m_nodes.end() ? nullptr : &it->second;
}

Node* Scene::findMutable(NodeId id) {
    auto it = m_nodes.find(id);
    return it == m_nodes.end() ? nullptr : &it->second;
}

const Node& Scene::node(NodeId id) const {
    const Node* n = find(id);
    ISOLAB_CHECK(n != nullptr);
    return *n;
}

std::vector<NodeId> Scene::nodeIds() const {
    std::vector<NodeId> out;
    std::vector<NodeId> pending{m_root};
    while (!pending.empty()) {
        const NodeId id = pending.back();
        pending.pop_back();
        out.push_back(id);
        const auto& children = node(id).children;
        for (auto it = children.rbegin(); it != children.rend(); ++it) pending.push_back(*it);
    }
    return out;
}

std::vector<NodeId> Scene::findByType(const std::string& type) const {
    std::vector<NodeId> out;
    for (NodeId id : nodeIds())
        if (node(id).type == type) out.push_back(id);
    return out;
}

bool Scene::isInSubtree(NodeId id, NodeId ancestor) const {
    for (const Node* n = find(id); n; n = find(n->parent))
        if (n->id == ancestor) return true;
    return false;
}

int Scene::addObserver(Observer observer) {
    const int token = m_nextObserver++;
    m_observers.emplace(token, std::move(observer));
    return token;
}

void Scene::removeObserver(int token) { m_observers.erase(token); }

void Scene::changed(NodeId id) {
    ++m_revision;
    for (const auto& [token, observer] : m_observers) observer(id);
}

void Scene::assignIds(NodeTree& tree) {
    std::unordered_map<NodeId, NodeId> renumbered;
    for (auto& n : tree.nodes) {
        const NodeId fresh = m_nextId++;
        if (n.id != kNoNode) renumbered[n.id] = fresh;
        n.id = fresh;
    }
    auto mapped = [&](NodeId old) {
        auto it = renumbered.find(old);
        return it == renumbered.end() ? old : it->second;
    };
    for (auto& n : tree.nodes) {
        for (auto& c : n.children) c = mapped(c);
        for (auto& [key, value] : n.properties)
            if (auto* ref = std::get_if<NodeRef>(&value)) ref->id = mapped(ref->id);
    }
}

Status Scene::insertTree(NodeTree tree, NodeId parentId, std::size_t index) {
    if (tree.nodes.empty()) return Status::failure("nothing to insert");
    if (parentId == kNoNode) parentId = m_root;
    Node* parent = findMutable(parentId);
    if (!parent) return Status::failure("no " + nodeText(parentId) + " to add to");
    for (const auto& n : tree.nodes) {
        if (n.id == kNoNode) return Status::failure("a node to insert has no id");
        if (contains(n.id)) return Status::failure(nodeText(n.id) + " exists already");
    }
    if (auto ok = checkTreeShape(tree); !ok) return ok;
    std::unordered_map<NodeId, NodeId> parentOf;
    for (const auto& n : tree.nodes)
        for (NodeId c : n.children) parentOf[c] = n.id;
    const NodeId rootId = tree.nodes.front().id;
    for (auto& n : tree.nodes) {
        n.parent = n.id == rootId ? parentId : parentOf.at(n.id);
        const NodeId id = n.id;
        m_nodes.emplace(id, std::move(n));
        m_nextId = std::max(m_nextId, id + 1);
    }
    auto& children = parent->children;
    children.insert(index >= children.size() ? children.end() : children.begin() + static_cast<std::ptrdiff_t>(index), rootId);
    changed(parentId);
    return Ok{};
}

Result<Scene::Extracted> Scene::extractTree(NodeId id) {
    if (id == m_root) return Result<Extracted>::failure("the scene root cannot be removed");
    const Node* n = find(id);
    if (!n) return Result<Extracted>::failure("no " + nodeText(id));
    Extracted out;
    out.parent = n->parent;
    auto& siblings = findMutable(n->parent)->children;
    const auto it = std::find(siblings.begin(), siblings.end(), id);
    out.index = static_cast<std::size_t>(it - siblings.begin());
    siblings.erase(it);
    // Breadth first from the root, so every node comes after its parent.
    std::vector<NodeId> order{id};
    for (std::size_t i = 0; i < order.size(); ++i)
        for (NodeId c : node(order[i]).children) order.push_back(c);
    for (NodeId nodeId : order) {
        auto handle = m_nodes.extract(nodeId);
        out.tree.nodes.push_back(std::move(handle.mapped()));
    }
    out.tree.nodes.front().parent = kNoNode;
    changed(out.parent);
    return out;
}

Result<std::optional<Value>> Scene::setProperty(NodeId id, const std::string& key, std::optional<Value> value) {
    Node* n = findMutable(id);
    if (!n) return Result<std::optional<Value>>::failure("no " + nodeText(id));
    std::optional<Value> old;
    if (auto it = n->properties.find(key); it != n->properties.end()) old = it->second;
    if (value) n->properties[key] = std::move(*value);
    else n->properties.erase(key);
    changed(id);
    return old;
}

template <typename T>
Result<T> Scene::exchange(NodeId id, T Node::*field, T value) {
    Node* n = findMutable(id);
    if (!n) return Result<T>::failure("no " + nodeText(id));
    std::swap(n->*field, value);
    changed(id);
    return value;
}

Result<std::string> Scene::rename(NodeId id, std::string name) { return exchange(id, &Node::name, std::move(name)); }

Result<std::pair<NodeId, std::size_t>> Scene::move(NodeId id, NodeId newParent, std::size_t index) {
    using R = Result<std::pair<NodeId, std::size_t>>;
    if (id == m_root) return R::failure("the scene root cannot be moved");
    Node* n = findMutable(id);
    Node* target = findMutable(newParent);
    if (!n) return R::failure("no " + nodeText(id));
    if (!target) return R::failure("no " + nodeText(newParent) + " to move to");
    if (isInSubtree(newParent, id)) return R::failure("cannot move " + nodeText(id) + " into its own subtree");
    auto& siblings = findMutable(n->parent)->children;
    const auto it = std::find(siblings.begin(), siblings.end(), id);
    const std::pair<NodeId, std::size_t> old{n->parent, static_cast<std::size_t>(it - siblings.begin())};
    siblings.erase(it);
    auto& children = target->children;
    children.insert(index >= children.size() ? children.end() : children.begin() + static_cast<std::ptrdiff_t>(index), id);
    n->parent = newParent;
    changed(old.first);
    changed(newParent);
    return old;
}

Result<std::shared_ptr<const geom::TriangleMesh>> Scene::setMesh(NodeId id, std::shared_ptr<const geom::TriangleMesh> mesh) {
    return exchange(id, &Node::mesh, std::move(mesh));
}

Result<std::shared_ptr<const volume::Volume>> Scene::setVolume(NodeId id, std::shared_ptr<const volume::Volume> volume) {
    return exchange(id, &Node::volume, std::move(volume));
}

Scene::State Scene::state() const {
    State s;
    s.nodes.reserve(m_nodes.size());
    for (NodeId id : nodeIds()) s.nodes.push_back(node(id));
    s.root = m_root;
    s.nextId = m_nextId;
    return s;
}

Scene Scene::detachedCopy() const {
    Scene copy;
    ISOLAB_CHECK(copy.restore(state()).ok());
    copy.setNodeTypes(m_types);
    copy.m_revision = 0;
    return copy;
}

Status Scene::reset(std::vector<Node> nodes, NodeId root, NodeId nextId) {
    std::unordered_map<NodeId, Node> table;
    for (auto& n : nodes) {
        if (n.id == kNoNode) return Status::failure("node id 0 is reserved");
        const NodeId id = n.id;
        if (!table.emplace(id, std::move(n)).second) return Status::failure(nodeText(id) + " appears twice");
    }
    if (!table.count(root)) return Status::failure("the root " + nodeText(root) + " is missing");
    for (auto& [id, n] : table) n.parent = kNoNode;
    for (auto& [id, n] : table)
        for (NodeId c : n.children) {
            auto it = table.find(c);
            if (it == table.end()) return Status::failure(nodeText(id) + " lists child " + std::to_string(c) + ", which does not exist");
            if (c == root || it->second.parent != kNoNode) return Status::failure(nodeText(c) + " has more than one parent");
            it->second.parent = id;
        }
    // Every node reachable from the root (no cycles, no strays).
    std::size_t reached = 0;
    std::vector<NodeId> pending{root};
    while (!pending.empty()) {
        const NodeId id = pending.back();
        pending.pop_back();
        ++reached;
        for (NodeId c : table.at(id).children) pending.push_back(c);
    }
    if (reached != table.size()) return Status::failure("some nodes are not under the root (or form a cycle)");
    NodeId maxId = 0;
    for (const auto& [id, n] : table) maxId = std::max(maxId, id);
    if (nextId <= maxId) return Status::failure("next_id " + std::to_string(nextId) + " is not above the largest node id " + std::to_string(maxId));
    m_nodes = std::move(table);
    m_root = root;
    m_nextId = nextId;
    changed(root);
    return Ok{};
}

bool Scene::operator==(const Scene& other) const {
    return m_root == other.m_root && m_nextId == other.m_nextId && m_nodes == other.m_nodes;
}

}  // namespace isolab::plugin
