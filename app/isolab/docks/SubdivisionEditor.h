#pragma once
/// @file SubdivisionEditor.h
/// @brief The "Subdivision" dock: for a mesh node made by the subdivision plugin's panel (its
/// recorded algorithm subdivision.surface), draws the control cage over the smooth result in the
/// 3-D view (edges in yellow, creased edges in red, corners in cyan) and sets creases and corners
/// by clicking there: a click on a cage edge creases it with the dock's sharpness (or removes its
/// crease), a click on a cage vertex makes it a corner (or removes it). Each change re-runs the
/// node's subdivision with the new creases and corners through the panel (PluginPanels::apply):
/// one undo step, recorded on the node (so sessions and scene files keep it). The level and
/// scheme are changed live in the panel itself.

#include <QDockWidget>

#include <array>
#include <cstdint>
#include <vector>

#include "isolab/geom/PolygonMesh.h"
#include "isolab/geom/Result.h"
#include "isolab/plugin/Parameter.h"
#include "isolab/plugin/Scene.h"

class QDoubleSpinBox;
class QLabel;
class QListWidget;
class QPushButton;

namespace isolab::app {

class PluginPanels;
class SurfaceView;

class SubdivisionEditor : public QDockWidget {
    Q_OBJECT
public:
    /// The algorithm whose nodes the dock edits.
    static constexpr const char* kAlgorithm = "subdivision.surface";

    SubdivisionEditor(PluginPanels& panels, SurfaceView* view, QWidget* parent = nullptr);
    ~SubdivisionEditor() override;

    /// Edits @p id when the subdivision panel made it (else nothing, and the dock shows a hint).
    void setNode(plugin::NodeId id);
    plugin::NodeId node() const { return m_node; }

    /// The cage as the node's subdivision refines it (world coordinates), and its edges (a < b).
    const geom::PolygonMesh& cage() const { return m_cage; }
    const std::vector<std::array<std::uint32_t, 2>>& edges() const { return m_edges; }

    void setSharpness(double sharpness);
    double sharpness() const;
    /// Creases the cage edge a-b with the dock's sharpness, or removes its crease (one undo step).
    Status toggleCrease(std::uint32_t a, std::uint32_t b);
    /// Makes cage vertex @p v a corner with the dock's sharpness, or removes it (one undo step).
    Status toggleCorner(std::uint32_t v);
    /// The node's creases (a, b, sharpness) and corners (v, sharpness) as recorded.
    std::vector<double> creases() const;
    std::vector<double> corners() const;
    QString statusText() const;

private:
    void reload();
    /// Re-runs the node through its panel with these creases and corners (one undo step).
    Status commit(const std::vector<double>& creases, const std::vector<double>& corners);

    PluginPanels& m_panels;
    SurfaceView* m_view;
    plugin::NodeId m_node = plugin::kNoNode;
    geom::PolygonMesh m_cage;
    std::vector<std::array<std::uint32_t, 2>> m_edges;
    plugin::ParameterValues m_values;
    QLabel* m_hint = nullptr;
    QWidget* m_form = nullptr;
    QLabel* m_summary = nullptr;
    QDoubleSpinBox* m_sharpness = nullptr;
    QListWidget* m_list = nullptr;
    QPushButton* m_remove = nullptr;
    QLabel* m_status = nullptr;
};

}  // namespace isolab::app
