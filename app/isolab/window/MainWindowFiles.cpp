// MainWindow: opening files and DICOM folders (series picker, drag and drop), showing what was loaded, sessions, scene files' volumes.
#include "MainWindow.h"

#include <QAction>
#include <QCoreApplication>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QInputDialog>
#include <QLabel>
#include <QLineEdit>
#include <QMimeData>
#include <QTreeWidget>
#include <QUndoStack>
#include <QUrl>
#include <QVBoxLayout>

#include <algorithm>
#include <cstdio>

#include "core/CommandLine.h"
#include "core/PatientInfo.h"
#include "core/Settings.h"
#include "core/SurfaceSource.h"
#include "docks/MeasurementPanel.h"
#include "docks/SurfacePanel.h"
#include "views/SliceView.h"
#include "views/SurfaceView.h"
#include "docks/VolumeRenderingDock.h"
#include "UndoCommands.h"
#include "docks/PluginPanels.h"
#include "isolab/plugin/SceneQuery.h"

namespace isolab::app {

namespace {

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
    QString path = QFileDialog::getSaveFileName(this, tr("Save session"), QString(), tr("Isolab sessions (*.isolab.json)"));
    if (path.isEmpty()) return;
    if (!path.endsWith(QStringLiteral(".json"))) path += QStringLiteral(".isolab.json");
    saveSession(path);
}

void MainWindow::memoryBudgetDialog() {
    const QString current = m_memoryBudget.bytes ? QString::fromStdString(volume::formatBytes(m_memoryBudget.bytes)).remove(QLatin1Char(' '))
                                                 : QStringLiteral("auto");
    bool ok = false;
    const QString text = QInputDialog::getText(this, tr("Memory budget"),
                                               tr("Memory budget for volumes opened from now on (2G, 512M, 1.5GiB; auto: the available "
                                                  "physical memory, now %1).\nA volume over it opens as a preview; its isosurfaces are "
                                                  "extracted at full resolution from the file.")
                                                   .arg(QString::fromStdString(volume::formatBytes(volume::availablePhysicalMemory()))),
                                               QLineEdit::Normal, current, &ok);
    if (!ok) return;
    uint64_t bytes = 0;
    if (text.trimmed().compare(QStringLiteral("auto"), Qt::CaseInsensitive) != 0) {
        auto parsed = volume::parseMemorySize(text.toStdString());
        if (!parsed) {
            reportError(tr("Memory budget"), QString::fromStdString(parsed.errorText()));
            return;
        }
        bytes = *parsed;
    }
    m_memoryBudget.bytes = bytes;
    rememberMemoryBudget(bytes);
    m_statusText->setText(tr("Memory budget: %1 (for the volumes opened from now on)")
                              .arg(bytes ? QString::fromStdString(volume::formatBytes(bytes)) : tr("the available physical memory")));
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
    m_loadJob.start(tr("Loading %1").arg(name), [this, path, pathText, uid, pick, volumeIndex, budget = m_memoryBudget](JobContext& job) -> BackgroundJob::Finish {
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
        auto result = std::make_shared<Result<LoadedData>>(loadVolumeData(path, &job, uid, volumeIndex, budget));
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
    auto session = readSessionFile(path, &m_pluginPanels->nodeTypes());
    const auto refuse = [&](const std::string& text) {
        reportError(tr("Cannot open session"), QString::fromStdString(text));
        if (m_screenshotPending) QCoreApplication::exit(ExitInvalidInput);
        return false;
    };
    if (!session) return refuse(session.errorText());
    if (session->scene) {  // version 2: the saved scene, with its meshes, and the view state
        SessionState view = *session;
        view.scene.reset();
        if (auto ok = openSceneFile(session->scene->detachedCopy(), path.toStdString(), std::move(view)); !ok) return refuse(ok.errorText());
        return true;
    }
    // Version 1 (migrated): the data opens, then the layers are extracted again at their levels.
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
    if (const std::string note = previewNote(m_document.data()); !note.empty()) {
        // A file over the memory budget: the window shows a preview, its surfaces come from the file.
        m_statusText->setText(m_statusText->text() + QStringLiteral(" — ") + QString::fromStdString(note));
        if (m_screenshotPending) std::printf("isolab: %s\n", note.c_str());
    }
    showVolume();
    m_showingVolume = false;
    onCrosshairChanged();
    m_overlayJob.cancel();  // (the old overlay node went with the old volume node)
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
    // The folder's RT dose, unless a scene or session comes with the CT: then its overlay node says.
    const bool sceneFollows = (m_pendingScene && m_pendingScene->dataPath == path.string()) || m_pendingSession;
    if (m_document.data().loaded.format == volume::VolumeFormat::DicomSeries && !sceneFollows) {
        std::error_code ec;
        loadDoseOverlay(std::filesystem::is_directory(path, ec) ? path : path.parent_path());
    }
    if (m_screenshotPending)
        std::printf("isolab: open to first slice %.0f ms\n", static_cast<double>(m_openTimer.nsecsElapsed()) * 1e-6);

    // A scene file's or session's scene (for this path: a later File > Open supersedes it).
    std::optional<PendingScene> scene;
    if (m_pendingScene && m_pendingScene->dataPath == path.string()) scene = std::move(m_pendingScene);
    m_pendingScene.reset();
    if (scene) {
        ISOLAB_CHECK(m_document.scene().restore(scene->state).ok());  // checked when it was read; the undo stack starts here
        m_document.attachVolumePayload();
        if (auto labels = m_document.attachLabelMapPayload(); !labels)
            reportError(tr("Cannot read the segmentation"), QString::fromStdString(labels.errorText()));
        if (scene->view) applyView(*scene->view);
        else if (remembered) m_document.setWindowLevel(*remembered);
        extractMissingLayers();
        loadSceneOverlay();
    } else if (m_pendingSession) {
        const SessionState session = *m_pendingSession;
        m_pendingSession.reset();
        applySession(session);
        loadSceneOverlay();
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
    if (auto ok = m_surfaceView->setRenderedVolume(m_document.volumePayload()); !ok)
        m_statusText->setText(tr("No volume rendering: %1").arg(QString::fromStdString(ok.errorText())));
    m_volumeRenderingDock->setDataset(datasetKey(loaded), loaded.defaults.ct, stats.p1, stats.p99, volumeBoundsMm(loaded.loaded.volume));
    m_surfaceView->resetCamera();
    updatePatientDisplay();
    m_surfacePanel->setSurfaces({}, stats.min, stats.max, loaded.defaults.ct);
    m_measurementPanel->setMeasurements({});
    updateBanner();
}

void MainWindow::applySession(const SessionState& session) {
    applyView(session);
    m_sessionOrder.clear();
    for (std::size_t i = 0; i < session.surfaces.size(); ++i) {
        SurfaceLayer layer = session.surfaces[i];
        layer.id = m_document.reserveSurfaceId();
        layer.mesh.reset();
        m_sessionOrder[layer.id] = static_cast<int>(i);
        startSurfaceJob(layer, true, false, static_cast<int>(i));
    }
}

void MainWindow::extractMissingLayers() {
    for (const auto& layer : m_document.surfaces())
        if (!layer.mesh) startSurfaceJob(layer, false, false);
}

void MainWindow::applyView(const SessionState& session) {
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
    if (m_pluginPanels) m_pluginPanels->setTime(session.timeSeconds);
    m_volumeRenderingDock->restoreAll(session.volumeRendering);
}

SessionState MainWindow::sessionState() const {
    SessionState s;
    if (!m_document.hasVolume()) {
        // A modelling workspace without a volume: its scene, the 3-D camera and the layout.
        s.camera = m_surfaceView->camera();
        s.layout = m_maximised ? m_layoutBeforeMaximise : m_layout;
        s.focusView = m_focusView;
        if (m_pluginPanels) s.timeSeconds = m_pluginPanels->time();
        auto scene = std::make_shared<plugin::Scene>(m_document.scene().detachedCopy());
        s.scene = std::move(scene);
        return s;
    }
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
    s.measurements = m_document.measurements();
    s.volumeRendering = m_volumeRenderingDock->allSettings();
    if (m_pluginPanels) s.timeSeconds = m_pluginPanels->time();
    auto scene = std::make_shared<plugin::Scene>(m_document.scene().detachedCopy());
    (void)redactScene(*scene);
    s.scene = std::move(scene);
    return s;
}

bool MainWindow::saveSession(const QString& path) {
    SessionState state = sessionState();
    std::error_code ec;
    if (!state.dataPath.empty())
        if (const auto absolute = std::filesystem::absolute(state.dataPath, ec); !ec) state.dataPath = absolute.string();
    // The data path stays as it is: the session must find its data again (sessionState() redacted
    // the names of the scene's nodes when patient details are hidden).
    const auto status = writeSessionFile(state, path);
    if (!status) {
        reportError(tr("Cannot save session"), QString::fromStdString(status.errorText()));
        return false;
    }
    m_statusText->setText(tr("Session saved to %1").arg(path));
    return true;
}

Status MainWindow::redactScene(plugin::Scene& file) const {
    if (!m_hidePatient || !m_document.hasVolume()) return Ok{};
    for (plugin::NodeId id : file.nodeIds()) {
        const std::string name = redactPatient(file.node(id).name, m_document.data());
        if (name != file.node(id).name) (void)file.rename(id, name);
    }
    return Ok{};
}

Status MainWindow::openSceneFile(plugin::Scene file, const std::string& scenePath, std::optional<SessionState> view) {
    const std::string name = std::filesystem::path(scenePath).filename().string();
    const std::string text = (view ? "Open session '" : "Open scene '") + name + "'";
    const auto volumes = documentVolumeNodes(file);
    if (volumes.empty()) {
        // Plugin nodes only: the open volume and its layers stay, put into the file's scene.
        if (const plugin::NodeId open = m_document.volumeNode(); open != plugin::kNoNode) {
            plugin::Scene copy = m_document.scene().detachedCopy();
            auto extracted = copy.extractTree(open);
            if (!extracted) return Status::failureFrom(extracted);
            file.assignIds(extracted->tree);
            if (auto ok = file.insertTree(std::move(extracted->tree), file.rootId(), 0); !ok) return ok;
        }
        cancelSurfaceJobs();
        if (auto ok = m_pluginPanels->replaceScene(file.state(), text); !ok) return ok;
        if (view && m_document.hasVolume()) applyView(*view);
        else if (view) {
            // A session of models only: the layout and the 3-D camera it was saved with.
            m_undoStack->clear();
            m_maximised = false;
            setLayoutMode(view->layout, view->focusView);
            if (view->camera.valid) m_surfaceView->setCamera(view->camera);
            m_pluginPanels->setTime(view->timeSeconds);
        }
        return Ok{};
    }
    std::vector<Diagnostic> notes;
    if (volumes.size() > 1)
        notes.push_back({Severity::Warning, "holds " + std::to_string(volumes.size()) + " volumes; the first is opened, the others stay nodes", scenePath});
    const plugin::NodeId volumeId = volumes.front();
    // A relative path is the scene file's folder's.
    auto volume = volumeNodeData(file, volumeId, std::filesystem::path(scenePath).parent_path());
    if (!volume) return Status::failure(volume.errorText(), scenePath);
    const std::filesystem::path path = volume->path;
    std::error_code ec;
    if (!std::filesystem::exists(path, ec))
        return Status::failure("the volume of " + name + " is missing: " + path.string() + " does not exist; nothing was opened", scenePath);
    (void)file.setProperty(volumeId, "path", plugin::Value(path.string()));
    if (m_document.hasVolume() && !loading() && m_document.volumeNodeMatches(file.node(volumeId))) {
        // The open volume: the scene is replaced at once (one undo step; a session starts the undo stack again).
        (void)file.setVolume(volumeId, m_document.volumePayload());
        if (auto labels = attachLabelMapFile(file, volumeId, m_document.volume(), std::filesystem::path(scenePath).parent_path()); !labels)
            notes.push_back({Severity::Warning, labels.errorText() + " (the segmentation stays without voxels)", scenePath});
        cancelSurfaceJobs();
        if (auto ok = m_pluginPanels->replaceScene(file.state(), text); !ok) return ok;
        if (view) {
            m_undoStack->clear();
            applyView(*view);
        }
        extractMissingLayers();
        return Status(Ok{}, std::move(notes));
    }
    // Another volume: the scene becomes the document's once it is loaded.
    m_pendingSession.reset();
    m_pendingScene = PendingScene{path.string(), file.state(), std::move(view)};
    openPath(QString::fromStdString(path.string()), QString::fromStdString(volume->series), volume->volumeIndex);
    return Status(Ok{}, std::move(notes));
}

}  // namespace isolab::app
