#pragma once
/// @file SceneDock.h
/// @brief The "Scene" dock: the plugins' scene (PluginPanels::scene()) as a tree of its nodes
/// (name, type, a visibility check box). Renaming (double-click or F2 on the name), the check box
/// and Delete are commands on the window's undo stack, like every other change; "Edit" (or
/// selecting a node a panel made) loads the node's parameters into its panel for re-editing. The
/// tree follows the scene through its observers.

#include <QDockWidget>

#include "isolab/plugin/Value.h"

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
    /// The selected node, or kNoNode.
    plugin::NodeId selectedNode() const;
    void selectNode(plugin::NodeId id);
    /// Rebuilds the tree from the scene (done on every scene change; selection kept).
    void refresh();

    /// The actions behind the buttons (tests and menus); each acts on the selected node.
    void renameSelected(const QString& name);
    void setSelectedVisible(bool visible);
    void deleteSelected();
    void editSelected();

private:
    void onItemChanged(QTreeWidgetItem* item, int column);
    void onSelectionChanged();
    void report(const QString& title, const std::string& text);

    PluginPanels& m_panels;
    QTreeWidget* m_tree = nullptr;
    QPushButton* m_editButton = nullptr;
    QPushButton* m_deleteButton = nullptr;
    bool m_refreshing = false;
    bool m_checkToggled = false;  ///< the last itemChanged was the check box
};

}  // namespace isolab::app
