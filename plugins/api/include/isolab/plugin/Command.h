#pragma once
/// @file Command.h
/// @brief Undo/redo for every scene change (the command pattern): each change is a Command with
/// redo() and undo(); an UndoStack runs and records them. Qt-free; the application may wrap the
/// stack in a QUndoStack (one QUndoCommand forwarding to each Command).
///
/// A command that fails in its first redo() changes nothing and is not recorded, so algorithms can
/// return a command that the host pushes only when everything else succeeded.

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "isolab/geom/Result.h"
#include "isolab/plugin/Scene.h"

namespace isolab::plugin {

class Command {
public:
    virtual ~Command() = default;
    /// "Add mesh 'skull'", for Edit > Undo.
    virtual std::string text() const = 0;
    /// Applies the change. Fails without changing the scene.
    virtual Status redo(Scene& scene) = 0;
    /// Reverts the last redo(); only called after a successful redo().
    virtual void undo(Scene& scene) = 0;
    /// Absorbs @p next (already applied) into this command, e.g. successive drags of one slider;
    /// false when they cannot be merged.
    virtual bool mergeWith(const Command& next) {
        (void)next;
        return false;
    }
};

/// Adds a tree (a node, or an imported group) under a parent. Properties of known types are
/// validated (unknown names rejected, ranges checked, defaults filled in).
class AddNodeCommand : public Command {
public:
    explicit AddNodeCommand(NodeTree tree, NodeId parent = kNoNode, std::size_t index = Scene::npos);
    std::string text() const override;
    Status redo(Scene& scene) override;
    void undo(Scene& scene) override;
    /// The new root node's id, once redo() has run.
    NodeId nodeId() const { return m_id; }

private:
    NodeTree m_tree;
    NodeId m_parent;
    std::size_t m_index;
    NodeId m_id = kNoNode;
    std::string m_text;
};

class RemoveNodeCommand : public Command {
public:
    explicit RemoveNodeCommand(NodeId id) : m_id(id) {}
    std::string text() const override { return m_text; }
    Status redo(Scene& scene) override;
    void undo(Scene& scene) override;

private:
    NodeId m_id;
    Scene::Extracted m_removed;
    std::string m_text = "Remove node";
};

/// Sets a property (nullopt removes it). Consecutive changes of one property merge.
class SetPropertyCommand : public Command {
public:
    SetPropertyCommand(NodeId id, std::string key, std::optional<Value> value);
    std::string text() const override;
    Status redo(Scene& scene) override;
    void undo(Scene& scene) override;
    bool mergeWith(const Command& next) override;

private:
    NodeId m_id;
    std::string m_key;
    std::optional<Value> m_value, m_old;
};

class RenameNodeCommand : public Command {
public:
    RenameNodeCommand(NodeId id, std::string name) : m_id(id), m_name(std::move(name)) {}
    std::string text() const override { return "Rename to '" + m_name + "'"; }
    Status redo(Scene& scene) override;
    void undo(Scene& scene) override;

private:
    NodeId m_id;
    std::string m_name, m_old;
};

class MoveNodeCommand : public Command {
public:
    MoveNodeCommand(NodeId id, NodeId newParent, std::size_t index = Scene::npos)
        : m_id(id), m_parent(newParent), m_index(index) {}
    std::string text() const override { return "Move node"; }
    Status redo(Scene& scene) override;
    void undo(Scene& scene) override;

private:
    NodeId m_id, m_parent;
    std::size_t m_index;
    std::pair<NodeId, std::size_t> m_old{kNoNode, 0};
};

/// Replaces a node's mesh payload (the old mesh is kept for undo; meshes are shared, not copied).
class SetMeshCommand : public Command {
public:
    SetMeshCommand(NodeId id, std::shared_ptr<const geom::TriangleMesh> mesh, std::string text = "Change mesh")
        : m_id(id), m_mesh(std::move(mesh)), m_text(std::move(text)) {}
    std::string text() const override { return m_text; }
    Status redo(Scene& scene) override;
    void undo(Scene& scene) override;

private:
    NodeId m_id;
    std::shared_ptr<const geom::TriangleMesh> m_mesh, m_old;
    std::string m_text;
};

/// Attaches a loaded volume to a volume node.
class SetVolumeCommand : public Command {
public:
    SetVolumeCommand(NodeId id, std::shared_ptr<const volume::Volume> volume) : m_id(id), m_volume(std::move(volume)) {}
    std::string text() const override { return "Load volume"; }
    Status redo(Scene& scene) override;
    void undo(Scene& scene) override;

private:
    NodeId m_id;
    std::shared_ptr<const volume::Volume> m_volume, m_old;
};

/// Replaces the whole scene by @p next (open a scene file; a change made on a detached copy);
/// undo puts back exactly what was there: nodes, ids and the next id.
class ReplaceSceneCommand : public Command {
public:
    ReplaceSceneCommand(Scene::State next, std::string text) : m_next(std::move(next)), m_text(std::move(text)) {}
    std::string text() const override { return m_text; }
    Status redo(Scene& scene) override;
    void undo(Scene& scene) override;

private:
    Scene::State m_next, m_old;
    std::string m_text;
};

/// Several commands as one undo step; if one fails, those before it are undone.
class MacroCommand : public Command {
public:
    explicit MacroCommand(std::string text) : m_text(std::move(text)) {}
    void add(std::unique_ptr<Command> command) { m_commands.push_back(std::move(command)); }
    std::size_t size() const { return m_commands.size(); }
    std::string text() const override { return m_text; }
    Status redo(Scene& scene) override;
    void undo(Scene& scene) override;

private:
    std::string m_text;
    std::vector<std::unique_ptr<Command>> m_commands;
};

class UndoStack {
public:
    /// @param limit the most undo steps kept (0: no limit)
    explicit UndoStack(Scene& scene, std::size_t limit = 0) : m_scene(scene), m_limit(limit) {}

    /// Runs the command's redo(); on success records it (dropping any redo steps), on failure
    /// discards it and returns its diagnostics, the scene unchanged. Inside a macro the command is
    /// applied and joins the macro.
    Status push(std::unique_ptr<Command> command);
    bool canUndo() const { return m_macro == nullptr && m_index > 0; }
    bool canRedo() const { return m_macro == nullptr && m_index < m_commands.size(); }
    /// Reverts the last step; false when there is none.
    bool undo();
    /// Re-applies the next step; false when there is none (or it failed, which is a bug).
    bool redo();
    std::string undoText() const { return canUndo() ? m_commands[m_index - 1]->text() : std::string(); }
    std::string redoText() const { return canRedo() ? m_commands[m_index]->text() : std::string(); }
    std::size_t count() const { return m_commands.size(); }
    std::size_t index() const { return m_index; }

    /// Marks the current state as saved; isClean() until the next change, undo or redo away from it.
    void setClean() { m_clean = m_index; }
    bool isClean() const { return m_clean && *m_clean == m_index && m_macro == nullptr; }
    void clear();

    /// Groups the commands pushed until endMacro() into one step.
    void beginMacro(std::string text);
    /// Closes the macro (an empty macro records nothing).
    void endMacro();

    Scene& scene() { return m_scene; }

private:
    Scene& m_scene;
    std::size_t m_limit;
    std::vector<std::unique_ptr<Command>> m_commands;
    std::size_t m_index = 0;
    std::optional<std::size_t> m_clean = std::size_t{0};
    std::unique_ptr<MacroCommand> m_macro;
    bool m_mergeable = true;  ///< false right after undo/redo/setClean: never merge across them
};

}  // namespace isolab::plugin
