// Scene commands and the undo stack.
#include "isolab/plugin/Command.h"

#include <algorithm>

#include "isolab/plugin/NodeType.h"
#include "isolab/plugin/SceneQuery.h"

namespace isolab::plugin {

namespace {

/// The status of a scene edit that returns what it replaced (@p old), kept in @p kept for undo.
template <typename T, typename Kept>
Status keepOld(Result<T> old, Kept& kept) {
    if (!old) return Status::failureFrom(old);
    kept = std::move(*old);
    return Ok{};
}

/// Validates the properties of a node of a known type (defaults filled); unknown types are refused
/// when the scene has a type table.
Status validateNode(const Scene& scene, Node& node) {
    // The transform rule holds for every scene, typed or not (SceneQuery.h).
    if (auto t = localTransform(node); !t) return Status::failureFrom(t);
    const NodeTypes* types = scene.nodeTypes();
    if (!types) return Ok{};
    const NodeTypeSpec* spec = types->find(node.type);
    if (!spec) return Status::failure("unknown node type '" + node.type + "'", node.name);
    ParameterValues given;
    for (auto& [key, value] : node.properties) given.set(key, value);
    auto checked = validateParameters(allProperties(*spec), given, "node type '" + node.type + "'");
    if (!checked) return Status::failure(checked.diagnostics());
    node.properties = checked->all();
    return Ok{};
}

/// The children of every node of @p tree are ones its type takes (acceptsChild).
Status checkChildTypes(const Scene& scene, const NodeTree& tree) {
    const NodeTypes* types = scene.nodeTypes();
    if (!types) return Ok{};
    for (const Node& n : tree.nodes) {
        const NodeTypeSpec* spec = types->find(n.type);
        if (!spec) continue;
        for (NodeId c : n.children) {
            const auto child = std::find_if(tree.nodes.begin(), tree.nodes.end(), [c](const Node& x) { return x.id == c; });
            if (!acceptsChild(*spec, child == tree.nodes.end() ? std::string() : child->type))
                return Status::failure("a '" + n.type + "' node has no children");
        }
    }
    return Ok{};
}

Status validateProperty(const Scene& scene, NodeId id, const std::string& key, std::optional<Value>& value) {
    const NodeTypes* types = scene.nodeTypes();
    const Node* node = scene.find(id);
    if (!node) return Status::failure("no node " + std::to_string(id));
    if (key == "transform" && value)
        if (std::string problem = transformProblem(*value); !problem.empty()) return Status::failure(problem, describeNode(*node));
    if (!types) return Ok{};
    const NodeTypeSpec* spec = types->find(node->type);
    if (!spec) return Ok{};  // a type no loaded plugin knows: kept as it is
    const auto properties = allProperties(*spec);
    const ParameterSpec* property = findParameter(properties, key);
    const std::string owner = "node type '" + node->type + "'";
    if (!property) return Status::failure("unknown property '" + key + "'", owner);
    if (!value) {
        if (property->required()) return Status::failure("property '" + key + "' is required and cannot be removed", owner);
        return Ok{};
    }
    auto checked = checkParameterValue(*property, *value);
    if (!checked) return Status::failure(checked.errorText(), owner);
    value = *checked;
    return Ok{};
}

}  // namespace

AddNodeCommand::AddNodeCommand(NodeTree tree, NodeId parent, std::size_t index)
    : m_tree(std::move(tree)), m_parent(parent), m_index(index) {
    const Node* root = m_tree.nodes.empty() ? nullptr : &m_tree.nodes.front();
    m_text = root ? "Add " + root->type + (root->name.empty() ? "" : " '" + root->name + "'") : "Add nothing";
}

std::string AddNodeCommand::text() const { return m_text; }

Status AddNodeCommand::redo(Scene& scene) {
    if (m_tree.nodes.empty()) return Status::failure("nothing to add");
    const NodeId parent = m_parent == kNoNode ? scene.rootId() : m_parent;
    const Node* parentNode = scene.find(parent);
    if (!parentNode) return Status::failure("no node " + std::to_string(parent) + " to add to");
    if (scene.nodeTypes()) {
        const NodeTypeSpec* spec = scene.nodeTypes()->find(parentNode->type);
        if (spec && !acceptsChild(*spec, m_tree.nodes.front().type)) return Status::failure("a '" + parentNode->type + "' node has no children");
    }
    NodeTree tree = m_tree;
    const bool first = m_id == kNoNode;
    if (first) {
        for (auto& n : tree.nodes)
            if (auto ok = validateNode(scene, n); !ok) return ok;
        if (auto ok = checkChildTypes(scene, tree); !ok) return ok;
        // Ids are taken only once the tree is known to be valid, so a failure leaves the scene as it was.
        if (auto ok = checkTreeShape(tree); !ok) return ok;
        scene.assignIds(tree);
    }
    const NodeId id = tree.nodes.front().id;
    NodeTree numbered = tree;
    ISOLAB_CHECK(scene.insertTree(std::move(tree), parent, m_index).ok());
    if (first) {
        m_tree = std::move(numbered);  // redo after undo restores the same ids
        m_id = id;
    }
    return Ok{};
}

void AddNodeCommand::undo(Scene& scene) {
    auto extracted = scene.extractTree(m_id);
    ISOLAB_CHECK(extracted.ok());
    m_tree = std::move(extracted->tree);
}

Status RemoveNodeCommand::redo(Scene& scene) {
    if (const Node* n = scene.find(m_id)) m_text = "Remove " + n->type + (n->name.empty() ? "" : " '" + n->name + "'");
    auto extracted = scene.extractTree(m_id);
    if (!extracted) return Status::failureFrom(extracted);
    m_removed = std::move(*extracted);
    return Ok{};
}

void RemoveNodeCommand::undo(Scene& scene) {
    ISOLAB_CHECK(scene.insertTree(m_removed.tree, m_removed.parent, m_removed.index).ok());
}

SetPropertyCommand::SetPropertyCommand(NodeId id, std::string key, std::optional<Value> value)
    : m_id(id), m_key(std::move(key)), m_value(std::move(value)) {}

std::string SetPropertyCommand::text() const {
    return m_value ? "Set " + m_key + " to " + formatValue(*m_value) : "Remove " + m_key;
}

Status SetPropertyCommand::redo(Scene& scene) {
    if (auto ok = validateProperty(scene, m_id, m_key, m_value); !ok) return ok;
    return keepOld(scene.setProperty(m_id, m_key, m_value), m_old);
}

void SetPropertyCommand::undo(Scene& scene) { ISOLAB_CHECK(scene.setProperty(m_id, m_key, m_old).ok()); }

bool SetPropertyCommand::mergeWith(const Command& next) {
    const auto* other = dynamic_cast<const SetPropertyCommand*>(&next);
    if (!other || other->m_id != m_id || other->m_key != m_key) return false;
    m_value = other->m_value;  // keep m_old: one undo returns to the value before the first change
    return true;
}

Status RenameNodeCommand::redo(Scene& scene) { return keepOld(scene.rename(m_id, m_name), m_old); }

void RenameNodeCommand::undo(Scene& scene) { ISOLAB_CHECK(scene.rename(m_id, m_old).ok()); }

Status MoveNodeCommand::redo(Scene& scene) {
    if (const Node* target = scene.find(m_parent); target && scene.nodeTypes()) {
        const NodeTypeSpec* spec = scene.nodeTypes()->find(target->type);
        const Node* moved = scene.find(m_id);
        if (spec && !acceptsChild(*spec, moved ? moved->type : std::string()))
            return Status::failure("a '" + target->type + "' node has no children");
    }
    return keepOld(scene.move(m_id, m_parent, m_index), m_old);
}

void MoveNodeCommand::undo(Scene& scene) { ISOLAB_CHECK(scene.move(m_id, m_old.first, m_old.second).ok()); }

Status SetMeshCommand::redo(Scene& scene) { return keepOld(scene.setMesh(m_id, m_mesh), m_old); }

void SetMeshCommand::undo(Scene& scene) { ISOLAB_CHECK(scene.setMesh(m_id, m_old).ok()); }

Status SetVolumeCommand::redo(Scene& scene) { return keepOld(scene.setVolume(m_id, m_volume), m_old); }

void SetVolumeCommand::undo(Scene& scene) { ISOLAB_CHECK(scene.setVolume(m_id, m_old).ok()); }

Status MacroCommand::redo(Scene& scene) {
    for (std::size_t i = 0; i < m_commands.size(); ++i) {
        if (auto ok = m_commands[i]->redo(scene); !ok) {
            for (std::size_t j = i; j-- > 0;) m_commands[j]->undo(scene);
            return ok;
        }
    }
    return Ok{};
}

void MacroCommand::undo(Scene& scene) {
    for (std::size_t j = m_commands.size(); j-- > 0;) m_commands[j]->undo(scene);
}

Status UndoStack::push(std::unique_ptr<Command> command) {
    ISOLAB_CHECK(command != nullptr);
    if (auto ok = command->redo(m_scene); !ok) return ok;
    if (m_macro) {
        m_macro->add(std::move(command));
        return Ok{};
    }
    if (m_index < m_commands.size()) {
        m_commands.erase(m_commands.begin() + static_cast<std::ptrdiff_t>(m_index), m_commands.end());
        if (m_clean && *m_clean > m_index) m_clean.reset();  // the saved state can no longer be reached
    }
    const bool atClean = m_clean && *m_clean == m_index;
    if (m_mergeable && !atClean && m_index > 0 && m_commands[m_index - 1]->mergeWith(*command)) return Ok{};
    m_commands.push_back(std::move(command));
    ++m_index;
    m_mergeable = true;
    if (m_limit > 0 && m_commands.size() > m_limit) {
        m_commands.erase(m_commands.begin());
        --m_index;
        if (m_clean) m_clean = *m_clean == 0 ? std::nullopt : std::optional<std::size_t>(*m_clean - 1);
    }
    return Ok{};
}

bool UndoStack::undo() {
    if (!canUndo()) return false;
    m_commands[--m_index]->undo(m_scene);
    m_mergeable = false;
    return true;
}

bool UndoStack::redo() {
    if (!canRedo()) return false;
    if (!m_commands[m_index]->redo(m_scene)) return false;
    ++m_index;
    m_mergeable = false;
    return true;
}

void UndoStack::clear() {
    m_commands.clear();
    m_index = 0;
    m_clean = std::size_t{0};
    m_macro.reset();
}

void UndoStack::beginMacro(std::string text) {
    ISOLAB_CHECK(m_macro == nullptr);
    m_macro = std::make_unique<MacroCommand>(std::move(text));
}

void UndoStack::endMacro() {
    ISOLAB_CHECK(m_macro != nullptr);
    std::unique_ptr<MacroCommand> macro = std::move(m_macro);
    if (macro->size() == 0) return;
    // Already applied: record without running it again.
    if (m_index < m_commands.size()) {
        m_commands.erase(m_commands.begin() + static_cast<std::ptrdiff_t>(m_index), m_commands.end());
        if (m_clean && *m_clean > m_index) m_clean.reset();
    }
    m_commands.push_back(std::move(macro));
    ++m_index;
    m_mergeable = false;
}

Status ReplaceSceneCommand::redo(Scene& scene) {
    Scene::State old = scene.state();
    if (auto ok = scene.restore(m_next); !ok) return ok;
    m_old = std::move(old);
    return Ok{};
}

void ReplaceSceneCommand::undo(Scene& scene) { ISOLAB_CHECK(scene.restore(m_old).ok()); }

}  // namespace isolab::plugin
