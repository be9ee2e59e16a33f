// MainWindow: the window itself — views, docks, menus, shortcuts, status bar and errors, title, warning banner, patient details.
#include "MainWindow.h"

#include "isolab/plugin/Command.h"

#include "isolab/plugin/ui/PluginsDialog.h"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QDialog>
#include <QDialogButtonBox>
#include <QFileDialog>
#include <QGridLayout>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QStatusBar>
#include <QTimer>
#include <QUndoStack>
#include <QVBoxLayout>

#include "core/CommandLine.h"
#include "core/PatientInfo.h"
#include "core/Settings.h"
#include "core/SurfaceSource.h"
#include "docks/AnimationExport.h"
#include "docks/PacsDialog.h"
#include "docks/DicomInfoPanel.h"
#include "docks/GeometryReportPanel.h"
#include "docks/MeasurementPanel.h"
#include "docks/SurfacePanel.h"
#include "views/SliceView.h"
#include "views/SurfaceView.h"
#include "MainWindowDetail.h"
#include "docks/PluginPanels.h"
#include "docks/RenderDock.h"
#include "docks/VolumeRenderingDock.h"
#include "docks/SegmentEditor.h"
#include "docks/PoseEditor.h"
#include "docks/TimelineDock.h"
#include "docks/CsgEditor.h"
#include "docks/SplineEditor.h"
#include "docks/SubdivisionEditor.h"
#include "docks/SceneDock.h"
#include "UndoCommands.h"
#include "isolab/plugin/PluginHost.h"

namespace isolab::app {

using detail::printErr;

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
    setWindowTitle(QStringLiteral("Isolab"));
    setAcceptDrops(true);
    m_memoryBudget.bytes = rememberedMemoryBudget();
    m_undoStack = new QUndoStack(this);

    // Central area: warning banner above the views.
    auto* central = new QWidget(this);
    auto* column = new QVBoxLayout(central);
    column->setContentsMargins(0, 0, 0, 0);
    column->setSpacing(0);
    m_banner = new QLabel(central);
    m_banner->setWordWrap(true);
    m_banner->setTextFormat(Qt::PlainText);
    m_banner->setStyleSheet(QStringLiteral(
        "QLabel { background: #ffe680; color: #4a3300; border-bottom: 1px solid #c9a800; padding: 4px 8px; font-weight: bold; }"));
    m_banner->hide();
    column->addWidget(m_banner);

    m_grid = new QGridLayout();
    m_grid->setContentsMargins(2, 2, 2, 2);
    m_grid->setSpacing(2);
    m_sliceViews[0] = new SliceView(volume::SliceAxis::Axial, central);
    m_sliceViews[1] = new SliceView(volume::SliceAxis::Coronal, central);
    m_sliceViews[2] = new SliceView(volume::SliceAxis::Sagittal, central);
    m_surfaceView = new SurfaceView(central);
    column->addLayout(m_grid, 1);
    setCentralWidget(central);

    m_surfacePanel = new SurfacePanel(this);
    addDockWidget(Qt::RightDockWidgetArea, m_surfacePanel);
    m_measurementPanel = new MeasurementPanel(this);
    addDockWidget(Qt::RightDockWidgetArea, m_measurementPanel);
    m_reportPanel = new GeometryReportPanel(this);
    addDockWidget(Qt::RightDockWidgetArea, m_reportPanel);
    tabifyDockWidget(m_measurementPanel, m_reportPanel);
    m_infoPanel = new DicomInfoPanel(this);
    addDockWidget(Qt::RightDockWidgetArea, m_infoPanel);
    tabifyDockWidget(m_reportPanel, m_infoPanel);
    m_hidePatient = hidePatientDetails();
    m_infoPanel->setData(nullptr, m_hidePatient);
    connect(m_infoPanel, &DicomInfoPanel::hidePatientToggled, this, &MainWindow::setPatientDetailsHidden);
    m_reportPanel->raise();
    resizeDocks({m_surfacePanel}, {330}, Qt::Horizontal);

