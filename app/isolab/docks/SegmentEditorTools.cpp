// The Segmentation dock's tools: each runs on a copy of the label map (on the worker thread for the
// long ones) and pushes the result as one undo step; segment surfaces and the exports.
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>

#include <filesystem>

#include "core/SceneDocument.h"
#include "core/Settings.h"
#include "docks/PluginPanels.h"
#include "docks/SegmentEditor.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/plugin/Command.h"
#include "isolab/volume/DicomSeg.h"
#include "isolab/volume/LabelSurfaces.h"
#include "isolab/volume/VolumeIO.h"

namespace isolab::app {

using plugin::kNoNode;

bool SegmentEditor::ready(bool needsSegment) {
    if (!m_document.hasVolume() || !m_document.volumePayload()) {
        setStatus(tr("Open a volume first"));
        return false;
    }
    if (!m_document.labelMap()) {
        setStatus(tr("Make a segmentation first (New segmentation)"));
        return false;
    }
    if (needsSegment && currentLabel() == 0) {
        setStatus(tr("Choose a segment in the list first"));
        return false;
    }
    return true;
}

bool SegmentEditor::newSegmentation() {
    if (m_document.labelMapNode() != kNoNode) return true;
    if (!m_document.hasVolume() || !m_document.volumePayload()) {
        setStatus(tr("Open a volume first"));
        return false;
    }
    auto labels = volume::makeLabelMap(*m_document.volumePayload());
    if (!labels) {
        setStatus(QString::fromStdString(labels.errorText()));
        return false;
    }
    auto voxels = std::make_shared<const volume::Volume>(std::move(*labels));
    if (auto ok = m_panels.push(std::make_unique<plugin::AddNodeCommand>(labelMapNodeTree(voxels, {defaultSegment(1)}), m_document.volumeNode()));
        !ok) {
        setStatus(QString::fromStdString(ok.errorText()));
        return false;
    }
    setCurrentLabel(1);
    setStatus(tr("New segmentation of %1").arg(m_document.displayName()));
    return true;
}

void SegmentEditor::pushSegments(std::vector<SegmentInfo> segments, const QString& text, std::shared_ptr<const volume::Volume> voxels) {
    const plugin::NodeId node = m_document.labelMapNode();
    if (node == kNoNode) return;
    Status ok = voxels ? m_panels.push(std::make_unique<SetLabelsCommand>(node, std::move(voxels), std::move(segments), text.toStdString()))
                       : m_panels.push(std::make_unique<plugin::SetPropertyCommand>(node, "segments", plugin::Value(segmentsToText(segments))));
    if (!ok) setStatus(QString::fromStdString(ok.errorText()));
}

bool SegmentEditor::addSegment() {
    if (m_document.labelMapNode() == kNoNode) return newSegmentation();  // it has segment 1
    auto segments = m_document.segments();
    volume::Label next = 1;
    for (const auto& s : segments) next = std::max<volume::Label>(next, static_cast<volume::Label>(s.label + 1));
    if (next == 0) {
        setStatus(tr("No free label left"));
        return false;
    }
    segments.push_back(defaultSegment(next));
    pushSegments(segments, tr("Add segment"));
    setCurrentLabel(next);
    return true;
}

bool SegmentEditor::removeSegment() {
    if (!ready()) return false;
    const volume::Label label = currentLabel();
    auto copy = volume::editable(*m_document.labelMap());
    if (!copy) {
        setStatus(QString::fromStdString(copy.errorText()));
        return false;
    }
    volume::Label* v = copy->dataAs<volume::Label>();
    for (int64_t i = 0, n = copy->voxelCount(); i < n; ++i)
        if (v[i] == label) v[i] = 0;
    auto segments = m_document.segments();
    std::erase_if(segments, [&](const SegmentInfo& s) { return s.label == label; });
    pushSegments(segments, tr("Remove segment %1").arg(label), std::make_shared<const volume::Volume>(std::move(*copy)));
    return true;
}

bool SegmentEditor::runEdit(const QString& text, Edit edit) {
    if (!ready()) return false;
    if (m_job.isRunning()) {
        setStatus(tr("A tool is still running"));
        return false;
    }
    const auto labels = m_document.labelMap();
    const plugin::NodeId node = m_document.labelMapNode();
    m_job.start(text, [this, labels, node, text, edit](JobContext& job) -> BackgroundJob::Finish {
        auto copy = volume::editable(*labels);
        if (!copy) return [this, message = copy.errorText()] { setStatus(QString::fromStdString(message)); };
        auto changed = edit(*copy, job);
        if (!changed) return [this, message = changed.errorText()] { setStatus(QString::fromStdString(message)); };
        auto voxels = std::make_shared<const volume::Volume>(std::move(*copy));
        return [this, voxels, node, text, count = *changed] {
            if (count == 0) {
                setStatus(tr("%1: nothing changed").arg(text));
                return;
            }
            if (m_document.labelMapNode() != node || m_document.labelMap() == nullptr) {
                setStatus(tr("%1: the segmentation changed meanwhile; nothing done").arg(text));
                return;
            }
            if (auto ok = m_panels.push(std::make_unique<SetLabelsCommand>(node, voxels, text.toStdString())); !ok)
                setStatus(QString::fromStdString(ok.errorText()));
            else
                setStatus(tr("%1: %2 voxels").arg(text).arg(count));
        };
    });
    return true;
}

namespace {
volume::Overwrite overwriteOf(bool onlyBackground) { return onlyBackground ? volume::Overwrite::Background : volume::Overwrite::All; }
}  // namespace

bool SegmentEditor::applyThreshold() {
    const double lo = m_lower->value(), hi = m_upper->value();
    if (lo > hi) {
        setStatus(tr("The lower threshold is above the upper one"));
        return false;
    }
    const auto image = m_document.volumePayload();
    const volume::Label label = currentLabel();
    const auto overwrite = overwriteOf(m_onlyBackground->isChecked());
    return runEdit(tr("Threshold %1 to %2").arg(lo).arg(hi), [=](volume::Volume& labels, JobContext&) -> Result<int64_t> {
        return volume::thresholdInto(*image, labels, lo, hi, label, overwrite);
    });
}

bool SegmentEditor::growFrom(const Vec3d& seedMm) {
    if (!ready()) return false;
    const auto image = m_document.volumePayload();
    const auto seed = volume::nearestVoxel(*image, seedMm);
    if (!seed) {
        setStatus(tr("The seed lies outside the volume"));
        return false;
    }
    const double lo = m_lower->value(), hi = m_upper->value();
    const volume::Label label = currentLabel();
    const auto overwrite = overwriteOf(m_onlyBackground->isChecked());
    if (m_growMethod->currentIndex() == 1) {
        return runEdit(tr("Confidence connected from (%1, %2, %3)").arg(seedMm.x, 0, 'f', 1).arg(seedMm.y, 0, 'f', 1).arg(seedMm.z, 0, 'f', 1),
                       [=](volume::Volume& labels, JobContext&) {
                           return volume::growConfidenceConnected(*image, labels, {*seed}, {}, label, overwrite);
                       });
    }
    if (lo > hi) {
        setStatus(tr("The lower threshold is above the upper one"));
        return false;
    }
    return runEdit(tr("Grow %1 to %2 from (%3, %4, %5)").arg(lo).arg(hi).arg(seedMm.x, 0, 'f', 1).arg(seedMm.y, 0, 'f', 1).arg(seedMm.z, 0, 'f', 1),
                   [=](volume::Volume& labels, JobContext&) {
                       return volume::growConnectedThreshold(*image, labels, {*seed}, lo, hi, label, overwrite);
                   });
}

bool SegmentEditor::keepLargest() {
    const volume::Label label = currentLabel();
    return runEdit(tr("Keep the largest island of segment %1").arg(label),
                   [=](volume::Volume& labels, JobContext&) -> Result<int64_t> { return volume::keepLargestIsland(labels, label); });
}

bool SegmentEditor::removeSmall(int minVoxels) {
    const volume::Label label = currentLabel();
    return runEdit(tr("Remove islands below %1 voxels").arg(minVoxels), [=](volume::Volume& labels, JobContext&) -> Result<int64_t> {
        return volume::removeSmallIslands(labels, label, minVoxels);
    });
}

bool SegmentEditor::openSegment(double radiusMm) {
    const volume::Label label = currentLabel();
    return runEdit(tr("Open segment %1 (%2 mm)").arg(label).arg(radiusMm),
                   [=](volume::Volume& labels, JobContext&) -> Result<int64_t> { return volume::openLabel(labels, label, radiusMm); });
}

bool SegmentEditor::closeSegment(double radiusMm) {
    const volume::Label label = currentLabel();
    return runEdit(tr("Close segment %1 (%2 mm)").arg(label).arg(radiusMm),
                   [=](volume::Volume& labels, JobContext&) -> Result<int64_t> { return volume::closeLabel(labels, label, radiusMm); });
}

bool SegmentEditor::fillBetween() {
    const volume::Label label = currentLabel();
    return runEdit(tr("Fill between slices (segment %1)").arg(label),
                   [=](volume::Volume& labels, JobContext&) -> Result<int64_t> { return volume::fillBetweenSlices(labels, label); });
}

bool SegmentEditor::makeSurfaces(int smoothing) {
    if (!ready(false)) return false;
    if (m_job.isRunning()) {
        setStatus(tr("A tool is still running"));
        return false;
    }
    const auto labels = m_document.labelMap();
    const auto segments = m_document.segments();
    std::vector<volume::Label> wanted;
    for (const auto& s : segments)
        if (s.visible) wanted.push_back(s.label);
    if (wanted.empty()) {
        setStatus(tr("No segment shown to mesh"));
        return false;
    }
    m_job.start(tr("Segment surfaces"), [this, labels, segments, wanted, smoothing](JobContext& job) -> BackgroundJob::Finish {
        volume::LabelSurfaceOptions options;
        options.labels = wanted;
        options.smoothingIterations = smoothing;
        options.progress = [&job](double f) { return job.progress(f, "segment surfaces"); };
        auto surfaces = volume::labelSurfaces(*labels, options);
        if (!surfaces) return [this, message = surfaces.errorText()] { setStatus(QString::fromStdString(message)); };
        auto shared = std::make_shared<std::vector<volume::LabelSurface>>(std::move(*surfaces));
        return [this, shared, segments] {
            if (shared->empty()) {
                setStatus(tr("The shown segments have no voxels"));
                return;
            }
            auto macro = std::make_unique<plugin::MacroCommand>("Make segment surfaces");
            for (auto& s : *shared) {
                SegmentInfo info = defaultSegment(s.label);
                for (const auto& seg : segments)
                    if (seg.label == s.label) info = seg;
                SurfaceLayer layer;
                layer.name = info.name + " surface";
                layer.mesh = std::make_shared<const geom::TriangleMesh>(std::move(s.mesh));
                layer.colour = info.colour;
                layer.opacity = 1;
                layer.id = static_cast<int>(reserveNodeId(m_document.scene()));
                plugin::NodeTree tree = layerTree(layer, reserveNodeId(m_document.scene()));
                // A model of the scene (not an isosurface layer: it has no level to re-extract at).
                tree.nodes[0].properties["source"] = std::string("segmentation");
                tree.nodes[0].properties["algorithm"] = std::string("volume.segment_surfaces");
                tree.nodes[0].properties["parameters"] = std::string("{\"label\": " + std::to_string(s.label) + "}");
                macro->add(std::make_unique<plugin::AddNodeCommand>(std::move(tree), m_document.scene().rootId()));
            }
            const auto count = shared->size();
            if (auto ok = m_panels.push(std::move(macro)); !ok) setStatus(QString::fromStdString(ok.errorText()));
            else setStatus(tr("%n segment surface(s) added to the scene", nullptr, static_cast<int>(count)));
        };
    });
    return true;
}

void SegmentEditor::setAnonymiseExports(bool on) { m_anonymise->setChecked(on); }

Status SegmentEditor::exportLabelMap(const QString& path) {
    if (!m_document.labelMap() || !m_document.volumePayload()) return Status::failure("there is no segmentation to export");
    Status ok = Ok{};
    if (path.endsWith(QStringLiteral(".dcm"), Qt::CaseInsensitive)) {
        volume::DicomSegOptions options;
        for (const auto& s : m_document.segments()) options.segments.push_back({s.label, s.name, s.colour});
        options.anonymise = m_anonymise->isChecked() || hidePatientDetails();
        ok = volume::writeDicomSeg(*m_document.labelMap(), *m_document.volumePayload(), path.toStdString(), options);
    } else {
        bool unitGrid = false;
        ok = volume::writeLabelMap(*m_document.labelMap(), path.toStdString(), &unitGrid);
        if (ok && unitGrid) {
            setStatus(tr("Label map written to %1 on the voxel grid: the series has gaps, which the format cannot hold "
                         "(it takes the series' geometry when opened with it; DICOM SEG keeps every slice's position)")
                          .arg(path));
            return ok;
        }
    }
    setStatus(ok ? tr("Label map written to %1").arg(path) : QString::fromStdString(ok.errorText()));
    return ok;
}

Status SegmentEditor::exportSurfaces(const QString& path, int smoothing) {
    if (!m_document.labelMap()) return Status::failure("there is no segmentation to export");
    const std::filesystem::path out = path.toStdString();
    if (auto format = geom::meshFormatFromPath(out); !format) return Status::failureFrom(format);
    volume::LabelSurfaceOptions options;
    options.smoothingIterations = smoothing;
    for (const auto& s : m_document.segments())
        if (s.visible) options.labels.push_back(s.label);
    auto surfaces = volume::labelSurfaces(*m_document.labelMap(), options);
    if (!surfaces) return Status::failureFrom(surfaces);
    if (surfaces->empty()) return Status::failure("the shown segments have no voxels");
    const std::string name = out.filename().string();
    const auto dot = name.find('.');
    for (const auto& s : *surfaces) {
        const std::filesystem::path file =
            surfaces->size() == 1 ? out : out.parent_path() / (name.substr(0, dot) + "-" + std::to_string(s.label) + name.substr(dot));
        if (auto ok = geom::writeMesh(s.mesh, file); !ok) return ok;
    }
    setStatus(tr("%n segment surface(s) written", nullptr, static_cast<int>(surfaces->size())));
    return Ok{};
}

}  // namespace isolab::app
