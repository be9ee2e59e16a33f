#pragma once
/// @file CsgEditor.h
/// @brief CSG trees built from scene nodes (course notes 8.2): the Scene dock's "Combine" makes a
/// "csg" node of the selected nodes, and the "CSG node" dock edits one (operation, voxel size,
/// operand order) with a live preview, Apply and Ungroup. Every change is one undo step on the
/// window's QUndoStack.
///
/// A csg node's mesh payload is libgeom's polygon CSG (MeshCsg.h) of its operands' meshes, folded
/// left in child order ((a ∘ b) ∘ c ...), each operand placed by its own transform into the csg
/// node's coordinates; the ray tracer renders the same tree exactly from the children (which are
/// hidden: the csg node's mesh is what the 3-D view shows). The level sets are computed off the GUI
/// thread: Combine, Apply and operand re-edits wait in a local event loop (the window repaints),
/// the preview runs in the background and the newest request wins.

#include <QDockWidget>

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "isolab/geom/MeshCsg.h"
#include "isolab/geom/Result.h"
#include "isolab/plugin/Scene.h"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QListWidget;
class QPushButton;

namespace isolab::plugin {
class MacroCommand;
}

namespace isolab::app {

class PluginPanels;

namespace csg {

/// One operand of a csg computation: its mesh (in its node's coordinates) and the matrix that
/// places it in the csg node's coordinates (row-major).
struct Operand {
    std::string name;  ///< for messages: "primitive 'sphere' (node 3)" (describeNode)
    std::shared_ptr<const geom::TriangleMesh> mesh;
    std::array<double, 16> csgFromOperand{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
};

/// The operands of csg node @p id (SceneQuery's csgOperands); fails as csgOperands does, or naming
/// the first operand without a mesh or with a bad transform.
Result<std::vector<Operand>> operandsOf(const plugin::Scene& scene, plugin::NodeId id);

/// The polygon CSG of @p operands folded left: each operand checked with checkSolid (the message
/// names the node and the face), then meshCsg at @p voxelSizeMm. Qt-free; runs on any thread.
Result<geom::CsgMesh> compute(const std::vector<Operand>& operands, geom::CsgOperation operation, double voxelSizeMm);

/// The default voxel size for @p operands: 1/100 of the largest edge of their joint bounding box
/// (in the csg node's coordinates), made coarser when the narrow bands would exceed the memory
/// guard (CsgOptions::maxActiveVoxels), rounded to 3 significant digits.
double defaultVoxelSize(const std::vector<Operand>& operands);

/// A detached copy of @p scene (no observers, no type table): scratch space for computations.
plugin::Scene detachedCopy(const plugin::Scene& scene);

}  // namespace csg

class CsgEditor : public QDockWidget {
    Q_OBJECT
public:
    CsgEditor(PluginPanels& panels, QWidget* parent = nullptr);
    ~CsgEditor() override;

    /// Combines @p operands (in this order; two or more nodes with meshes, none inside another or
    /// already an operand of a csg node) into a new csg node "<operation> N" in the first
    /// operand's place: the operands move under it (their world placement kept) and are hidden,
    /// its mesh is their CSG at the default voxel size. One undo step; on failure (bad operands:
    /// checkSolid's message with the face index) nothing changes and the message is returned.
    Result<plugin::NodeId> combine(const std::vector<plugin::NodeId>& operands, geom::CsgOperation operation);

    /// The csg node the dock edits (kNoNode: none; the dock then shows a hint).
    void setNode(plugin::NodeId id);
    plugin::NodeId node() const { return m_node; }

    /// The form's values (changing them starts a preview).
    geom::CsgOperation operation() const;
    /// The operation as the node stores it: union, merge, intersection or difference.
    std::string operationName() const;
    double voxelSize() const;
    void setOperation(geom::CsgOperation operation);
    void setVoxelSize(double mm);
    /// Moves operand @p index one place up (delta -1) or down (+1) in the form's order.
    void moveOperand(int index, int delta);
    /// The operand order in the form.
    const std::vector<plugin::NodeId>& operandOrder() const { return m_order; }

    /// True while a preview is computing or waiting to start.
    bool previewBusy() const;
    /// The last preview's outcome text ("" while none).
    QString previewStatus() const;
    /// Commits the form (operation, voxel size, order and the recomputed mesh) as one undo step.
    Status apply();
    /// Dissolves csg node @p id into its operands (placed and visible again) as one undo step.
    Status ungroup(plugin::NodeId id);

    /// Adds to @p macro the recomputed meshes of every csg ancestor of @p changed, bottom up, as
    /// they are in @p after (the scene with the edit applied; it gets the new meshes). Used when
    /// an operand is re-edited, so the edit and its csg updates are one undo step.
    Status appendAncestorUpdates(plugin::Scene& after, plugin::NodeId changed, plugin::MacroCommand& macro);
    /// Deletes @p id, an operand (at any depth) of csg nodes, and recomputes those csg nodes, as
    /// one undo step; refused when a csg node would be left without operands.
    Status removeOperand(plugin::NodeId id);
    /// True when @p id is an operand (at any depth) of a csg node.
    static bool hasCsgAncestor(const plugin::Scene& scene, plugin::NodeId id);

signals:
    void previewFinished();

private:
    void loadFromNode();
    void requestPreview();
    void startWorker(std::function<void()> job);
    void onPreviewDone(std::uint64_t generation, Result<geom::CsgMesh> result);
    /// Runs @p job on a worker thread, waiting in a local event loop.
    void runBlocking(const std::function<void()>& job);
    /// Recomputes, in @p scratch, the mesh of every csg ancestor of @p from, nearest first
    /// (each change listed in @p changes when given).
    Status recomputeAncestors(plugin::Scene& scratch, plugin::NodeId from,
                              std::vector<std::pair<plugin::NodeId, std::shared_ptr<const geom::TriangleMesh>>>* changes);
    void onSceneChanged();
    void updateButtons();
    void report(const QString& title, const Status& status);

    PluginPanels& m_panels;
    plugin::NodeId m_node = plugin::kNoNode;
    std::optional<plugin::Node> m_loaded;  ///< the node as the form was loaded from it
    std::vector<plugin::NodeId> m_order;
    QLabel* m_hint = nullptr;
    QWidget* m_form = nullptr;
    QComboBox* m_operation = nullptr;
    QDoubleSpinBox* m_voxel = nullptr;
    QListWidget* m_operands = nullptr;
    QPushButton* m_up = nullptr;
    QPushButton* m_down = nullptr;
    QPushButton* m_apply = nullptr;
    QPushButton* m_ungroup = nullptr;
    QLabel* m_status = nullptr;
    bool m_loading = false;
    bool m_blocking = false;

    // The preview worker: one job at a time; a newer request replaces a waiting one and makes the
    // running one's result stale (the newest request wins).
    std::uint64_t m_generation = 0;
    bool m_previewRunning = false;
    std::function<void()> m_pendingJob;
    std::thread m_worker;
    QString m_previewStatus;
};

}  // namespace isolab::app