    // Status bar: text, probe, progress and cancel of the background jobs.
    m_statusText = new QLabel(tr("Ready"), this);
    m_probeText = new QLabel(this);
    m_progress = new QProgressBar(this);
    m_progress->setRange(0, 1000);
    m_progress->setMaximumWidth(260);
    m_progress->setTextVisible(true);
    m_progress->hide();
    m_cancelButton = new QPushButton(tr("Cancel"), this);
    m_cancelButton->hide();
    connect(m_cancelButton, &QPushButton::clicked, this, [this] {
        m_loadJob.cancel();
        cancelSurfaceJobs();
        m_statusText->setText(tr("Cancelled"));
    });
    statusBar()->addWidget(m_statusText, 1);
    statusBar()->addWidget(m_probeText);
    statusBar()->addPermanentWidget(m_progress);
    statusBar()->addPermanentWidget(m_cancelButton);
    // The plugins' panels (docked hidden, tabbed with the info panel) and their models in the 3-D view.
    m_pluginPanels = new PluginPanels(this, m_document, m_surfaceView, m_undoStack, m_statusText, m_infoPanel);
    // Scene files are the document's scene (SceneDocument.h): saved with patient details redacted
    // when they are hidden; opened at once, or once the volume they name is loaded.
    PluginPanels::DocumentHooks hooks;
    hooks.save = [this](plugin::Scene& file) { return redactScene(file); };
    hooks.open = [this](plugin::Scene file, const std::string& path) { return openSceneFile(std::move(file), path, std::nullopt); };
    m_pluginPanels->setDocumentHooks(std::move(hooks));
    // The render dock (hidden until Render > Ray trace view): the 3-D view's scene through a
    // plugin's scene renderer, docked left so that it sits beside the 3-D view.
    m_renderDock = new RenderDock(m_document, m_surfaceView, plugin::sharedPluginHost().registry(), this);
    addDockWidget(Qt::LeftDockWidgetArea, m_renderDock);
    m_renderDock->hide();
    // Renders show the scene at the Timeline dock's time, as the 3-D view does.
    connect(m_pluginPanels->timeline(), &TimelineDock::timeChanged, m_renderDock, &RenderDock::setTime);
    m_animationExport = new AnimationExport(*m_pluginPanels, *m_surfaceView, this);
    // Direct volume rendering (View > Volume rendering; hidden at first): its settings drive the 3-D view.
    m_volumeRenderingDock = new VolumeRenderingDock(m_undoStack, this);
    addDockWidget(Qt::RightDockWidgetArea, m_volumeRenderingDock);
    m_volumeRenderingDock->hide();
    connect(m_volumeRenderingDock, &VolumeRenderingDock::settingsChanged, this, [this](const VolumeRenderingSettings& s) {
        m_surfaceView->setVolumeRendering(s);
        m_volumeRenderingDock->showStatus(m_surfaceView->volumeRenderingStatus());
    });
    connect(m_volumeRenderingDock, &VolumeRenderingDock::settingsPreviewed, m_surfaceView, &SurfaceView::setVolumeRendering);
    connect(m_volumeRenderingDock, &VolumeRenderingDock::cropHandlesToggled, m_surfaceView, &SurfaceView::setCropHandles);
    connect(m_surfaceView, &SurfaceView::cropBoxDragged, m_volumeRenderingDock, &VolumeRenderingDock::cropBoxDragged);

    // Segmentation (View > Segmentation; hidden at first): the volume's label map and its tools.
    m_segmentEditor = new SegmentEditor(m_document, *m_pluginPanels, m_sliceViews, this);
    addDockWidget(Qt::RightDockWidgetArea, m_segmentEditor);
    m_segmentEditor->hide();
    connect(m_segmentEditor, &SegmentEditor::toolRequested, this, [this](SliceTool tool) { setTool(tool); });

