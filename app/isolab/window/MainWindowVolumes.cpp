// MainWindow: what it shows besides the volume itself — the volumes (phases) of a 4-D file and
// the frames of a 2-D cine, stepped or played; the folder's RT dose washed over the slices.
#include "MainWindow.h"

#include <QAction>
#include <QLabel>
#include <QSignalBlocker>
#include <QTimer>

#include <algorithm>
#include <memory>

#include "core/SceneDocument.h"
#include "docks/PluginPanels.h"
#include "isolab/plugin/Command.h"
#include "views/SliceView.h"
#include "isolab/volume/VolumeIO.h"

namespace isolab::app {

int MainWindow::volumeCount() const {
    return m_document.hasVolume() ? static_cast<int>(m_document.volume().report.volumeCount) : 0;
}

int MainWindow::volumeIndex() const {
    return m_document.hasVolume() ? static_cast<int>(m_document.volume().report.volumeIndex) : 0;
}

void MainWindow::showVolumeIndex(int index) {
    const int count = volumeCount();
    if (count < 2 || index < 0 || index >= count || index == volumeIndex() || loading()) return;
    // The same data, another volume: the session state (surfaces, W/L, crosshair, camera,
    // measurements) is applied again once it is loaded.
    SessionState state = sessionState();
    state.volumeIndex = index;
    m_pendingSession = state;
    m_pendingScene.reset();
    openPath(QString::fromStdString(state.dataPath), QString::fromStdString(state.seriesUid), index);
}

bool MainWindow::isCine() const {
    return m_document.hasVolume() && !m_document.volume().report.placedInPatientSpace && m_document.volume().dims()[2] > 1;
}

void MainWindow::setPlayingVolumes(bool play, int intervalMs) {
    if (m_playVolumesAction && m_playVolumesAction->isChecked() != play) m_playVolumesAction->setChecked(play);
    if (play && (volumeCount() > 1 || isCine())) m_volumeTimer->start(intervalMs);
    else m_volumeTimer->stop();
}

bool MainWindow::playingVolumes() const { return m_volumeTimer && m_volumeTimer->isActive(); }

void MainWindow::loadDoseOverlay(const std::filesystem::path& folder) {
    const auto& loaded = m_document.data().loaded;
    const auto dose = std::find_if(loaded.series.begin(), loaded.series.end(), [&](const volume::DicomSeriesInfo& s) {
        return s.kind == "RT dose" && s.openable && s.uid != loaded.selectedSeries;
    });
    if (dose == loaded.series.end() || !loaded.volume.report.placedInPatientSpace) return;
    readDoseOverlay(folder, dose->uid, false);
}

void MainWindow::openDoseOverlay(const std::filesystem::path& folderOrFile) {
    if (!m_document.hasVolume() || !m_document.volume().report.placedInPatientSpace) {
        m_statusText->setText(tr("RT dose not shown: open the CT (placed in patient space) first"));
        return;
    }
    std::error_code ec;
    readDoseOverlay(std::filesystem::is_directory(folderOrFile, ec) ? folderOrFile : folderOrFile.parent_path(), {}, true);
}

void MainWindow::readDoseOverlay(const std::filesystem::path& folder, const std::string& doseUid, bool undoable) {
    m_overlayJob.start(tr("Loading the RT dose"), [this, folder, doseUid, undoable](JobContext& job) -> BackgroundJob::Finish {
        using Read = Result<volume::LoadedVolume>;
        std::string uid = doseUid;
        if (uid.empty()) {
            job.progress(0, "listing series");
            auto series = volume::listDicomSeries(folder);
            if (!series) {
                auto failed = std::make_shared<Read>(Read::failureFrom(series));
                return [this, failed] { m_statusText->setText(tr("RT dose not shown: %1").arg(QString::fromStdString(failed->errorText()))); };
            }
            const auto dose = std::find_if(series->begin(), series->end(), [](const volume::DicomSeriesInfo& s) { return s.kind == "RT dose"; });
            if (dose == series->end())
                return [this, folder] { m_statusText->setText(tr("RT dose not shown: %1 holds no RT dose").arg(QString::fromStdString(folder.string()))); };
            if (!dose->openable)
                return [this, reason = dose->reason] { m_statusText->setText(tr("RT dose not shown: %1").arg(QString::fromStdString(reason))); };
            uid = dose->uid;
        }
        volume::ReadOptions options;
        options.seriesUid = uid;
        options.progress = [&job](double f, const char* stage) { return job.progress(f, stage); };
        auto read = std::make_shared<Read>(volume::readVolume(folder, options));
        return [this, read, folder, uid, undoable] {
            if (!*read) {
                m_statusText->setText(tr("RT dose not shown: %1").arg(QString::fromStdString(read->errorText())));
                return;
            }
            // A dose planned on another frame of reference does not lie on this CT.
            const auto frameOf = [](const volume::Volume& v) {
                const auto it = v.metadata.find("FrameOfReferenceUID");
                return it == v.metadata.end() ? std::string() : it->second;
            };
            const std::string doseFrame = frameOf((*read)->volume), ctFrame = m_document.hasVolume() ? frameOf(m_document.volume()) : "";
            if (!doseFrame.empty() && !ctFrame.empty() && doseFrame != ctFrame) {
                m_statusText->setText(tr("RT dose not shown: its Frame of Reference UID differs from the CT's"));
                return;
            }
            addDoseOverlay(std::move((*read)->volume), folder, uid, undoable);
        };
    });
}

void MainWindow::addDoseOverlay(volume::Volume dose, const std::filesystem::path& folder, const std::string& uid, bool undoable) {
    const plugin::NodeId volumeNode = m_document.volumeNode();
    if (volumeNode == plugin::kNoNode) return;
    auto voxels = std::make_shared<const volume::Volume>(std::move(dose));
    plugin::Scene& scene = m_document.scene();
    // A scene's or session's node naming this dose gets the voxels it names (no edit of the document).
    if (const plugin::NodeId existing = m_document.overlayNode();
        existing != plugin::kNoNode && !scene.node(existing).volume && m_document.overlayNodeNames(folder, uid)) {
        (void)scene.setVolume(existing, voxels);
        return;
    }
    plugin::NodeTree node = overlayNodeTree("RT dose", absolutePath(folder), uid, voxels);
    if (!undoable) {  // the CT's own folder's dose comes with the CT, as part of opening it
        if (const plugin::NodeId old = m_document.overlayNode(); old != plugin::kNoNode) (void)scene.extractTree(old);
        scene.assignIds(node);
        ISOLAB_CHECK(scene.insertTree(std::move(node), volumeNode).ok());
        return;
    }
    auto command = std::make_unique<plugin::MacroCommand>("Open RT dose");
    if (const plugin::NodeId old = m_document.overlayNode(); old != plugin::kNoNode) command->add(std::make_unique<plugin::RemoveNodeCommand>(old));
    command->add(std::make_unique<plugin::AddNodeCommand>(std::move(node), volumeNode));
    if (auto ok = m_pluginPanels->push(std::move(command)); !ok)
        m_statusText->setText(tr("RT dose not shown: %1").arg(QString::fromStdString(ok.errorText())));
}

void MainWindow::loadSceneOverlay() {
    const plugin::NodeId node = m_document.overlayNode();
    if (node == plugin::kNoNode || m_document.scene().node(node).volume) return;
    auto named = volumeNodeData(m_document.scene(), node, {});
    if (!named) {
        m_statusText->setText(tr("RT dose not shown: %1").arg(QString::fromStdString(named.errorText())));
        return;
    }
    std::error_code ec;
    readDoseOverlay(std::filesystem::is_directory(named->path, ec) ? named->path : named->path.parent_path(), named->series, false);
}

void MainWindow::onOverlayChanged() {
    const std::shared_ptr<const volume::Volume> dose = m_document.overlayVolume();
    double maximum = 0;
    QString units = QStringLiteral("Gy");
    if (dose) {
        maximum = dose->range()[1];
        if (auto it = dose->metadata.find("DoseUnits"); it != dose->metadata.end() && it->second != "GY")
            units = QString::fromStdString(it->second).toLower();
    }
    const bool shown = m_document.overlayShown();
    for (auto* view : m_sliceViews) {
        view->setOverlay(dose.get(), maximum, units);
        view->setOverlayVisible(shown);
    }
    if (m_doseOverlayAction) {
        m_doseOverlayAction->setEnabled(dose != nullptr);
        const QSignalBlocker block(m_doseOverlayAction);
        m_doseOverlayAction->setChecked(shown || !dose);
    }
    if (shown) m_statusText->setText(tr("RT dose shown as a colour wash (maximum %1 %2); View ▸ Dose overlay hides it").arg(maximum, 0, 'g', 4).arg(units));
}

}  // namespace isolab::app
