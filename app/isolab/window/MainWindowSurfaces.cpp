// MainWindow: the isosurface layers — extraction jobs, level and post-processing requests, slice contours, mesh report and export.
#include "MainWindow.h"

#include <QFileDialog>
#include <QLabel>
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>
#include <QTimer>
#include <QUndoStack>

#include <algorithm>

#include "core/PatientInfo.h"
#include "core/SurfaceSource.h"
#include "docks/SurfacePanel.h"
#include "views/SliceView.h"
#include "views/SurfaceView.h"
#include "MainWindowDetail.h"
#include "UndoCommands.h"
#include "isolab/geom/MeshIO.h"

namespace isolab::app {

using detail::printErr;

namespace {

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

}  // namespace

bool MainWindow::surfaceJobsRunning() const {
    for (const auto& [id, job] : m_surfaceJobs)
        if (job->isRunning()) return true;
    return false;
}

void MainWindow::cancelSurfaceJobs() {
    for (auto& [id, job] : m_surfaceJobs) job->cancel();
    m_requestedSurfaces.clear();  // cancelled requests change nothing
    updateProgress();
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
    // The volume in memory (sharing the voxels), or a preview's file, streamed at full resolution.
    const SurfaceSource source = surfaceSource(m_document.data(), m_memoryBudget);
    const double level = layer.level;
    if (!isNew) m_requestedSurfaces[layer.id] = {layer.level, layer.post};
    const QString jobName = source.fromFile ? tr("Isosurface at %1 (full resolution, streamed from the file)") : tr("Isosurface at %1");
    job->start(jobName.arg(level), [this, source, layer, isNew, undoable, order, postOnly](JobContext& context) -> BackgroundJob::Finish {
        auto result = std::make_shared<Result<Surface>>(extractSurface(source, layer.level, layer.post, &context));
        return [this, result, layer, isNew, undoable, order, postOnly, fromFile = source.fromFile] {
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
            m_statusText->setText((fromFile ? tr("Isosurface at %1: %2 triangles (full resolution, streamed from the file)")
                                                   : tr("Isosurface at %1: %2 triangles"))
                                      .arg(layer.level)
                                      .arg(static_cast<qulonglong>(mesh->triangleCount())));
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

}  // namespace isolab::app
