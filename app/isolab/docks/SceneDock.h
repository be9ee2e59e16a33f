#pragma once
/// @file SceneDock.h
/// @brief The "Scene" dock: the document's one scene (PluginPanels::scene()) as a tree of its nodes
/// (name, type, a visibility check box). Renaming (double-click or F2 on the name), the check box
/// and Delete are commands on the window's undo stack, like every other change; "Edit" (or
/// selecting a node a panel made) loads the node's parameters into its panel for re-editing. The
/// tree follows the scene through its observers.
///
/// Several nodes can be selected (Ctrl/Shift-click); "Union", "Intersection" and "Difference"
/// combine the selected nodes, in the order they were selected, into a csg node (CsgEditor.h);
/// selecting a csg node alone opens it in the "CSG node" dock, "Ungroup" dissolves it.

#include <QDockWidget>

#include <utility>
#include <vector>

#include "isolab/geom/MeshCsg.h"
#include "isolab/plugin/Value.h"

class QAction;
class QPushButton;
class QTreeWidget;
class QTreeWidgetItem;

namespace isolab::app {

class PluginPanels;

class SceneDock : public QDockWidget {
    Q_OBJECT
public:
    SceneDock(PluginPanels& panels, QWidget* parent = nullptr);

    QTreeWidget* tree() const { return m_tree; }
    /// The tree's item of node @p id, or nullptr.
    QTreeWidgetItem* itemOf(plugin::NodeId id) const;
    /// The selected node (the first selected when several are), or kNoNode.
    plugin::NodeId selectedNode() const;
    void selectNode(plugin::NodeId id);
    /// The selected nodes in the order they were selected.
    std::vector<plugin::NodeId> selectedNodes() const { return m_selectionOrder; }
    /// Selects @p ids, in this order (as Ctrl-clicks would).
    void selectNodes(const std::vector<plugin::NodeId>& ids);
    /// Rebuilds the tree from the scene (done on every scene change; selection kept).
    void refresh();

    /// The actions behind the buttons (tests and menus); each acts on the selected node.
    void renameSelected(const QString& name);
    void setSelectedVisible(bool visible);
    void deleteSelected();
    void editSelected();
    /// Combines the selected nodes (selection order) into a csg node; errors go to a dialog.
    void combineSelected(geom::CsgOperation operation);
    /// Dissolves the selected csg node into its operands.
    void ungroupSelected();

private:
    void onItemChanged(QTreeWidgetItem* item, int column);
    void onSelectionChanged();
    void report(const QString& title, const std::string& text);

    PluginPanels& m_panels;
    QTreeWidget* m_tree = nullptr;
    QPushButton* m_editButton = nullptr;
    QPushButton* m_deleteButton = nullptr;
    QPushButton* m_unionButton = nullptr;
    QPushButton* m_intersectionButton = nullptr;
    QPushButton* m_differenceButton = nullptr;
    QPushButton* m_ungroupButton = nullptr;
    std::vector<plugin::NodeId> m_selectionOrder;
    std::vector<std::pair<QAction*, QPushButton*>> m_menuActions;  ///< context menu entries and their buttons
    void updateSelectionOrder();
    void updateButtons();
    bool m_refreshing = false;
    bool m_checkToggled = false;  ///< the last itemChanged was the check box
};

}  // namespace isolab::app
