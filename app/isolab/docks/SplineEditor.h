#pragma once
/// @file SplineEditor.h
/// @brief The "Spline" dock: edits the curve or surface node selected in the Scene dock. Its
/// control polygon or net, knot points and (curves) curvature comb are drawn over the 3-D view,
/// where control points are dragged (a live preview while dragging, one undo step on release);
/// the table edits coordinates and weights, the fields the degree and knots; insert knot and
/// elevate degree run the splines plugin's algorithms. Joins (SplineEditing.h) keep the chosen
/// continuity (C0, G1 or C1) while points move, and "Make joins" imposes it on all of them.
/// Every change is one step on the window's undo stack; the scene (and so the session and scene
/// files) holds the result. A change the node would refuse (a knot vector of the wrong length, a
/// zero weight) is shown in the dock's status line and changes nothing.

#include <QDockWidget>

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/SplineEditing.h"
#include "isolab/plugin/Parameter.h"
#include "isolab/plugin/Scene.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;
class QTableWidget;

namespace isolab::app {

class PluginPanels;
class SurfaceView;

class SplineEditor : public QDockWidget {
    Q_OBJECT
public:
    SplineEditor(PluginPanels& panels, SurfaceView* view, QWidget* parent = nullptr);
    ~SplineEditor() override;

    /// Edits curve or surface node @p id (kNoNode, or a node of another type: nothing, a hint).
    void setNode(plugin::NodeId id);
    plugin::NodeId node() const { return m_node; }
    /// The net as last loaded from the scene (nullopt: no node).
    const std::optional<splines::ControlNet>& net() const { return m_net; }

    void setJoinRule(splines::JoinRule rule);
    splines::JoinRule joinRule() const;
    void setOverlayOptions(const splines::OverlayOptions& options);
    splines::OverlayOptions overlayOptions() const;
    /// The control point selected (in the table and the view), -1: none.
    int selectedPoint() const { return m_selected; }
    void selectPoint(int index);

    /// The edits behind the dock's widgets (tests and the view's drags); each is one undo step or,
    /// failing, changes nothing and returns why.
    Status movePoint(int index, const geom::Point3& local);
    Status setWeight(int index, double weight);
    Status setKnots(bool alongV, const std::vector<double>& knots);
    Status setDegree(bool alongV, int degree);
    Status enforceJoins();
    Status insertKnot(bool alongV, double u);
    Status elevateDegree(bool alongV);

    /// The dock's status line ("" when all is well).
    QString statusText() const;

private:
    void reload();
    void fillTable();
    void updateOverlay();
    void onCellChanged(int row, int column);
    void onDragged(int index, const geom::Point3& world);
    void onReleased(int index, const geom::Point3& world);
    Status push(const std::map<std::string, plugin::Value>& changes, const std::string& text);
    void report(const Status& status);

    PluginPanels& m_panels;
    SurfaceView* m_view;
    plugin::NodeId m_node = plugin::kNoNode;
    std::optional<splines::ControlNet> m_net;
    int m_selected = -1;
    bool m_loading = false;
    bool m_dragged = false;  ///< a drag moved a point since the press

    QLabel* m_hint = nullptr;
    QWidget* m_form = nullptr;
    QLabel* m_summary = nullptr;
    QCheckBox* m_showPolygon = nullptr;
    QCheckBox* m_showKnots = nullptr;
    QCheckBox* m_showComb = nullptr;
    QDoubleSpinBox* m_combScale = nullptr;
    QComboBox* m_joinRule = nullptr;
    QPushButton* m_enforce = nullptr;
    QTableWidget* m_table = nullptr;
    QSpinBox* m_degreeU = nullptr;
    QSpinBox* m_degreeV = nullptr;
    QLineEdit* m_knotsU = nullptr;
    QLineEdit* m_knotsV = nullptr;
    QDoubleSpinBox* m_knotValue = nullptr;
    QComboBox* m_direction = nullptr;
    QPushButton* m_insertKnot = nullptr;
    QPushButton* m_elevate = nullptr;
    QLabel* m_status = nullptr;
};

}  // namespace isolab::app