    buildMenus();
    setLayoutMode(ViewLayout::Grid2x2, 0);

    for (int i = 0; i < 3; ++i) {
        SliceView* view = m_sliceViews[static_cast<std::size_t>(i)];
        connect(view, &SliceView::crosshairRequested, this, [this](const geom::Vec3d& p) { m_document.setCrosshairMm(p); });
        connect(view, &SliceView::probed, m_probeText, &QLabel::setText);
        connect(view, &SliceView::sliceChanged, this, [this, i](int index) { onSliceChanged(i, index); });
        connect(view, &SliceView::windowLevelDragged, this, [this, view](const WindowLevel& wl) {
            for (auto* other : m_sliceViews)
                if (other != view) other->setWindowLevel(wl.window, wl.level);
        });
        connect(view, &SliceView::windowLevelDragFinished, this, [this](const WindowLevel& start, const WindowLevel& end) {
            m_undoStack->push(new WindowLevelCommand(m_document, start, end, tr("Window/level drag")));
        });
        connect(view, &SliceView::maximiseRequested, this, [this, i] {
            if (m_maximised) {
                m_maximised = false;
                setLayoutMode(m_layoutBeforeMaximise, i);
            } else {
                m_layoutBeforeMaximise = m_layout;
                setLayoutMode(ViewLayout::Single, i);
                m_maximised = true;
            }
        });
        connect(view, &SliceView::measurementCompleted, this, [this](const Measurement& m) {
            m_undoStack->push(new AddMeasurementCommand(m_document, m));
        });
        connect(view, &SliceView::activated, this, [this, i] { m_currentView = i; });
    }

    connect(&m_document, &Document::surfacesChanged, this, &MainWindow::onSurfacesChanged);
    connect(&m_document, &Document::windowLevelChanged, this, &MainWindow::onWindowLevelChanged);
    connect(&m_document, &Document::crosshairChanged, this, &MainWindow::onCrosshairChanged);
    connect(&m_document, &Document::overlayChanged, this, &MainWindow::onOverlayChanged);
    connect(&m_document, &Document::measurementsChanged, this, [this] {
        if (m_showingVolume) return;
        for (auto* view : m_sliceViews) view->setMeasurements(m_document.measurements());
        m_measurementPanel->setMeasurements(m_document.measurements());
    });

    connect(m_surfacePanel, &SurfacePanel::levelRequested, this, &MainWindow::requestSurfaceLevel);
    connect(m_surfacePanel, &SurfacePanel::addRequested, this, &MainWindow::addSurface);
    connect(m_surfacePanel, &SurfacePanel::postProcessRequested, this, &MainWindow::requestSurfacePostProcessing);
    connect(m_surfacePanel, &SurfacePanel::removeRequested, this, [this](int id) {
        if (auto it = m_surfaceJobs.find(id); it != m_surfaceJobs.end()) it->second->cancel();
        if (m_document.findSurface(id)) m_undoStack->push(new RemoveSurfaceCommand(m_document, id));
    });
    connect(m_surfacePanel, &SurfacePanel::appearanceRequested, this,
            [this](int id, std::array<double, 3> colour, double opacity, bool visible) {
                const auto* layer = m_document.findSurface(id);
                if (!layer) return;
                SurfaceLayer after = *layer;
                after.colour = colour;
                after.opacity = opacity;
                after.visible = visible;
                if (after.colour == layer->colour && after.opacity == layer->opacity && after.visible == layer->visible) return;
                m_undoStack->push(new ChangeSurfaceCommand(m_document, *layer, after, ChangeSurfaceCommand::What::Appearance));
            });
    connect(m_surfacePanel, &SurfacePanel::exportRequested, this, &MainWindow::exportDialog);
    connect(m_measurementPanel, &MeasurementPanel::deleteRequested, this, [this](int id) {
        m_undoStack->push(new RemoveMeasurementCommand(m_document, id));
    });
    connect(m_measurementPanel, &MeasurementPanel::toolRequested, this, [this](int tool) {
        setTool(tool == 1 ? SliceTool::Distance : (tool == 2 ? SliceTool::Angle : SliceTool::Navigate));
    });

