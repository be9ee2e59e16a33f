// MainWindow: the view layout (2×2, 1×1, 1×3, render comparison) and what the views share (tool, window/level, crosshair, oblique).
#include "MainWindow.h"

#include <QAction>
#include <QActionGroup>
#include <QGridLayout>
#include <QLabel>
#include <QTimer>
#include <QUndoStack>

#include <algorithm>
#include <cmath>

#include "core/Settings.h"
#include "views/SliceView.h"
#include "views/SurfaceView.h"
#include "docks/PluginPanels.h"
#include "docks/RenderDock.h"
#include "UndoCommands.h"
#include "isolab/plugin/Command.h"
#include "isolab/plugin/SceneQuery.h"

namespace isolab::app {

QWidget* MainWindow::viewWidget(int i) const {
    return i < 3 ? static_cast<QWidget*>(m_sliceViews[static_cast<std::size_t>(i)]) : static_cast<QWidget*>(m_surfaceView);
}

void MainWindow::setLayoutMode(ViewLayout layout, int focus) {
    m_layout = layout;
    m_focusView = std::clamp(focus, 0, 3);
    for (int i = 0; i < 4; ++i) m_grid->removeWidget(viewWidget(i));
    for (int r = 0; r < 3; ++r) m_grid->setRowStretch(r, 0);
    for (int c = 0; c < 2; ++c) m_grid->setColumnStretch(c, 0);
    switch (layout) {
    case ViewLayout::Grid2x2:
        for (int i = 0; i < 4; ++i) m_grid->addWidget(viewWidget(i), i / 2, i % 2);
        m_grid->setRowStretch(0, 1);
        m_grid->setRowStretch(1, 1);
        m_grid->setColumnStretch(0, 1);
        m_grid->setColumnStretch(1, 1);
        break;
    case ViewLayout::Single: m_grid->addWidget(viewWidget(m_focusView), 0, 0); m_grid->setRowStretch(0, 1); m_grid->setColumnStretch(0, 1); break;
    case ViewLayout::OneByThree: {
        m_grid->addWidget(viewWidget(m_focusView), 0, 0, 3, 1);
        int row = 0;
        for (int i = 0; i < 4; ++i)
            if (i != m_focusView) m_grid->addWidget(viewWidget(i), row++, 1);
        for (int r = 0; r < 3; ++r) m_grid->setRowStretch(r, 1);
        m_grid->setColumnStretch(0, 3);
        m_grid->setColumnStretch(1, 1);
        break;
    }
    }
    for (int i = 0; i < 4; ++i) viewWidget(i)->setVisible(layout != ViewLayout::Single || i == m_focusView);
    for (auto* action : m_layoutGroup->actions()) action->setChecked(action->data().toInt() == static_cast<int>(layout));
}

void MainWindow::compareRender() {
    m_maximised = false;
    setLayoutMode(ViewLayout::Single, 3);
    m_renderDock->setFloating(false);
    if (dockWidgetArea(m_renderDock) != Qt::LeftDockWidgetArea) addDockWidget(Qt::LeftDockWidgetArea, m_renderDock);
    m_renderDock->show();
    m_renderDock->raise();
    m_renderDock->setMatchViewSize(true);
    // Once the layout has settled: the dock as wide as the 3-D view, then the render at the view's size.
    QTimer::singleShot(0, this, [this] {
        resizeDocks({m_renderDock}, {(m_surfaceView->width() + m_renderDock->width()) / 2}, Qt::Horizontal);
        QTimer::singleShot(0, this, [this] { m_renderDock->startRender(); });
    });
}

void MainWindow::setTool(SliceTool tool) {
    for (auto* view : m_sliceViews) view->setTool(tool);
    for (auto* action : m_toolGroup->actions()) action->setChecked(action->data().toInt() == static_cast<int>(tool));
}

void MainWindow::applyWindowLevelPreset(const WindowLevel& wl, const QString& name) {
    if (!m_document.hasVolume() || wl == m_document.windowLevel()) return;
    m_undoStack->push(new WindowLevelCommand(m_document, m_document.windowLevel(), wl, tr("Window/level %1").arg(name)));
}

void MainWindow::onWindowLevelChanged() {
    const auto wl = m_document.windowLevel();
    for (auto* view : m_sliceViews) view->setWindowLevel(wl.window, wl.level);
    if (m_document.hasVolume()) rememberWindowLevel(datasetKey(m_document.data()), wl);
}

void MainWindow::onCrosshairChanged() {
    if (m_showingVolume) return;
    const auto p = m_document.crosshairMm();
    // Slices that follow the crosshair must not snap it back to their own slice positions.
    m_followingCrosshair = true;
    for (auto* view : m_sliceViews) view->setCrosshair(p);
    m_followingCrosshair = false;
}

void MainWindow::setObliqueView(bool on) {
    if (m_obliqueAction->isChecked() != on) m_obliqueAction->setChecked(on);
    sliceView(2)->setOblique(on);
}

bool MainWindow::obliqueView() const { return sliceView(2)->isOblique(); }

void MainWindow::onSliceChanged(int view, int /*index*/) {
    // Stepping through slices moves the crosshair along that view's axis, so the other views'
    // lines show where the slice is.
    if (!m_document.hasVolume() || m_showingVolume || m_followingCrosshair || sliceView(view)->isOblique()) return;
    const auto* slice = m_sliceViews[static_cast<std::size_t>(view)]->slice();
    if (!slice) return;
    const Vec3d normal = volume::sliceAxisNormal(m_sliceViews[static_cast<std::size_t>(view)]->axis());
    Vec3d p = m_document.crosshairMm();
    const double along = geom::dot(slice->originMm, normal) - geom::dot(p, normal);
    if (std::abs(along) < 1e-9) return;
    p += normal * along;
    m_document.setCrosshairMm(p);
}

Status MainWindow::addCameraFromView() {
    const CameraState c = m_surfaceView->camera();
    if (!c.valid) return Status::failure("the 3-D view has no camera yet");
    const plugin::Scene& scene = m_document.scene();
    const std::string name = "View camera " + std::to_string(scene.findByType("camera").size() + 1);
    plugin::NodeTree camera = plugin::singleNode("camera", name,
                                                 {{"position", plugin::Vec3{c.position.x, c.position.y, c.position.z}},
                                                  {"target", plugin::Vec3{c.focalPoint.x, c.focalPoint.y, c.focalPoint.z}},
                                                  {"up", plugin::Vec3{c.viewUp.x, c.viewUp.y, c.viewUp.z}},
                                                  {"fov", c.viewAngleDegrees}});
    if (auto ok = m_pluginPanels->push(std::make_unique<plugin::AddNodeCommand>(std::move(camera))); !ok) return ok;
    m_statusText->setText(tr("%1 added to the scene (Render ▸ Look Through Scene Camera goes back to it)").arg(QString::fromStdString(name)));
    return Ok{};
}

Status MainWindow::lookThroughSceneCamera() {
    const plugin::Scene& scene = m_document.scene();
    const plugin::NodeId id = plugin::firstVisibleCamera(scene);
    if (id == plugin::kNoNode) return Status::failure("the scene has no visible camera node (Render ▸ Add Camera from View makes one)");
    auto world = plugin::worldTransform(scene, id);
    if (!world) return Status::failureFrom(world);
    auto view = plugin::cameraFromNode(scene.node(id), *world);
    if (!view) return Status::failureFrom(view);
    CameraState c = m_surfaceView->camera();
    c.position = {view->position[0], view->position[1], view->position[2]};
    c.focalPoint = {view->target[0], view->target[1], view->target[2]};
    c.viewUp = {view->up[0], view->up[1], view->up[2]};
    c.viewAngleDegrees = view->verticalFovDegrees;
    c.valid = true;
    m_surfaceView->setCamera(c);
    m_statusText->setText(tr("The 3-D view looks through %1").arg(QString::fromStdString(plugin::describeNode(scene.node(id)))));
    return Ok{};
}

}  // namespace isolab::app
