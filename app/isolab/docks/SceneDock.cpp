#include "SceneDock.h"

#include <QAction>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QTreeWidget>
#include <QTreeWidgetItemIterator>
#include <QVBoxLayout>

#include <algorithm>

#include "CsgEditor.h"
#include "PoseEditor.h"
#include "TimelineDock.h"
#include "SplineEditor.h"
#include "SubdivisionEditor.h"
#include "PluginPanels.h"
#include "isolab/plugin/Command.h"

namespace isolab::app {

using namespace plugin;

namespace {

constexpr int kIdRole = Qt::UserRole;

bool nodeVisible(const Node& node) {
    const Value* v = node.property("visible");
    return !v || !std::holds_alternative<bool>(*v) || std::get<bool>(*v);
}

NodeId idOf(const QTreeWidgetItem* item) { return item ? item->data(0, kIdRole).toULongLong() : kNoNode; }

}  // namespace

SceneDock::SceneDock(PluginPanels& panels, QWidget* parent) : QDockWidget(tr("Scene"), parent), m_panels(panels) {
    setObjectName("sceneDock");
    auto* content = new QWidget(this);
    auto* layout = new QVBoxLayout(content);
    layout->setContentsMargins(4, 4, 4, 4);
    m_tree = new QTreeWidget(content);
    m_tree->setObjectName("sceneTree");
    m_tree->setColumnCount(2);
    m_tree->setHeaderLabels({tr("Name"), tr("Type")});
    m_tree->header()->setSectionResizeMode(0, QHeaderView::Stretch);
    m_tree->header()->setSectionResizeMode(1, QHeaderView::ResizeToContents);
    m_tree->header()->setStretchLastSection(false);
    m_tree->setSelectionMode(QAbstractItemView::ExtendedSelection);
    m_tree->setEditTriggers(QAbstractItemView::DoubleClicked | QAbstractItemView::EditKeyPressed);
    m_tree->setToolTip(tr("The document's scene: double-click a name to rename it, the check box shows or hides a node"));
    auto* buttons = new QHBoxLayout;
    m_editButton = new QPushButton(tr("Edit"), content);
    m_editButton->setObjectName("editNode");
    m_editButton->setToolTip(tr("Load the node's parameters into the panel that made it"));
    m_deleteButton = new QPushButton(tr("Delete"), content);
    m_deleteButton->setObjectName("deleteNode");
    m_deleteButton->setToolTip(tr("Remove the node and its children (undoable)"));
    buttons->addWidget(m_editButton);
    buttons->addWidget(m_deleteButton);
    buttons->addStretch(1);
    // Combine the selection (in selection order) into a csg node; Ungroup dissolves one.
    auto* combine = new QHBoxLayout;
    combine->addWidget(new QLabel(tr("Combine:"), content));
    const auto makeButton = [&](const QString& text, const char* name, const QString& tip) {
        auto* b = new QPushButton(text, content);
        b->setObjectName(name);
        b->setToolTip(tip);
        combine->addWidget(b);
        return b;
    };
    m_unionButton = makeButton(tr("Union"), "combineUnion", tr("A csg node: the union of the selected nodes (Ctrl-click to select several)"));
    m_intersectionButton = makeButton(tr("Intersection"), "combineIntersection", tr("A csg node: the intersection of the selected nodes"));
    m_differenceButton = makeButton(tr("Difference"), "combineDifference",
                                    tr("A csg node: the first selected node minus the others, in the order they were selected"));
    m_ungroupButton = makeButton(tr("Ungroup"), "ungroupNode", tr("Dissolve the selected csg node into its operands (undoable)"));
    combine->addStretch(1);
    layout->addWidget(m_tree, 1);
    layout->addLayout(buttons);
    layout->addLayout(combine);
    setWidget(content);

    auto* deleteAction = new QAction(tr("Delete node"), m_tree);
    deleteAction->setShortcut(QKeySequence::Delete);
    deleteAction->setShortcutContext(Qt::WidgetShortcut);
    m_tree->addAction(deleteAction);
    connect(deleteAction, &QAction::triggered, this, &SceneDock::deleteSelected);
    connect(m_editButton, &QPushButton::clicked, this, &SceneDock::editSelected);
    connect(m_deleteButton, &QPushButton::clicked, this, &SceneDock::deleteSelected);
    connect(m_unionButton, &QPushButton::clicked, this, [this] { combineSelected(geom::CsgOperation::Union); });
    connect(m_intersectionButton, &QPushButton::clicked, this, [this] { combineSelected(geom::CsgOperation::Intersection); });
    connect(m_differenceButton, &QPushButton::clicked, this, [this] { combineSelected(geom::CsgOperation::Difference); });
    connect(m_ungroupButton, &QPushButton::clicked, this, &SceneDock::ungroupSelected);
    // The same in the tree's context menu (beside Delete).
    m_tree->setContextMenuPolicy(Qt::ActionsContextMenu);
    const auto menuAction = [this](const QString& text, QPushButton* button) {
        auto* action = new QAction(text, m_tree);
        m_tree->addAction(action);
        connect(action, &QAction::triggered, button, &QPushButton::click);
        m_menuActions.emplace_back(action, button);
    };
    menuAction(tr("Combine: Union"), m_unionButton);
    menuAction(tr("Combine: Intersection"), m_intersectionButton);
    menuAction(tr("Combine: Difference"), m_differenceButton);
    menuAction(tr("Ungroup"), m_ungroupButton);
    connect(m_tree, &QTreeWidget::itemChanged, this, &SceneDock::onItemChanged);
    connect(m_tree, &QTreeWidget::itemSelectionChanged, this, &SceneDock::onSelectionChanged);
    // A click on the node already selected (after the panel's New) opens it again; a click on the
    // check box only toggles visibility.
    connect(m_tree, &QTreeWidget::itemClicked, this, [this](QTreeWidgetItem* item, int) {
        const bool toggled = m_checkToggled;
        m_checkToggled = false;
        const NodeId id = idOf(item);
        const std::string editor = m_panels.editorOf(id);
        if (toggled || m_selectionOrder.size() != 1 || editor.empty() || m_panels.running() || m_panels.editedNode(editor) == id) return;
        (void)m_panels.editNode(id);
    });
    connect(&m_panels, &PluginPanels::sceneChanged, this, &SceneDock::refresh);
    refresh();
}

QTreeWidgetItem* SceneDock::itemOf(NodeId id) const {
    for (QTreeWidgetItemIterator it(m_tree); *it; ++it)
        if (idOf(*it) == id) return *it;
    return nullptr;
}

NodeId SceneDock::selectedNode() const {
    if (!m_selectionOrder.empty()) return m_selectionOrder.front();
    const auto items = m_tree->selectedItems();
    return items.isEmpty() ? kNoNode : idOf(items.front());
}

void SceneDock::selectNode(NodeId id) {
    if (QTreeWidgetItem* item = itemOf(id)) m_tree->setCurrentItem(item);
    else m_tree->clearSelection();
}

void SceneDock::selectNodes(const std::vector<NodeId>& ids) {
    m_tree->clearSelection();
    for (NodeId id : ids)
        if (QTreeWidgetItem* item = itemOf(id)) {
            m_tree->setCurrentItem(item, 0, QItemSelectionModel::Select);
        }
}

void SceneDock::updateSelectionOrder() {
    std::vector<NodeId> now;
    for (QTreeWidgetItem* item : m_tree->selectedItems()) now.push_back(idOf(item));
    std::vector<NodeId> order;
    for (NodeId id : m_selectionOrder)  // kept in the order they were selected
        if (std::find(now.begin(), now.end(), id) != now.end()) order.push_back(id);
    for (NodeId id : now)  // newly selected ones at the end
        if (std::find(order.begin(), order.end(), id) == order.end()) order.push_back(id);
    m_selectionOrder = std::move(order);
}

void SceneDock::updateButtons() {
    const Scene* scene = m_panels.scene();
    const NodeId now = selectedNode();
    const bool single = m_selectionOrder.size() == 1;
    m_editButton->setEnabled(single && !m_panels.editorOf(now).empty());
    m_deleteButton->setEnabled(single && now != scene->rootId());
    const bool several = m_selectionOrder.size() >= 2;
    m_unionButton->setEnabled(several);
    m_intersectionButton->setEnabled(several);
    m_differenceButton->setEnabled(several);
    const Node* node = scene->find(now);
    m_ungroupButton->setEnabled(single && node && node->type == "csg");
    for (auto& [action, button] : m_menuActions) action->setEnabled(button->isEnabled());
}

void SceneDock::combineSelected(geom::CsgOperation operation) {
    CsgEditor* editor = m_panels.csgEditor();
    if (!editor) return;
    auto made = editor->combine(m_selectionOrder, operation);
    if (!made) {
        m_panels.showError(tr("Cannot combine"), QString::fromStdString(made.errorText()));
        return;
    }
    refresh();
    selectNode(*made);
}

void SceneDock::ungroupSelected() {
    CsgEditor* editor = m_panels.csgEditor();
    if (!editor || m_selectionOrder.size() != 1) return;
    if (auto ok = editor->ungroup(selectedNode()); !ok) m_panels.showError(tr("Cannot ungroup"), QString::fromStdString(ok.errorText()));
}

void SceneDock::refresh() {
    const Scene* scene = m_panels.scene();
    const std::vector<NodeId> selected = m_selectionOrder;
    m_refreshing = true;
    m_tree->clear();
    std::map<NodeId, QTreeWidgetItem*> items;
    for (NodeId id : scene->nodeIds()) {
        const Node& node = scene->node(id);
        auto parent = items.find(node.parent);
        auto* item = parent == items.end() ? new QTreeWidgetItem(m_tree) : new QTreeWidgetItem(parent->second);
        item->setData(0, kIdRole, QVariant::fromValue<qulonglong>(id));
        item->setText(0, QString::fromStdString(node.name));
        item->setText(1, QString::fromStdString(node.type));
        Qt::ItemFlags flags = Qt::ItemIsEnabled | Qt::ItemIsSelectable | Qt::ItemIsEditable;
        if (id != scene->rootId()) {
            flags |= Qt::ItemIsUserCheckable;
            item->setCheckState(0, nodeVisible(node) ? Qt::Checked : Qt::Unchecked);
        }
        item->setFlags(flags);
        const std::string editor = m_panels.editorOf(id);
        item->setToolTip(0, editor.empty() ? tr("node %1").arg(id) : tr("node %1, made by %2 (Edit re-runs it)").arg(id).arg(QString::fromStdString(editor)));
        items[id] = item;
    }
    m_tree->expandAll();
    m_selectionOrder.clear();
    for (NodeId id : selected)
        if (QTreeWidgetItem* item = itemOf(id)) {
            item->setSelected(true);
            m_selectionOrder.push_back(id);
        }
    m_refreshing = false;
    const NodeId now = selectedNode();
    m_panels.setHighlightedNode(now);
    updateButtons();
}

void SceneDock::report(const QString& title, const std::string& text) {
    QMessageBox::warning(this, title, QString::fromStdString(text));
}

void SceneDock::renameSelected(const QString& name) {
    const NodeId id = selectedNode();
    const Node* node = m_panels.scene()->find(id);
    if (!node || node->name == name.toStdString()) return;
    if (auto ok = m_panels.push(std::make_unique<RenameNodeCommand>(id, name.toStdString())); !ok)
        report(tr("Cannot rename"), ok.errorText());
}

void SceneDock::setSelectedVisible(bool visible) {
    const NodeId id = selectedNode();
    const Node* node = m_panels.scene()->find(id);
    if (!node || id == m_panels.scene()->rootId() || nodeVisible(*node) == visible) return;
    if (auto ok = m_panels.push(std::make_unique<SetPropertyCommand>(id, "visible", Value(visible))); !ok)
        report(tr("Cannot change visibility"), ok.errorText());
}

void SceneDock::deleteSelected() {
    const NodeId id = selectedNode();
    if (id == kNoNode || id == m_panels.scene()->rootId() || m_selectionOrder.size() > 1) return;
    // An operand of csg nodes: they are recomputed without it (the same undo step).
    if (CsgEditor* csg = m_panels.csgEditor(); csg && CsgEditor::hasCsgAncestor(*m_panels.scene(), id)) {
        if (auto ok = csg->removeOperand(id); !ok) report(tr("Cannot delete"), ok.errorText());
        return;
    }
    if (auto ok = m_panels.push(std::make_unique<RemoveNodeCommand>(id)); !ok) report(tr("Cannot delete"), ok.errorText());
}

void SceneDock::editSelected() {
    const NodeId id = selectedNode();
    if (id == kNoNode) return;
    if (auto ok = m_panels.editNode(id); !ok) report(tr("Cannot edit"), ok.errorText());
}

void SceneDock::onItemChanged(QTreeWidgetItem* item, int column) {
    if (m_refreshing || column != 0) return;
    const NodeId id = idOf(item);
    const Node* node = m_panels.scene()->find(id);
    if (!node) return;
    m_tree->setCurrentItem(item);
    // One signal for the name and the check box: compare both with the node.
    if (item->text(0).toStdString() != node->name) {
        renameSelected(item->text(0));
        return;
    }
    if (id != m_panels.scene()->rootId()) {
        const bool checked = item->checkState(0) == Qt::Checked;
        if (checked != nodeVisible(*node)) {
            m_checkToggled = true;
            setSelectedVisible(checked);
        }
    }
}

void SceneDock::onSelectionChanged() {
    if (m_refreshing) return;
    updateSelectionOrder();
    const NodeId id = selectedNode();
    m_panels.setHighlightedNode(id);
    updateButtons();
    const bool single = m_selectionOrder.size() == 1;
    if (TimelineDock* timeline = m_panels.timeline()) timeline->setNode(single ? id : kNoNode);
    // A csg node selected alone opens in the "CSG node" dock.
    if (CsgEditor* csg = m_panels.csgEditor()) {
        const Node* node = single ? m_panels.scene()->find(id) : nullptr;
        const bool isCsg = node && node->type == "csg";
        csg->setNode(isCsg ? id : kNoNode);
        if (isCsg) {
            csg->show();
            csg->raise();
        }
    }
    // A curve or surface selected alone opens in the "Spline" dock (its net drawn over the view).
    if (SplineEditor* spline = m_panels.splineEditor()) {
        const Node* node = single ? m_panels.scene()->find(id) : nullptr;
        const bool isSpline = node && (node->type == "curve" || node->type == "surface");
        spline->setNode(isSpline ? id : kNoNode);
        if (isSpline) {
            spline->show();
            spline->raise();
        }
    }
    // A subdivision node selected alone opens in the "Subdivision" dock (its cage drawn over it).
    if (SubdivisionEditor* subdivision = m_panels.subdivisionEditor()) {
        const bool isSubdivision = single && m_panels.editorOf(id) == SubdivisionEditor::kAlgorithm;
        subdivision->setNode(isSubdivision ? id : kNoNode);
        if (isSubdivision) {
            subdivision->show();
            subdivision->raise();
        }
    }
    // A figure's joint or bone selected alone opens the figure in the "Pose" dock (its joints
    // drawn over the view, draggable by inverse kinematics).
    if (PoseEditor* pose = m_panels.poseEditor()) {
        const NodeId figure = single ? figureOf(*m_panels.scene(), id) : kNoNode;
        pose->setNode(figure == kNoNode ? kNoNode : id);
        if (figure != kNoNode) {
            pose->show();
            pose->raise();
        }
    }
    // Selecting a node a panel made opens it in that panel.
    const bool editable = single && !m_panels.editorOf(id).empty();
    if (editable && !m_panels.running()) (void)m_panels.editNode(id);
}

}  // namespace isolab::app