    connect(&m_loadJob, &BackgroundJob::started, this, [this](const QString& name) {
        m_statusText->setText(name + QStringLiteral("…"));
        m_progress->setValue(0);
        updateProgress();
    });
    connect(&m_loadJob, &BackgroundJob::progressChanged, this, [this](int permille, const QString& stage) {
        m_progress->setValue(permille);
        m_progress->setFormat(stage + QStringLiteral(" %p%"));
    });
    connect(&m_loadJob, &BackgroundJob::finished, this, &MainWindow::updateProgress);
    connect(&m_loadJob, &BackgroundJob::failed, this, [this](const QString& message) {
        reportError(tr("Cannot open"), message);
        if (m_screenshotPending) QCoreApplication::exit(ExitInvalidInput);
    });
}

MainWindow::~MainWindow() {
    // What observes the document's scene goes before the document (a member, destroyed before the
    // window's child widgets would be): the docks that work through the plugin panels, then the panels.
    m_loadJob.cancel();
    cancelSurfaceJobs();
    delete m_renderDock;
    if (m_pluginPanels) {
        delete m_pluginPanels->csgEditor();
        delete m_pluginPanels->splineEditor();
        delete m_pluginPanels->subdivisionEditor();
        delete m_pluginPanels->sceneDock();
        delete m_pluginPanels;
    }
}

