#include "MainWindow.h"

#include "isolab/plugin/ui/PluginsDialog.h"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QGridLayout>
#include <QHeaderView>
#include <QTreeWidget>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QPainter>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QSaveFile>
#include <QStatusBar>
#include <QTimer>
#include <QUndoStack>
#include <QUrl>
#include <QVBoxLayout>
#include <QWindow>

#include <cstdio>

#include "../core/CommandLine.h"
#include "../core/PatientInfo.h"
#include "../core/Settings.h"
#include "../panels/DicomInfoPanel.h"
#include "../panels/GeometryReportPanel.h"
#include "../panels/MeasurementPanel.h"
#include "../panels/SurfacePanel.h"
#include "../views/SliceView.h"
#include "../views/SurfaceView.h"
#include "PluginPanels.h"
#include "RenderDock.h"
#include "CsgEditor.h"
#include "SceneDock.h"
#include "UndoCommands.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/plugin/PluginHost.h"

namespace isolab::app {

namespace {

/// Fraction of pixels that are not (nearly) black.
double litFraction(const QImage& image) {
    if (image.isNull() || image.width() == 0 || image.height() == 0) return 0;
    const QImage rgb = image.convertToFormat(QImage::Format_RGB32);
    qint64 lit = 0;
    for (int y = 0; y < rgb.height(); ++y) {
        const auto* line = reinterpret_cast<const QRgb*>(rgb.constScanLine(y));
        for (int x = 0; x < rgb.width(); ++x)
            if (qRed(line[x]) > 8 || qGreen(line[x]) > 8 || qBlue(line[x]) > 8) ++lit;
    }
    return double(lit) / (double(rgb.width()) * rgb.height());
}

void printErr(const QString& text) { std::fprintf(stderr, "isolab: %s\n", text.toLocal8Bit().constData()); }

Status savePng(const QImage& image, const QString& path) {
    QSaveFile file(path);
    if (!file.open(QIODevice::WriteOnly) || !image.save(&file, "PNG") || !file.commit())
        return Status::failure("cannot write the image: " + file.errorString().toStdString(), path.toStdString());
    return Ok{};
}

/// Contour colours: the surface's colour, saturated so that it shows on grey.
std::array<double, 3> contourColour(const std::array<double, 3>& c) {
    const double lo = std::min({c[0], c[1], c[2]}), hi = std::max({c[0], c[1], c[2]});
    if (hi - lo < 0.25) return {1.0, 0.8, 0.1};
    return {std::min(1.0, c[0] * 1.2), std::min(1.0, c[1] * 1.2), std::min(1.0, c[2] * 1.2)};
}

/// The contours follow the surfaces' face rule: MC33 (kSurfaceMethod) uses the asymptotic decider,
/// the reference marching cubes joins the inside corners.
constexpr volume::SaddleRule kContourSaddleRule =
    kSurfaceMethod == volume::IsoMethod::MC33 ? volume::SaddleRule::AsymptoticDecider : volume::SaddleRule::JoinInside;

/// The series picker: what each series or object in the folder is (description, modality, kind,
/// slices, dims) and, for those that cannot open, why; the UID chosen, or nullopt when cancelled.
std::optional<std::string> seriesDialog(QWidget* parent, const QString& folder, const std::vector<volume::DicomSeriesInfo>& series) {
    QDialog dialog(parent);
    dialog.setWindowTitle(QObject::tr("Choose a series"));
    auto* layout = new QVBoxLayout(&dialog);
    const auto openable = std::count_if(series.begin(), series.end(), [](const auto& s) { return s.openable; });
    layout->addWidget(new QLabel(QObject::tr("%1 holds %2 series or objects, %3 of which can be opened. Which one should be opened?")
                                     .arg(folder)
                                     .arg(series.size())
                                     .arg(openable),
                                 &dialog));
    auto* list = new QTreeWidget(&dialog);
    list->setRootIsDecorated(false);
    list->setHeaderLabels({QObject::tr("Description"), QObject::tr("Modality"), QObject::tr("What"), QObject::tr("Slices"), QObject::tr("Dims"),
                           QObject::tr("Status"), QObject::tr("UID")});
    QTreeWidgetItem* first = nullptr;
    for (const auto& s : series) {
        const QString status = s.openable ? (s.placed ? QObject::tr("opens") : QObject::tr("opens as 2-D image"))
                                          : QObject::tr("cannot open: %1").arg(QString::fromStdString(s.reason));
        const QString dims = s.rows > 0 ? QStringLiteral("%1 × %2 × %3").arg(s.columns).arg(s.rows).arg(s.slices) : QString();
        auto* item = new QTreeWidgetItem(list, {QString::fromStdString(s.description), QString::fromStdString(s.modality),
                                                QStringLiteral("%1 (%2 %3)").arg(QString::fromStdString(s.kind)).arg(s.files).arg(s.files == 1 ? QObject::tr("file") : QObject::tr("files")),
                                                s.slices > 0 ? QString::number(s.slices) : QString(), dims, status,
                                                QString::fromStdString(s.uid)});
        item->setData(0, Qt::UserRole, QString::fromStdString(s.uid));
        item->setToolTip(5, status);
        if (!s.openable) item->setFlags(item->flags() & ~(Qt::ItemIsSelectable | Qt::ItemIsEnabled));
        else if (!first) first = item;
    }
    for (int c = 0; c < 6; ++c) list->resizeColumnToContents(c);
    list->setCurrentItem(first);
    list->setMinimumWidth(640);
    layout->addWidget(list);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Open | QDialogButtonBox::Cancel, &dialog);
    QObject::connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
    QObject::connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
    QObject::connect(list, &QTreeWidget::itemDoubleClicked, &dialog, &QDialog::accept);
    layout->addWidget(buttons);
    if (dialog.exec() != QDialog::Accepted || !list->currentItem()) return std::nullopt;
    return list->currentItem()->data(0, Qt::UserRole).toString().toStdString();
}

}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
    setWindowTitle(QStringLiteral("Isolab"));
    setAcceptDrops(true);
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
    m_pluginPanels = new PluginPanels(this, m_surfaceView, m_undoStack, m_statusText, m_infoPanel);
    // Scene files carry the open volume and its isosurfaces too (SceneDocument.h).
    PluginPanels::DocumentHooks hooks;
    hooks.save = [this](plugin::Scene& file) { return addDocumentNodes(file); };
    hooks.open = [this](const plugin::Scene& file, const std::vector<plugin::NodeId>& volumes, const std::string& path) {
        openSceneVolume(file, volumes, path);
    };
    m_pluginPanels->setDocumentHooks(std::move(hooks));
    // The render dock (hidden until Render > Ray trace view): the 3-D view's scene through a
    // plugin's scene renderer, docked left so that it sits beside the 3-D view.
    m_renderDock = new RenderDock(m_document, m_surfaceView, m_pluginPanels->scene(), plugin::sharedPluginHost().registry(), this);
    addDockWidget(Qt::LeftDockWidgetArea, m_renderDock);
    m_renderDock->hide();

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

