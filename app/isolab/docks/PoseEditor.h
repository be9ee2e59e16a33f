#pragma once
/// @file PoseEditor.h
/// @brief The "Pose" dock: inverse kinematics on a figure picked in the 3-D view. Select a figure
/// or any part of it (a bone clicked in the 3-D view, a joint in the Scene dock): its joints are
/// drawn over the view at the Timeline's time, joined by its bones. Press a joint there to make it
/// the effector, drag it where it should go and release: the chain of the dock's joint count above
/// it turns to reach that point (animation.ik, damped least squares or CCD, honouring each joint's
/// "joint_limits"), keyed at the Timeline's time as one undo step, as `isolab-cli ik` does.
///
/// A figure is a group (below the scene's root) holding groups nested at least two deep: the
/// joints mocap makes, or any nested groups with rigid transforms. Its joints are its descendant
/// groups; the figure's own group (which may turn the figure upright) is not one.

#include <QDockWidget>

#include <string>
#include <vector>

#include "isolab/geom/Point3.h"
#include "isolab/geom/Result.h"
#include "isolab/plugin/Scene.h"

class QComboBox;
class QLabel;
class QSpinBox;

namespace isolab::app {

class PluginPanels;
class SurfaceView;

/// The figure @p id belongs to (itself, or its top-most group ancestor below the root, when that
/// holds groups nested two deep), or kNoNode.
plugin::NodeId figureOf(const plugin::Scene& scene, plugin::NodeId id);

class PoseEditor : public QDockWidget {
    Q_OBJECT
public:
    PoseEditor(PluginPanels& panels, SurfaceView* view, QWidget* parent = nullptr);
    ~PoseEditor() override;

    /// Edits the figure @p id belongs to (kNoNode or a node outside a figure: none, the hint shows).
    void setNode(plugin::NodeId id);
    plugin::NodeId figure() const { return m_figure; }

    /// The figure's joints as drawn (their order is the overlay's control points), world positions
    /// at the Timeline's time.
    const std::vector<plugin::NodeId>& joints() const { return m_joints; }
    const std::vector<geom::Point3>& jointPositions() const { return m_positions; }
    /// The joint pressed last (the effector), or kNoNode.
    plugin::NodeId effector() const { return m_effector; }
    void setEffector(plugin::NodeId joint);

    void setChainLength(int joints);
    int chainLength() const;
    void setMethod(const std::string& method);  ///< "dls" or "ccd"

    /// Turns the chain above the effector so that it reaches @p target (scene coordinates) and keys
    /// the pose at the Timeline's time (one undo step): what a drag's release does.
    Status reach(const geom::Point3& target);
    QString statusText() const;

private:
    void reload();

    PluginPanels& m_panels;
    SurfaceView* m_view;
    plugin::NodeId m_figure = plugin::kNoNode;
    plugin::NodeId m_effector = plugin::kNoNode;
    std::vector<plugin::NodeId> m_joints;
    std::vector<geom::Point3> m_positions;
    std::vector<std::vector<geom::Point3>> m_bones;
    QLabel* m_hint = nullptr;
    QWidget* m_form = nullptr;
    QLabel* m_summary = nullptr;
    QLabel* m_effectorLabel = nullptr;
    QSpinBox* m_chain = nullptr;
    QComboBox* m_method = nullptr;
    QLabel* m_status = nullptr;
};

}  // namespace isolab::app