void MainWindow::buildMenus() {
    auto* fileMenu = menuBar()->addMenu(tr("&File"));
    fileMenu->addAction(tr("&Open…"), this, &MainWindow::openFileDialog)->setShortcut(QKeySequence::Open);
    fileMenu->addAction(tr("Open &DICOM folder…"), this, &MainWindow::openDicomDialog)->setShortcut(tr("Ctrl+D"));
    fileMenu->addAction(tr("Open from &PACS…"), this, [this] {
        PacsDialog dialog(this);
        QString retrieved;
        connect(&dialog, &PacsDialog::seriesRetrieved, this, [&retrieved](const QString& folder) { retrieved = folder; });
        if (dialog.exec() == QDialog::Accepted && !retrieved.isEmpty()) openPath(retrieved);
    });
    fileMenu->addAction(tr("Open &RT Dose over the CT…"), this, [this] {
        const QString folder = QFileDialog::getExistingDirectory(this, tr("Open the DICOM folder holding the RT dose"));
        if (!folder.isEmpty()) openDoseOverlay(folder.toStdString());
    });
    m_recentMenu = fileMenu->addMenu(tr("Open &Recent"));
    updateRecentMenu();
    fileMenu->addSeparator();
    fileMenu->addAction(tr("Open Se&ssion…"), this, &MainWindow::openSessionDialog)->setShortcut(tr("Ctrl+Shift+O"));
    fileMenu->addAction(tr("&Save Session…"), this, &MainWindow::saveSessionDialog)->setShortcut(QKeySequence::Save);
    fileMenu->addAction(m_pluginPanels->openSceneAction());  // the document's scene (SceneFile JSON)
    fileMenu->addAction(m_pluginPanels->saveSceneAction());
    fileMenu->addSeparator();
    fileMenu->addAction(tr("&Export Surface Mesh…"), this, [this] {
        if (m_surfacePanel->selectedId()) exportDialog(m_surfacePanel->selectedId());
    })->setShortcut(tr("Ctrl+E"));
    fileMenu->addAction(tr("Save View Screens&hot…"), this, &MainWindow::viewScreenshotDialog)->setShortcut(tr("Ctrl+Shift+S"));
    fileMenu->addAction(m_animationExport->action());
    fileMenu->addSeparator();
    fileMenu->addAction(tr("&Quit"), qApp, &QApplication::quit)->setShortcut(QKeySequence::Quit);

    auto* editMenu = menuBar()->addMenu(tr("&Edit"));
    auto* undo = m_undoStack->createUndoAction(this, tr("&Undo"));
    undo->setShortcut(QKeySequence::Undo);
    auto* redo = m_undoStack->createRedoAction(this, tr("&Redo"));
    redo->setShortcuts({QKeySequence::Redo, QKeySequence(tr("Ctrl+Y"))});
    editMenu->addAction(undo);
    editMenu->addAction(redo);
    editMenu->addSeparator();
    editMenu->addAction(tr("Memory &Budget…"), this, &MainWindow::memoryBudgetDialog);

    auto* viewMenu = menuBar()->addMenu(tr("&View"));
    m_layoutGroup = new QActionGroup(this);
    const std::array<std::pair<ViewLayout, QString>, 3> layouts{{{ViewLayout::Grid2x2, tr("Layout &2×2")},
                                                                  {ViewLayout::Single, tr("Layout &1×1 (current view)")},
                                                                  {ViewLayout::OneByThree, tr("Layout 1×&3 (current view large)")}}};
    int key = 1;
    for (const auto& [layout, text] : layouts) {
        auto* action = viewMenu->addAction(text, this, [this, layout = layout] {
            m_maximised = false;
            setLayoutMode(layout, layout == ViewLayout::Grid2x2 ? m_focusView : m_currentView);
        });
        action->setCheckable(true);
        action->setData(static_cast<int>(layout));
        action->setShortcut(QKeySequence(QStringLiteral("Ctrl+%1").arg(key++)));
        m_layoutGroup->addAction(action);
    }
    viewMenu->addSeparator();
    auto* wlMenu = viewMenu->addMenu(tr("&Window/Level"));
    key = 2;  // F1 is help
    for (const auto& preset : ctWindowLevelPresets()) {
        const QString name = QString::fromUtf8(preset.name);
        wlMenu->addAction(tr("%1 (%2/%3)").arg(name).arg(preset.value.window).arg(preset.value.level), this,
                          [this, preset, name] { applyWindowLevelPreset(preset.value, name); })
            ->setShortcut(QKeySequence(QStringLiteral("F%1").arg(key++)));
    }
    wlMenu->addAction(tr("MR / percentile 1–99"), this, [this] {
        if (m_document.hasVolume()) applyWindowLevelPreset(percentileWindowLevel(m_document.data().defaults.stats), tr("percentile"));
    })->setShortcut(QKeySequence(QStringLiteral("F6")));
    wlMenu->addAction(tr("Data default"), this, [this] {
        if (m_document.hasVolume())
            applyWindowLevelPreset({m_document.data().defaults.window, m_document.data().defaults.level}, tr("default"));
    })->setShortcut(QKeySequence(QStringLiteral("F7")));
    viewMenu->addSeparator();
    m_toolGroup = new QActionGroup(this);
    const std::array<std::tuple<SliceTool, QString, QString>, 6> tools{{{SliceTool::Navigate, tr("&Navigate"), QStringLiteral("N")},
                                                                         {SliceTool::Distance, tr("Measure &distance"), QStringLiteral("M")},
                                                                         {SliceTool::Angle, tr("Measure an&gle"), QStringLiteral("G")},
                                                                         {SliceTool::Paint, tr("Paint segment (&brush)"), QStringLiteral("B")},
                                                                         {SliceTool::Erase, tr("&Erase segment"), QStringLiteral("Shift+B")},
                                                                         {SliceTool::Seed, tr("Grow segment from a c&lick"), QStringLiteral("Shift+G")}}};
    for (const auto& [tool, text, shortcut] : tools) {
        auto* action = viewMenu->addAction(text, this, [this, tool = tool] { setTool(tool); });
        action->setCheckable(true);
        action->setData(static_cast<int>(tool));
        action->setShortcut(QKeySequence(shortcut));
        m_toolGroup->addAction(action);
        if (tool == SliceTool::Navigate) action->setChecked(true);
    }
    viewMenu->addSeparator();
    m_obliqueAction = viewMenu->addAction(tr("&Oblique view (replaces sagittal)"), this, [this](bool on) { setObliqueView(on); });
    m_obliqueAction->setCheckable(true);
    m_obliqueAction->setShortcut(QKeySequence(QStringLiteral("O")));
    viewMenu->addAction(tr("Reset oblique &angles"), this, [this] { sliceView(2)->setObliqueAngles(0, 0); })
        ->setShortcut(QKeySequence(QStringLiteral("Shift+O")));
    // Shown or hidden is the overlay node's "visible" property: one undo step, saved with the session.
    m_doseOverlayAction = viewMenu->addAction(tr("&Dose overlay (RT dose colour wash)"), this, [this](bool on) {
        const plugin::NodeId node = m_document.overlayNode();
        if (node == plugin::kNoNode) return;
        if (auto ok = m_pluginPanels->push(std::make_unique<plugin::SetPropertyCommand>(node, "visible", plugin::Value(on))); !ok)
            m_statusText->setText(QString::fromStdString(ok.errorText()));
    });
    m_doseOverlayAction->setCheckable(true);
    m_doseOverlayAction->setChecked(true);
    m_doseOverlayAction->setEnabled(false);
    m_doseOverlayAction->setShortcut(QKeySequence(QStringLiteral("D")));
    viewMenu->addSeparator();
    m_nextVolumeAction = viewMenu->addAction(tr("&Next volume / phase (4-D)"), this, [this] { showVolumeIndex(volumeIndex() + 1); });
    m_nextVolumeAction->setShortcut(QKeySequence(QStringLiteral("]")));
    m_previousVolumeAction = viewMenu->addAction(tr("&Previous volume / phase (4-D)"), this, [this] { showVolumeIndex(volumeIndex() - 1); });
    m_previousVolumeAction->setShortcut(QKeySequence(QStringLiteral("[")));
    m_playVolumesAction = viewMenu->addAction(tr("P&lay volumes / phases as a movie"), this, [this](bool on) { setPlayingVolumes(on); });
    m_playVolumesAction->setCheckable(true);
    m_playVolumesAction->setShortcut(QKeySequence(QStringLiteral("M")));
    for (auto* action : {m_nextVolumeAction, m_previousVolumeAction, m_playVolumesAction}) action->setEnabled(false);
    m_volumeTimer = new QTimer(this);
    connect(m_volumeTimer, &QTimer::timeout, this, [this] {
        if (loading() || surfaceJobsRunning()) return;
        if (volumeCount() > 1) {
            showVolumeIndex((volumeIndex() + 1) % volumeCount());
        } else if (isCine()) {
            // A 2-D cine (frames without a position): the axial view steps through its frames.
            auto* frames = sliceView(0);
            frames->setSliceIndex((frames->sliceIndex() + 1) % std::max(frames->sliceCount(), 1));
        }
    });
    viewMenu->addSeparator();
    viewMenu->addAction(tr("Reset &3-D camera"), this, [this] { m_surfaceView->resetCamera(); m_surfaceView->render(); })
        ->setShortcut(QKeySequence(QStringLiteral("R")));
    viewMenu->addAction(tr("Reset slice &zoom and pan"), this, [this] {
        for (auto* view : m_sliceViews) view->resetView();
    })->setShortcut(QKeySequence(QStringLiteral("Z")));
    viewMenu->addSeparator();
    viewMenu->addAction(m_surfacePanel->toggleViewAction());
    viewMenu->addAction(m_measurementPanel->toggleViewAction());
    viewMenu->addAction(m_reportPanel->toggleViewAction());
    viewMenu->addAction(m_infoPanel->toggleViewAction());
    viewMenu->addMenu(m_pluginPanels->menu());
    viewMenu->addAction(m_pluginPanels->sceneDock()->toggleViewAction());
    viewMenu->addAction(m_pluginPanels->csgEditor()->toggleViewAction());
    viewMenu->addAction(m_pluginPanels->splineEditor()->toggleViewAction());
    viewMenu->addAction(m_pluginPanels->subdivisionEditor()->toggleViewAction());
    viewMenu->addAction(m_renderDock->toggleViewAction());
    viewMenu->addAction(m_volumeRenderingDock->toggleViewAction());
    viewMenu->addAction(m_segmentEditor->toggleViewAction());
    viewMenu->addAction(m_pluginPanels->timeline()->toggleViewAction());
    viewMenu->addAction(m_pluginPanels->poseEditor()->toggleViewAction());
    m_hidePatientAction = viewMenu->addAction(tr("&Hide patient details"), this, [this](bool on) { setPatientDetailsHidden(on); });
    m_hidePatientAction->setCheckable(true);
    m_hidePatientAction->setChecked(m_hidePatient);
    m_hidePatientAction->setShortcut(QKeySequence(QStringLiteral("Ctrl+Shift+H")));

    auto* renderMenu = menuBar()->addMenu(tr("&Render"));
    renderMenu->addAction(m_renderDock->renderAction());
    renderMenu->addAction(tr("&Compare with the 3-D view"), this, &MainWindow::compareRender)
        ->setShortcut(QKeySequence(QStringLiteral("Ctrl+Shift+R")));
    renderMenu->addAction(m_renderDock->cancelAction());
    renderMenu->addSeparator();
    renderMenu->addAction(tr("Add Ca&mera from View"), this, [this] {
        if (auto ok = addCameraFromView(); !ok) reportError(tr("No camera added"), QString::fromStdString(ok.errorText()));
    });
    renderMenu->addAction(tr("&Look Through Scene Camera"), this, [this] {
        if (auto ok = lookThroughSceneCamera(); !ok) reportError(tr("No scene camera"), QString::fromStdString(ok.errorText()));
    });
    renderMenu->addSeparator();
    renderMenu->addAction(m_renderDock->exportAction());

    auto* helpMenu = menuBar()->addMenu(tr("&Help"));
    helpMenu->addAction(tr("&Keyboard and mouse shortcuts"), this, &MainWindow::showShortcuts)->setShortcut(QKeySequence::HelpContents);
    helpMenu->addAction(tr("&Plugins..."), this, [this] { isolab::plugin::showPluginsDialog(this); });
}