MainWindow::~MainWindow() = default;

void MainWindow::buildMenus() {
    auto* fileMenu = menuBar()->addMenu(tr("&File"));
    fileMenu->addAction(tr("&Open…"), this, &MainWindow::openFileDialog)->setShortcut(QKeySequence::Open);
    fileMenu->addAction(tr("Open &DICOM folder…"), this, &MainWindow::openDicomDialog)->setShortcut(tr("Ctrl+D"));
    fileMenu->addAction(tr("Open &RT Dose over the CT…"), this, [this] {
        const QString folder = QFileDialog::getExistingDirectory(this, tr("Open the DICOM folder holding the RT dose"));
        if (!folder.isEmpty()) openDoseOverlay(folder.toStdString());
    });
    m_recentMenu = fileMenu->addMenu(tr("Open &Recent"));
    updateRecentMenu();
    fileMenu->addSeparator();
    fileMenu->addAction(tr("Open Se&ssion…"), this, &MainWindow::openSessionDialog)->setShortcut(tr("Ctrl+Shift+O"));
    fileMenu->addAction(tr("&Save Session…"), this, &MainWindow::saveSessionDialog)->setShortcut(QKeySequence::Save);
    fileMenu->addAction(m_pluginPanels->openSceneAction());  // the plugins' scene (SceneFile JSON)
    fileMenu->addAction(m_pluginPanels->saveSceneAction());
    fileMenu->addSeparator();
    fileMenu->addAction(tr("&Export Surface Mesh…"), this, [this] {
        if (m_surfacePanel->selectedId()) exportDialog(m_surfacePanel->selectedId());
    })->setShortcut(tr("Ctrl+E"));
    fileMenu->addAction(tr("Save View Screens&hot…"), this, &MainWindow::viewScreenshotDialog)->setShortcut(tr("Ctrl+Shift+S"));
    fileMenu->addSeparator();
    fileMenu->addAction(tr("&Quit"), qApp, &QApplication::quit)->setShortcut(QKeySequence::Quit);

    auto* editMenu = menuBar()->addMenu(tr("&Edit"));
    auto* undo = m_undoStack->createUndoAction(this, tr("&Undo"));
    undo->setShortcut(QKeySequence::Undo);
    auto* redo = m_undoStack->createRedoAction(this, tr("&Redo"));
    redo->setShortcuts({QKeySequence::Redo, QKeySequence(tr("Ctrl+Y"))});
    editMenu->addAction(undo);
    editMenu->addAction(redo);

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
    const std::array<std::tuple<SliceTool, QString, QString>, 3> tools{{{SliceTool::Navigate, tr("&Navigate"), QStringLiteral("N")},
                                                                         {SliceTool::Distance, tr("Measure &distance"), QStringLiteral("M")},
                                                                         {SliceTool::Angle, tr("Measure an&gle"), QStringLiteral("G")}}};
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
    m_doseOverlayAction = viewMenu->addAction(tr("&Dose overlay (RT dose colour wash)"), this, [this](bool on) {
        for (auto* view : m_sliceViews) view->setOverlayVisible(on);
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
    viewMenu->addAction(m_renderDock->toggleViewAction());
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

void MainWindow::setScreenshotPath(const QString& path) {
    m_screenshotPath = path;
    m_screenshotPending = !path.isEmpty();
}

void MainWindow::setRenderPath(const QString& path) {
    m_renderPath = path;
    m_screenshotPending = !path.isEmpty();
}

void MainWindow::finishRenderOutput() {
    m_screenshotPending = false;
    if (!m_renderDock->hasRenderer()) {
        printErr(tr("--render: no scene renderer is loaded (the ray tracer plugin provides one; isolab-cli plugins lists the plugins found)"));
        QCoreApplication::exit(ExitNoDisplay);
        return;
    }
    connect(m_renderDock, &RenderDock::renderFinished, this, [this](bool ok) {
        if (m_renderPath.isEmpty()) return;
        const QString path = m_renderPath;
        m_renderPath.clear();
        if (!ok) {
            printErr(QStringLiteral("--render: %1").arg(m_renderDock->statusText()));
            QCoreApplication::exit(ExitNoDisplay);
            return;
        }
        if (const auto status = m_renderDock->saveImage(path); !status) {
            printErr(QString::fromStdString(status.errorText()));
            QCoreApplication::exit(ExitNoDisplay);
            return;
        }
        const QImage& image = m_renderDock->image();
        std::printf("isolab: wrote %s (%dx%d) in %.2f s, %llu rays\n", path.toLocal8Bit().constData(), image.width(), image.height(),
                    m_renderDock->lastSeconds(), static_cast<unsigned long long>(m_renderDock->lastRays()));
        std::fflush(stdout);
        // As a screenshot whose view stays black: an image with nothing in it is a failure.
        bool hit = false;
        for (int y = 0; y < image.height() && !hit; ++y)
            for (int x = 0; x < image.width() && !hit; ++x) hit = qAlpha(image.pixel(x, y)) != 0;
        if (!hit) {
            printErr(tr("--render: %1 shows nothing (no surface was extracted, or it is outside the view)").arg(path));
            QCoreApplication::exit(ExitNoDisplay);
            return;
        }
        QCoreApplication::exit(ExitSuccess);
    });
    m_renderDock->setRenderSize(kRenderImageWidth, kRenderImageHeight);
    m_renderDock->setSamplesPerAxis(kRenderSamplesPerAxis);
    m_renderDock->startRender();  // a refusal comes back as renderFinished(false)
}

void MainWindow::scheduleScreenshot() {
    QTimer::singleShot(0, this, [this] { finishScreenshot(0); });
}

bool MainWindow::surfaceJobsRunning() const {
    for (const auto& [id, job] : m_surfaceJobs)
        if (job->isRunning()) return true;
    return false;
}

bool MainWindow::loading() const { return m_loadJob.isRunning(); }

void MainWindow::cancelSurfaceJobs() {
    for (auto& [id, job] : m_surfaceJobs) job->cancel();
    m_requestedSurfaces.clear();  // cancelled requests change nothing
    updateProgress();
}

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

void MainWindow::openFileDialog() {
    const QString path = QFileDialog::getOpenFileName(
        this, tr("Open volume"), QString(),
        tr("Volumes (*.nii *.nii.gz *.hdr *.img *.nrrd *.nhdr *.mha *.mhd);;All files (*)"));
    if (!path.isEmpty()) openPath(path);
}

void MainWindow::openDicomDialog() {
    const QString folder = QFileDialog::getExistingDirectory(this, tr("Open DICOM folder"));
    if (!folder.isEmpty()) openPath(folder);
}

void MainWindow::openSessionDialog() {
    const QString path = QFileDialog::getOpenFileName(this, tr("Open session"), QString(), tr("Isolab sessions (*.isolab.json *.json)"));
    if (!path.isEmpty()) openSession(path);
}

void MainWindow::saveSessionDialog() {
    if (!m_document.hasVolume()) return;
    QString path = QFileDialog::getSaveFileName(this, tr("Save session"), QString(), tr("Isolab sessions (*.isolab.json)"));
    if (path.isEmpty()) return;
    if (!path.endsWith(QStringLiteral(".json"))) path += QStringLiteral(".isolab.json");
    saveSession(path);
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
    if (event->mimeData()->hasUrls() && !event->mimeData()->urls().isEmpty() && event->mimeData()->urls().front().isLocalFile())
        event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event) {
    const auto urls = event->mimeData()->urls();
    if (urls.isEmpty() || !urls.front().isLocalFile()) return;
    const QString path = urls.front().toLocalFile();
    event->acceptProposedAction();
    if (path.endsWith(QStringLiteral(".isolab.json"))) openSession(path);
    else openPath(path);
}

void MainWindow::openPath(const QString& pathText, const QString& seriesUid, int volumeIndex) {
    const std::filesystem::path path = pathText.toStdString();
    const std::string uid = seriesUid.toStdString();
    const QString name = QFileInfo(pathText).fileName();
    m_openTimer.start();
    // A folder's series are listed first; with several, the user picks one (no dialog in screenshot mode).
    const bool pick = uid.empty() && !m_screenshotPending;
    m_loadJob.start(tr("Loading %1").arg(name), [this, path, pathText, uid, pick, volumeIndex](JobContext& job) -> BackgroundJob::Finish {
        std::error_code ec;
        if (pick && std::filesystem::is_directory(path, ec)) {
            job.progress(0, "listing series");
            auto series = volume::listDicomSeries(path);
            // The picker also appears when the folder holds objects that cannot open, so none is hidden.
            const bool someUnopenable = series && std::any_of(series->begin(), series->end(), [](const auto& s) { return !s.openable; });
            const bool someOpenable = series && std::any_of(series->begin(), series->end(), [](const auto& s) { return s.openable; });
            if (series && someOpenable && (series->size() > 1 || someUnopenable))
                return [this, pathText, list = *series] { chooseSeries(pathText, list); };
        }
        auto result = std::make_shared<Result<LoadedData>>(loadVolumeData(path, &job, uid, volumeIndex));
        return [this, path, result] { onLoaded(path, *result); };
    });
}

void MainWindow::chooseSeries(const QString& path, const std::vector<volume::DicomSeriesInfo>& series) {
    const auto uid = m_seriesChooser ? m_seriesChooser(series) : seriesDialog(this, path, series);
    if (!uid || uid->empty()) {
        m_pendingSession.reset();
        m_pendingScene.reset();
        m_statusText->setText(tr("Open cancelled"));
        return;
    }
    openPath(path, QString::fromStdString(*uid));
}

bool MainWindow::openSession(const QString& path) {
    auto session = readSessionFile(path);
    if (!session) {
        reportError(tr("Cannot open session"), QString::fromStdString(session.errorText()));
        if (m_screenshotPending) QCoreApplication::exit(ExitInvalidInput);
        return false;
    }
    m_pendingSession = *session;
    m_pendingScene.reset();
    openPath(QString::fromStdString(session->dataPath), QString::fromStdString(session->seriesUid), session->volumeIndex);
    return true;
}

void MainWindow::onLoaded(const std::filesystem::path& path, const Result<LoadedData>& result) {
    if (!result) {
        // The same line isolab-cli prints; the previously open data stays.
        m_pendingSession.reset();
        m_pendingScene.reset();
        reportError(tr("Cannot open"), QString::fromStdString(result.errorText()));
        if (m_screenshotPending) QCoreApplication::exit(ExitInvalidInput);
        return;
    }
    cancelSurfaceJobs();  // a surface of the previous volume must not land on this one
    m_surfaceJobs.clear();
    m_undoStack->clear();
    // Read before setVolume(), which stores the data's defaults as the current window/level.
    const auto remembered = rememberedWindowLevel(datasetKey(*result));
    m_showingVolume = true;
    m_document.setVolume(*result);
    addRecentFile(QString::fromStdString(path.string()));
    updateRecentMenu();
    m_statusText->setText(tr("Loaded %1").arg(QString::fromStdString(
        m_hidePatient ? redactPatient(path.string(), m_document.data()) : path.string())));
    showVolume();
    m_showingVolume = false;
    onCrosshairChanged();
    m_overlayJob.cancel();
    setDoseOverlay(std::nullopt);
    {
        const bool fourD = volumeCount() > 1;
        for (auto* action : {m_nextVolumeAction, m_previousVolumeAction}) action->setEnabled(fourD);
        m_playVolumesAction->setEnabled(fourD || isCine());
        if (!fourD && !isCine()) setPlayingVolumes(false);
        if (isCine())
            m_statusText->setText(tr("2-D cine of %1 frames (not placed in patient space); View ▸ Play (M) plays it").arg(m_document.volume().dims()[2]));
        if (fourD)
            m_statusText->setText(tr("Volume %1 of %2 (4-D image); View ▸ Next/Previous volume ([ ]) or Play (M)")
                                      .arg(volumeIndex() + 1)
                                      .arg(volumeCount()));
    }
    if (m_document.data().loaded.format == volume::VolumeFormat::DicomSeries) {
        std::error_code ec;
        loadDoseOverlay(std::filesystem::is_directory(path, ec) ? path : path.parent_path());
    }
    if (m_screenshotPending)
        std::printf("isolab: open to first slice %.0f ms\n", static_cast<double>(m_openTimer.nsecsElapsed()) * 1e-6);

    // A scene file's layers (for this path: a later File > Open supersedes the scene's volume).
    std::optional<SceneVolume> scene;
    if (m_pendingScene && m_pendingScene->path == path.string()) scene = std::move(m_pendingScene);
    m_pendingScene.reset();
    if (m_pendingSession) {
        const SessionState session = *m_pendingSession;
        m_pendingSession.reset();
        applySession(session);
    } else if (scene) {
        if (remembered) m_document.setWindowLevel(*remembered);
        replaceLayers(std::move(scene->layers), false);
    } else if (!m_document.volume().report.placedInPatientSpace) {
        // A 2-D image (photo, X-ray, ultrasound): its one plane fills the window (double click: all views).
        if (remembered) m_document.setWindowLevel(*remembered);
        if (!m_maximised) {
            m_layoutBeforeMaximise = m_layout;
            setLayoutMode(ViewLayout::Single, 0);
            m_maximised = true;
        }
    } else {
        if (remembered) m_document.setWindowLevel(*remembered);
        const auto& defaults = m_document.data().defaults;
        SurfaceLayer layer;
        layer.level = m_levelOverride.value_or(defaults.isoLevel);
        layer.name = defaults.ct && layer.level == kCtIsoLevelHu ? "Bone" : "Surface";
        layer.id = m_document.reserveSurfaceId();
        startSurfaceJob(layer, true, false);
    }
    m_loadFinished = true;
    emit volumeShown();
    maybeFinishScreenshot();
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

void MainWindow::showVolume() {
    const auto& loaded = m_document.data();
    const auto& stats = loaded.defaults.stats;
    const double span = stats.valid ? stats.max - stats.min : 0;
    const auto wl = m_document.windowLevel();
    for (auto* view : m_sliceViews) {
        view->setUnitsHu(loaded.defaults.ct);
        view->setVolume(&loaded.loaded.volume, wl.window, wl.level, span);
        view->setMeasurements({});
        view->setContours({});
    }
    m_surfaceView->setSurfaces({});
    m_surfaceView->resetCamera();
    updatePatientDisplay();
    m_surfacePanel->setSurfaces({}, stats.min, stats.max, loaded.defaults.ct);
    m_measurementPanel->setMeasurements({});
    updateBanner();
}

void MainWindow::applySession(const SessionState& session) {
    m_document.setWindowLevel(session.windowLevel);
    m_document.setCrosshairMm(session.crosshairMm);
    for (auto m : session.measurements) {
        m.id = 0;
        m_document.addMeasurement(m);
    }
    m_maximised = false;
    setLayoutMode(session.layout, session.focusView);
    sliceView(2)->setObliqueAngles(session.obliqueAnglesDegrees[0], session.obliqueAnglesDegrees[1]);
    setObliqueView(session.oblique);
    if (session.camera.valid) m_surfaceView->setCamera(session.camera);
    m_sessionOrder.clear();
    for (std::size_t i = 0; i < session.surfaces.size(); ++i) {
        SurfaceLayer layer = session.surfaces[i];
        layer.id = m_document.reserveSurfaceId();
        layer.mesh.reset();
        m_sessionOrder[layer.id] = static_cast<int>(i);
        startSurfaceJob(layer, true, false, static_cast<int>(i));
    }
}

SessionState MainWindow::sessionState() const {
    SessionState s;
    if (!m_document.hasVolume()) return s;
    s.dataPath = m_document.data().path.string();
    s.seriesUid = m_document.data().loaded.selectedSeries;
    s.volumeIndex = static_cast<int>(m_document.volume().report.volumeIndex);
    s.windowLevel = m_document.windowLevel();
    s.crosshairMm = m_document.crosshairMm();
    s.camera = m_surfaceView->camera();
    s.layout = m_maximised ? m_layoutBeforeMaximise : m_layout;
    s.focusView = m_focusView;
    s.oblique = obliqueView();
    s.obliqueAnglesDegrees = sliceView(2)->obliqueAngles();
    s.surfaces = m_document.surfaces();
    for (auto& layer : s.surfaces) layer.mesh.reset();
    s.measurements = m_document.measurements();
    return s;
}

bool MainWindow::saveSession(const QString& path) {
    if (!m_document.hasVolume()) return false;
    SessionState state = sessionState();
    std::error_code ec;
    const auto absolute = std::filesystem::absolute(state.dataPath, ec);
    if (!ec) state.dataPath = absolute.string();
    // The data path stays as it is: the session must find its data again.
    if (m_hidePatient)
        for (auto& layer : state.surfaces) layer.name = redactPatient(layer.name, m_document.data());
    const auto status = writeSessionFile(state, path);
    if (!status) {
        reportError(tr("Cannot save session"), QString::fromStdString(status.errorText()));
        return false;
    }
    m_statusText->setText(tr("Session saved to %1").arg(path));
    return true;
}

Status MainWindow::addDocumentNodes(plugin::Scene& file) const {
    if (!m_document.hasVolume()) return Ok{};
    const LoadedData& opened = m_document.data();
    SceneVolume volume;
    std::error_code ec;
    const auto absolute = std::filesystem::absolute(opened.path, ec);
    volume.path = (ec ? opened.path : absolute).lexically_normal().string();  // the data path as it is: the scene must find it
    volume.series = opened.loaded.selectedSeries;
    volume.name = m_document.displayName().toStdString();
    volume.layers = m_document.surfaces();
    if (m_hidePatient) {
        volume.name = redactPatient(volume.name, opened);
        for (auto& layer : volume.layers) layer.name = redactPatient(layer.name, opened);
    }
    return addVolumeNodes(file, volume);
}

void MainWindow::openSceneVolume(const plugin::Scene& file, const std::vector<plugin::NodeId>& volumes, const std::string& scenePath) {
    if (volumes.empty()) return;
    const QString sceneName = QString::fromStdString(std::filesystem::path(scenePath).filename().string());
    auto read = volumeFromNode(file, volumes.front());
    if (!read) {
        reportError(tr("Cannot open the scene's volume"), tr("%1: %2").arg(sceneName, QString::fromStdString(read.errorText())));
        return;
    }
    SceneVolume volume = std::move(*read);
    QStringList notes;
    for (const auto& d : read.diagnostics()) notes << QString::fromStdString(d.text());
    if (volumes.size() > 1) notes << tr("%1 holds %2 volumes; only the first is opened").arg(sceneName).arg(volumes.size());
    // A relative path is the scene file's folder's.
    std::filesystem::path path = volume.path;
    if (path.is_relative()) path = std::filesystem::path(scenePath).parent_path() / path;
    path = path.lexically_normal();
    volume.path = path.string();
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
        reportError(tr("Cannot open the scene's volume"),
                    tr("The volume of %1 is missing: %2 does not exist. The scene's other nodes were opened.")
                        .arg(sceneName, QString::fromStdString(volume.path)));
        return;
    }
    if (!notes.isEmpty()) m_statusText->setText(notes.join(QStringLiteral("; ")));
    // The open volume (same file or folder, same series) is kept: only its layers are replaced.
    if (m_document.hasVolume() && !loading()) {
        const LoadedData& opened = m_document.data();
        const auto open = std::filesystem::absolute(opened.path, ec).lexically_normal();
        const auto wanted = std::filesystem::absolute(path, ec).lexically_normal();
        if (open == wanted && (volume.series.empty() || volume.series == opened.loaded.selectedSeries)) {
            replaceLayers(std::move(volume.layers), true);
            return;
        }
    }
    m_pendingSession.reset();
    const QString uid = QString::fromStdString(volume.series);
    m_pendingScene = std::move(volume);
    openPath(QString::fromStdString(m_pendingScene->path), uid);
}

void MainWindow::replaceLayers(std::vector<SurfaceLayer> layers, bool undoable) {
    cancelSurfaceJobs();  // a pending extraction must not add a layer to the scene's
    std::vector<int> old;
    for (const auto& layer : m_document.surfaces()) old.push_back(layer.id);
    for (int id : old) {
        if (undoable) m_undoStack->push(new RemoveSurfaceCommand(m_document, id));
        else m_document.removeSurface(id);
    }
    int selected = 0;
    for (auto& layer : layers) {
        layer.id = m_document.reserveSurfaceId();
        selected = layer.id;
        if (undoable) m_undoStack->push(new AddSurfaceCommand(m_document, layer));
        else m_document.addSurface(layer);
    }
    if (selected) m_surfacePanel->select(selected);
}

void MainWindow::updateBanner() {
    const QStringList warnings = m_document.hasVolume() ? geometryWarnings(m_document.data()) : QStringList();
    if (warnings.isEmpty()) {
        m_banner->hide();
        return;
    }
    m_banner->setText(QStringLiteral("⚠ Geometry warning%1: %2")
                          .arg(warnings.size() == 1 ? QString() : QStringLiteral("s"), warnings.join(QStringLiteral("; "))));
    m_banner->show();
}

void MainWindow::addSurface(const QString& name, double level, std::array<double, 3> colour, double opacity) {
    if (!m_document.hasVolume()) return;
    if (!m_document.volume().report.placedInPatientSpace) {
        reportError(tr("No isosurface"), tr("This is a 2-D image without a position in the patient (no ImagePositionPatient/"
                                            "ImageOrientationPatient): isosurfaces need a volume placed in patient space."));
        return;
    }
    SurfaceLayer layer;
    layer.id = m_document.reserveSurfaceId();
    layer.name = name.toStdString();
    layer.level = level;
    layer.colour = colour;
    layer.opacity = opacity;
    startSurfaceJob(layer, true, true);
}

void MainWindow::requestSurfaceLevel(int id, double level) {
    const auto* layer = m_document.findSurface(id);
    if (!layer || !m_document.hasVolume()) return;
    SurfaceLayer request = *layer;
    if (auto it = m_requestedSurfaces.find(id); it != m_requestedSurfaces.end()) request.post = it->second.second;
    request.level = level;
    startSurfaceJob(request, false, true);
}

void MainWindow::requestSurfacePostProcessing(int id, const SurfacePostProcessing& post) {
    const auto* layer = m_document.findSurface(id);
    if (!layer || !m_document.hasVolume()) return;
    SurfaceLayer request = *layer;
    if (auto it = m_requestedSurfaces.find(id); it != m_requestedSurfaces.end()) request.level = it->second.first;
    request.post = post;
    startSurfaceJob(request, false, true, -1, true);
}

void MainWindow::startSurfaceJob(SurfaceLayer layer, bool isNew, bool undoable, int order, bool postOnly) {
    auto& job = m_surfaceJobs[layer.id];
    if (!job) {
        job = std::make_unique<BackgroundJob>();
        connect(job.get(), &BackgroundJob::started, this, [this](const QString& name) {
            m_statusText->setText(name + QStringLiteral("…"));
            m_progress->setValue(0);
            updateProgress();
        });
        connect(job.get(), &BackgroundJob::progressChanged, this, [this](int permille, const QString& stage) {
            m_progress->setValue(permille);
            m_progress->setFormat(stage + QStringLiteral(" %p%"));
        });
        connect(job.get(), &BackgroundJob::finished, this, [this] {
            updateProgress();
            if (!surfaceJobsRunning()) QTimer::singleShot(0, this, [this] {
                if (!surfaceJobsRunning()) {
                    emit surfaceJobsIdle();
                    maybeFinishScreenshot();
                }
            });
        });
        connect(job.get(), &BackgroundJob::failed, this, [this](const QString& message) {
            const QString text = tr("Isosurface: %1").arg(message);
            if (m_screenshotPending) printErr(text);
            else m_statusText->setText(text);
        });
    }
    const volume::Volume volume = m_document.volume();  // shares the voxels
    const double level = layer.level;
    if (!isNew) m_requestedSurfaces[layer.id] = {layer.level, layer.post};
    job->start(tr("Isosurface at %1").arg(level), [this, volume, layer, isNew, undoable, order, postOnly](JobContext& context) -> BackgroundJob::Finish {
        auto result = std::make_shared<Result<Surface>>(extractSurface(volume, layer.level, layer.post, &context));
        return [this, result, layer, isNew, undoable, order, postOnly] {
            // This was the newest request for the layer: from now on requests start from the document.
            if (auto it = m_requestedSurfaces.find(layer.id);
                it != m_requestedSurfaces.end() && it->second.first == layer.level && it->second.second == layer.post)
                m_requestedSurfaces.erase(it);
            if (!*result) {
                // Nothing changes: the document keeps the previous surface.
                const QString text = tr("Isosurface at %1: %2").arg(layer.level).arg(QString::fromStdString(result->errorText()));
                if (m_screenshotPending) printErr(text);
                else if (playingVolumes()) m_statusText->setText(text);  // a movie of 4-D phases goes on; no dialog each step
                else reportError(tr("Isosurface"), text);
                if (!isNew) m_surfacePanel->select(layer.id);  // the controls show the document again
                return;
            }
            auto mesh = std::make_shared<const geom::TriangleMesh>(std::move((*result)->mesh));
            m_statusText->setText(tr("Isosurface at %1: %2 triangles").arg(layer.level).arg(static_cast<qulonglong>(mesh->triangleCount())));
            if (isNew) {
                SurfaceLayer added = layer;
                added.mesh = mesh;
                if (undoable) {
                    m_undoStack->push(new AddSurfaceCommand(m_document, added));
                } else {
                    int index = -1;
                    if (order >= 0) {
                        index = 0;
                        for (const auto& existing : m_document.surfaces())
                            if (auto it = m_sessionOrder.find(existing.id); it != m_sessionOrder.end() && it->second < order) ++index;
                    }
                    m_document.addSurface(added, index);
                }
                m_surfacePanel->select(added.id);
                return;
            }
            const auto* current = m_document.findSurface(layer.id);
            if (!current) return;  // removed meanwhile
            SurfaceLayer after = *current;  // keeps colour/opacity changed during the extraction
            after.level = layer.level;
            after.post = layer.post;
            after.mesh = mesh;
            const auto what = postOnly ? ChangeSurfaceCommand::What::PostProcessing : ChangeSurfaceCommand::What::Level;
            if (undoable) m_undoStack->push(new ChangeSurfaceCommand(m_document, *current, after, what));
            else m_document.replaceSurface(after);
        };
    });
}

void MainWindow::onSurfacesChanged() {
    if (m_showingVolume) return;
    const auto& layers = m_document.surfaces();
    m_surfaceView->setSurfaces(layers);
    std::vector<ContourSpec> contours;
    for (const auto& layer : layers)
        if (layer.visible && layer.mesh) contours.push_back({layer.level, contourColour(layer.colour), kContourSaddleRule});
    for (auto* view : m_sliceViews) view->setContours(contours);
    if (m_document.hasVolume()) {
        const auto& stats = m_document.data().defaults.stats;
        m_surfacePanel->setSurfaces(layers, stats.min, stats.max, m_document.data().defaults.ct);
    } else {
        m_surfacePanel->setSurfaces(layers, 0, 1, false);
    }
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

void MainWindow::exportDialog(int id) {
    const auto* layer = m_document.findSurface(id);
    if (!layer || !layer->mesh) return;
    const MeshReport report = meshReport(*layer->mesh);
    const std::string name = m_hidePatient ? redactPatient(layer->name, m_document.data()) : layer->name;
    const QString text =
        tr("<b>%1</b> at %2<br>Triangles: %3<br>Vertices: %4<br>Watertight: %5<br>Components: %6<br>Area: %7 mm²<br>Volume: %8 mm³ (%9 ml)")
            .arg(QString::fromStdString(name).toHtmlEscaped())
            .arg(layer->level)
            .arg(static_cast<qulonglong>(report.triangles))
            .arg(static_cast<qulonglong>(report.vertices))
            .arg(report.topology.watertight() ? tr("yes") : tr("no (%1 boundary, %2 non-manifold edges)")
                                                                .arg(static_cast<qulonglong>(report.topology.boundaryEdges))
                                                                .arg(static_cast<qulonglong>(report.topology.nonManifoldEdges)))
            .arg(static_cast<qulonglong>(report.topology.components))
            .arg(report.areaMm2, 0, 'f', 1)
            .arg(report.volumeMm3, 0, 'f', 1)
            .arg(report.volumeMm3 / 1000.0, 0, 'f', 2);
    QMessageBox box(QMessageBox::Information, tr("Mesh report"), text, QMessageBox::Cancel, this);
    auto* exportButton = box.addButton(tr("Export…"), QMessageBox::AcceptRole);
    box.exec();
    if (box.clickedButton() != exportButton) return;
    const QString path = QFileDialog::getSaveFileName(this, tr("Export mesh"), QString::fromStdString(name) + QStringLiteral(".stl"),
                                                      tr("STL (*.stl);;PLY (*.ply);;OBJ (*.obj)"));
    if (path.isEmpty()) return;
    const auto status = exportSurface(id, path);
    if (!status) reportError(tr("Export failed"), QString::fromStdString(status.errorText()));
    else m_statusText->setText(tr("Exported %1").arg(path));
}

Status MainWindow::exportSurface(int id, const QString& path) {
    const auto* layer = m_document.findSurface(id);
    if (!layer || !layer->mesh) return Status::failure("no such surface", path.toStdString());
    return geom::writeMesh(*layer->mesh, path.toStdString());
}

Status MainWindow::saveViewScreenshot(int view, const QString& path) {
    QImage image = view < 3 ? m_sliceViews[static_cast<std::size_t>(std::max(0, view))]->grabImage() : m_surfaceView->grabImage();
    if (image.isNull()) return Status::failure("the view has no image", path.toStdString());
    return savePng(image.convertToFormat(QImage::Format_RGB32), path);
}

void MainWindow::viewScreenshotDialog() {
    const QString path = QFileDialog::getSaveFileName(this, tr("Save view screenshot"), QStringLiteral("view.png"), tr("PNG (*.png)"));
    if (path.isEmpty()) return;
    const auto status = saveViewScreenshot(m_currentView, path);
    if (!status) reportError(tr("Screenshot failed"), QString::fromStdString(status.errorText()));
}

QImage MainWindow::captureWindow(QString* problem) {
    QImage image = grab().toImage().convertToFormat(QImage::Format_RGB32);
    QPainter painter(&image);
    auto place = [&](QWidget* widget, const QImage& pixels, const char* name) {
        const QRect rect(widget->mapTo(this, QPoint(0, 0)), widget->size());
        painter.drawImage(rect, pixels);
        if (problem && litFraction(pixels) <= 0.0005)
            *problem += QStringLiteral("%1 view is black; ").arg(QString::fromUtf8(name));
    };
    for (auto* view : m_sliceViews)
        if (view->isVisible()) place(view->renderWidget(), view->grabImage(), volume::sliceAxisName(view->axis()));
    if (m_surfaceView->isVisible()) place(m_surfaceView->renderWidget(), m_surfaceView->grabImage(), "3D");
    painter.end();
    return image;
}

void MainWindow::maybeFinishScreenshot() {
    if (m_screenshotPending && m_loadFinished && !m_loadJob.isRunning() && !surfaceJobsRunning())
        QTimer::singleShot(0, this, [this] { finishScreenshot(0); });
}

void MainWindow::finishScreenshot(int attempt) {
    if (!m_screenshotPending) return;
    if (!m_renderPath.isEmpty()) {
        finishRenderOutput();
        return;
    }
    // The views must be on screen (exposed) before their framebuffers mean anything.
    if ((!windowHandle() || !windowHandle()->isExposed()) && attempt < 50) {
        QTimer::singleShot(100, this, [this, attempt] { finishScreenshot(attempt + 1); });
        return;
    }
    QString problem;
    const QImage image = captureWindow(&problem);
    if (!problem.isEmpty() && attempt < 3) {
        QTimer::singleShot(250, this, [this, attempt] { finishScreenshot(attempt + 1); });
        return;
    }
    m_screenshotPending = false;

    if (const auto status = savePng(image, m_screenshotPath); !status) {
        printErr(QString::fromStdString(status.errorText()));
        QCoreApplication::exit(ExitNoDisplay);
        return;
    }
    std::printf("isolab: wrote %s (%dx%d)\n", m_screenshotPath.toLocal8Bit().constData(), image.width(), image.height());
    std::printf("isolab: title %s\n", windowTitle().toUtf8().constData());
    for (auto* view : m_sliceViews)
        std::printf("isolab: overlay %s %s\n", volume::sliceAxisName(view->axis()), view->infoText().replace('\n', QStringLiteral(" | ")).toUtf8().constData());
    auto printRect = [this](const char* name, QWidget* widget) {
        if (!widget->isVisible()) return;
        const QRect r(widget->mapTo(this, QPoint(0, 0)), widget->size());
        std::printf("isolab: view %s %d %d %d %d\n", name, r.x(), r.y(), r.width(), r.height());
    };
    for (auto* view : m_sliceViews) printRect(volume::sliceAxisName(view->axis()), view->renderWidget());
    printRect("3d", m_surfaceView->renderWidget());
    for (const auto& layer : m_document.surfaces())
        std::printf("isolab: surface %g %zu\n", layer.level, layer.mesh ? layer.mesh->triangleCount() : std::size_t(0));
    std::fflush(stdout);
    if (!problem.isEmpty()) {
        printErr(QStringLiteral("screenshot %1 is incomplete: %2").arg(m_screenshotPath, problem));
        QCoreApplication::exit(ExitNoDisplay);
        return;
    }
    QCoreApplication::exit(ExitSuccess);
}

}  // namespace isolab::app
