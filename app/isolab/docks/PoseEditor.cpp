// The "Pose" dock (PoseEditor.h).
#include "docks/PoseEditor.h"

#include <QComboBox>
#include <QFormLayout>
#include <QLabel>
#include <QSpinBox>
#include <QVBoxLayout>

#include <functional>

#include "core/SplineEditing.h"
#include "docks/EditorDockBody.h"
#include "docks/PluginPanels.h"
#include "docks/TimelineDock.h"
#include "isolab/plugin/Parameter.h"
#include "isolab/plugin/SceneQuery.h"
#include "isolab/plugin/SceneTime.h"
#include "views/SurfaceView.h"

namespace isolab::app {

using namespace plugin;

namespace {

constexpr const char* kIk = "animation.ik";

bool isGroup(const Scene& scene, NodeId id) { return scene.contains(id) && scene.node(id).type == "group"; }

/// Whether @p id holds a group that holds a group (a chain of two joints at least).
bool holdsChain(const Scene& scene, NodeId id) {
    for (NodeId child : scene.node(id).children)
        if (isGroup(scene, child))
            for (NodeId grandchild : scene.node(child).children)
                if (isGroup(scene, grandchild)) return true;
    return false;
}

}  // namespace

NodeId figureOf(const Scene& scene, NodeId id) {
    if (!scene.contains(id) || id == scene.rootId()) return kNoNode;
    // Up to the top-most group below the root: the figure's own group.
    NodeId top = kNoNode;
    for (NodeId n = id; n != kNoNode && n != scene.rootId(); n = scene.node(n).parent)
        if (isGroup(scene, n)) top = n;
    return top != kNoNode && holdsChain(scene, top) ? top : kNoNode;
}

PoseEditor::PoseEditor(PluginPanels& panels, SurfaceView* view, QWidget* parent)
    : QDockWidget(tr("Pose"), parent), m_panels(panels), m_view(view) {
    setObjectName("poseDock");
    const EditorDockBody body = makeEditorDockBody(this,
                                                   tr("Select a figure, or click one of its bones in the 3-D view: its joints are drawn there. "
                                                      "Drag a joint and release it: the joints above it turn to reach that point (inverse "
                                                      "kinematics), keyed at the Timeline's time."),
                                                   "pose");
    m_hint = body.hint;
    m_form = body.form;
    m_summary = body.summary;
    m_status = body.status;
    m_status->setStyleSheet({});  // results, not only errors
    QFormLayout* form = body.formLayout;
    m_effectorLabel = new QLabel(tr("none: press a joint in the 3-D view"), m_form);
    m_effectorLabel->setObjectName("poseEffector");
    m_chain = new QSpinBox(m_form);
    m_chain->setObjectName("poseChain");
    m_chain->setRange(1, 16);
    m_chain->setValue(2);
    m_chain->setToolTip(tr("How many joints turn: the effector's parent and that many minus one above it"));
    m_method = new QComboBox(m_form);
    m_method->setObjectName("poseMethod");
    m_method->addItem(tr("Damped least squares"), "dls");
    m_method->addItem(tr("Cyclic coordinate descent"), "ccd");
    m_method->setToolTip(tr("DLS turns the chain's joints together, smoothly; CCD one joint at a time from the effector up"));
    auto* limits = new QLabel(tr("Joint limits: a joint's 'joint_limits' property (Scene dock), degrees zmin zmax xmin xmax ymin ymax."), m_form);
    limits->setWordWrap(true);
    form->addRow(tr("Effector"), m_effectorLabel);
    form->addRow(tr("Joints that turn"), m_chain);
    form->addRow(tr("Method"), m_method);
    form->addRow(limits);
    form->addRow(m_status);
    body.layout->addStretch(1);

    connect(&m_panels, &PluginPanels::sceneChanged, this, [this] {
        if (m_figure == kNoNode) return;
        if (!m_panels.scene()->contains(m_figure)) setNode(kNoNode);
        else reload();
    });
    if (TimelineDock* timeline = m_panels.timeline())
        connect(timeline, &TimelineDock::timeChanged, this, [this](double) {
            if (m_figure != kNoNode) reload();
        });
    if (m_view) {
        connect(m_view, &SurfaceView::controlPointPressed, this, [this](int index) {
            if (m_figure == kNoNode || index < 0 || index >= static_cast<int>(m_joints.size())) return;
            setEffector(m_joints[static_cast<std::size_t>(index)]);
        });
        connect(m_view, &SurfaceView::controlPointDragged, this, [this](int index, double x, double y, double z) {
            if (m_figure == kNoNode || index < 0 || index >= static_cast<int>(m_joints.size())) return;
            // The joint follows the mouse until the release solves the pose.
            splines::EditOverlay overlay = m_view->editOverlay();
            if (static_cast<std::size_t>(index) >= overlay.controlPoints.size()) return;
            overlay.highlighted = {{m_positions[static_cast<std::size_t>(index)], geom::Point3{x, y, z}}};
            overlay.controlPoints[static_cast<std::size_t>(index)] = {x, y, z};
            m_view->setEditOverlay(overlay);
        });
        connect(m_view, &SurfaceView::controlPointReleased, this, [this](int index, double x, double y, double z) {
            if (m_figure == kNoNode || index < 0 || index >= static_cast<int>(m_joints.size())) return;
            setEffector(m_joints[static_cast<std::size_t>(index)]);
            if (auto ok = reach({x, y, z}); !ok) reload();
        });
    }
}

PoseEditor::~PoseEditor() = default;

void PoseEditor::setNode(NodeId id) {
    const NodeId figure = figureOf(*m_panels.scene(), id);
    const bool had = m_figure != kNoNode;
    if (figure != m_figure) m_effector = kNoNode;
    m_figure = figure;
    m_status->clear();
    if (m_figure == kNoNode) {
        m_hint->show();
        m_form->hide();
        m_joints.clear();
        m_positions.clear();
        if (had && m_view) m_view->setEditOverlay({});
        return;
    }
    // A joint selected in the Scene dock is the effector.
    if (id != m_figure && isGroup(*m_panels.scene(), id)) m_effector = id;
    reload();
}

void PoseEditor::setEffector(NodeId joint) {
    m_effector = joint;
    reload();
}

void PoseEditor::setChainLength(int joints) { m_chain->setValue(joints); }
int PoseEditor::chainLength() const { return m_chain->value(); }
void PoseEditor::setMethod(const std::string& method) { m_method->setCurrentIndex(std::max(0, m_method->findData(QString::fromStdString(method)))); }
QString PoseEditor::statusText() const { return m_status->text(); }

void PoseEditor::reload() {
    const Scene& stored = *m_panels.scene();
    m_joints.clear();
    m_positions.clear();
    m_bones.clear();
    auto evaluated = sceneAtTime(stored, m_panels.time());
    if (!evaluated) {
        m_status->setText(QString::fromStdString(evaluated.errorText()));
        if (m_view) m_view->setEditOverlay({});
        return;
    }
    // The joints depth first, each with the position of its origin in the scene.
    std::vector<int> parentIndex;
    const std::function<void(NodeId, int)> visit = [&](NodeId id, int parent) {
        for (NodeId child : evaluated->node(id).children) {
            if (!isGroup(*evaluated, child)) continue;
            auto world = worldTransform(*evaluated, child);
            if (!world) continue;
            const int index = static_cast<int>(m_joints.size());
            m_joints.push_back(child);
            m_positions.push_back((*world)(geom::Point3{0, 0, 0}));
            parentIndex.push_back(parent);
            visit(child, index);
        }
    };
    visit(m_figure, -1);
    int selected = -1;
    for (std::size_t i = 0; i < m_joints.size(); ++i) {
        if (m_joints[i] == m_effector) selected = static_cast<int>(i);
        if (parentIndex[i] >= 0) m_bones.push_back({m_positions[static_cast<std::size_t>(parentIndex[i])], m_positions[i]});
    }
    if (selected < 0) m_effector = kNoNode;
    m_hint->hide();
    m_form->show();
    m_summary->setText(tr("Figure '%1': %2 joints, posed at %3 s")
                           .arg(QString::fromStdString(stored.node(m_figure).name))
                           .arg(m_joints.size())
                           .arg(m_panels.time(), 0, 'f', 3));
    m_effectorLabel->setText(m_effector == kNoNode ? tr("none: press a joint in the 3-D view") : QString::fromStdString(stored.node(m_effector).name));
    if (!m_view) return;
    splines::EditOverlay overlay;
    overlay.polygon = m_bones;
    overlay.controlPoints = m_positions;
    overlay.selected = selected;
    overlay.dragPoints = true;
    m_view->setEditOverlay(overlay);
}

Status PoseEditor::reach(const geom::Point3& target) {
    if (m_figure == kNoNode || m_effector == kNoNode) return Status::failure("press a joint of a figure in the 3-D view first");
    ParameterValues values;
    values.set("effector", Value(m_panels.scene()->node(m_effector).name));
    values.set("figure", Value(NodeRef{m_figure}));
    values.set("joints", Value(static_cast<std::int64_t>(m_chain->value())));
    values.set("target", Value(Vec3{target.x, target.y, target.z}));
    values.set("time", Value(m_panels.time()));
    values.set("method", Value(m_method->currentData().toString().toStdString()));
    auto ran = m_panels.run(kIk, values);
    if (!ran) {
        m_status->setText(QString::fromStdString(ran.errorText()));
        return Status::failureFrom(ran);
    }
    QString text = tr("Keyed at %1 s").arg(m_panels.time(), 0, 'f', 3);
    if (const auto it = ran->find("error_mm"); it != ran->end() && std::holds_alternative<double>(it->second))
        text += tr(": %1 mm from the target").arg(std::get<double>(it->second), 0, 'f', 2);
    m_status->setText(text);
    return Ok{};
}

}  // namespace isolab::app