QString MainWindow::shortcutsText() const {
    QStringList lines;
    lines << tr("Menu shortcuts:");
    for (auto* menu : menuBar()->findChildren<QMenu*>()) {
        for (auto* action : menu->actions()) {
            if (action->shortcut().isEmpty() || action->menu()) continue;
            lines << QStringLiteral("  %1\t%2").arg(action->shortcut().toString(QKeySequence::NativeText), -16).arg(action->text().remove('&'));
        }
    }
    lines << QString() << tr("Slice views:")
          << tr("  Wheel, PageUp/PageDown, arrows\tnext / previous slice")
          << tr("  Left click, Shift+move\tset the crosshair in every view")
          << tr("  Left drag\twindow (right/left) and level (down/up)")
          << tr("  Ctrl+wheel, right drag\tzoom")
          << tr("  Middle drag\tpan")
          << tr("  Double click\tmaximise the view / back")
          << tr("  Alt+left drag (oblique view)\tturn the plane about the vertical / horizontal axis")
          << tr("  Alt+arrows (oblique view)\tturn the plane by 5°")
          << tr("  Esc\tdrop the points of an unfinished measurement")
          << tr("3-D view:") << tr("  Left drag rotate, middle drag pan, wheel or right drag zoom");
    lines.removeDuplicates();
    return lines.join('\n');
}

void MainWindow::showShortcuts() {
    QDialog dialog(this);
    dialog.setWindowTitle(tr("Keyboard and mouse shortcuts"));
    auto* layout = new QVBoxLayout(&dialog);
    auto* text = new QPlainTextEdit(shortcutsText(), &dialog);
    text->setReadOnly(true);
    text->setMinimumSize(560, 420);
    layout->addWidget(text);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, &dialog);
    connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
    layout->addWidget(buttons);
    dialog.exec();
}

void MainWindow::updateRecentMenu() {
    m_recentMenu->clear();
    const QStringList files = recentFiles();
    for (const QString& file : files) m_recentMenu->addAction(file, this, [this, file] { openPath(file); });
    m_recentMenu->setEnabled(!files.isEmpty());
}

bool MainWindow::loading() const { return m_loadJob.isRunning(); }

void MainWindow::updateProgress() {
    const bool busy = m_loadJob.isRunning() || surfaceJobsRunning();
    m_progress->setVisible(busy);
    m_cancelButton->setVisible(busy);
    if (!busy && m_statusText->text().endsWith(QStringLiteral("…"))) m_statusText->setText(tr("Ready"));
}

void MainWindow::reportError(const QString& title, const QString& text) {
    if (m_screenshotPending) {
        printErr(text);
    } else {
        m_statusText->setText(text);
        if (m_errorReporter) m_errorReporter(title, text);
        else QMessageBox::warning(this, title, text);
    }
}

void MainWindow::updateTitle() {
    if (!m_document.hasVolume()) {
        setWindowTitle(QStringLiteral("Isolab"));
        return;
    }
    const auto& loaded = m_document.data();
    QString name = m_document.displayName();
    // A folder or file may be named after the patient.
    if (m_hidePatient) name = QString::fromStdString(redactPatient(name.toStdString(), loaded));
    QString title = QStringLiteral("Isolab — %1").arg(name);
    if (const auto patient = patientLine(loaded, m_hidePatient); !patient.empty()) title += QStringLiteral(" — ") + QString::fromStdString(patient);
    setWindowTitle(title);
}

void MainWindow::updatePatientDisplay() {
    updateTitle();
    const LoadedData* loaded = m_document.hasVolume() ? &m_document.data() : nullptr;
    m_infoPanel->setData(loaded, m_hidePatient);
    m_reportPanel->setData(loaded, m_hidePatient);
    QString overlay;
    if (loaded) {
        QStringList lines;
        if (const auto patient = patientLine(*loaded, m_hidePatient); !patient.empty()) lines << QString::fromStdString(patient);
        if (const auto series = seriesLine(*loaded, m_hidePatient); !series.empty()) lines << QString::fromStdString(series);
        overlay = lines.join('\n');
    }
    for (auto* view : m_sliceViews) view->setInfoText(overlay);
}

void MainWindow::setPatientDetailsHidden(bool hide) {
    if (m_hidePatientAction && m_hidePatientAction->isChecked() != hide) m_hidePatientAction->setChecked(hide);
    setHidePatientDetails(hide);
    if (hide == m_hidePatient) return;
    m_hidePatient = hide;
    updatePatientDisplay();
}

void MainWindow::updateBanner() {
    QStringList warnings = m_document.hasVolume() ? geometryWarnings(m_document.data()) : QStringList();
    // A preview of a volume over the memory budget is said first, on its own.
    const QString preview = m_document.hasVolume() ? QString::fromStdString(previewNote(m_document.data())) : QString();
    if (!preview.isEmpty()) warnings.removeAll(preview);
    QStringList lines;
    if (!preview.isEmpty()) lines << preview;
    if (!warnings.isEmpty())
        lines << QStringLiteral("⚠ Geometry warning%1: %2").arg(warnings.size() == 1 ? QString() : QStringLiteral("s"), warnings.join(QStringLiteral("; ")));
    if (lines.isEmpty()) {
        m_banner->hide();
        return;
    }
    m_banner->setText(lines.join(QStringLiteral("\n")));
    m_banner->show();
}

}  // namespace isolab::app
