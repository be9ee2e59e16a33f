#include "GeometryReportPanel.h"

#include <QHeaderView>
#include <QTreeWidget>

#include <cmath>

#include "core/Document.h"
#include "core/PatientInfo.h"
#include "isolab/volume/RegularGrid.h"

namespace isolab::app {

namespace {

QString number(double v, int precision = 4) {
    if (std::isnan(v)) return QStringLiteral("NaN");
    return QString::number(v, 'g', precision);
}

QString triple(double a, double b, double c, int precision = 6) {
    return QStringLiteral("%1, %2, %3").arg(number(a, precision), number(b, precision), number(c, precision));
}

QString vec(const geom::Vec3d& v, int precision = 6) { return QStringLiteral("(%1)").arg(triple(v.x, v.y, v.z, precision)); }

}  // namespace

QStringList geometryWarnings(const LoadedData& data) {
    QStringList warnings;
    for (const auto& w : data.loaded.volume.report.warnings) warnings << QString::fromStdString(w);
    for (const auto& w : data.readerWarnings) {
        const auto text = QString::fromStdString(w);
        if (!warnings.contains(text)) warnings << text;
    }
    return warnings;
}

QList<ReportRow> geometryReportRows(const LoadedData& data) {
    const auto& v = data.loaded.volume;
    const auto& g = v.geometry;
    const auto& r = v.report;
    QList<ReportRow> rows;
    rows.append({"file", QString::fromStdString(data.path.string())});
    rows.append({"format", QString::fromUtf8(volume::volumeFormatName(data.loaded.format))});
    rows.append({"dims", QStringLiteral("%1 × %2 × %3").arg(v.dims()[0]).arg(v.dims()[1]).arg(v.dims()[2])});
    if (const auto& p = r.preview)
        rows.append({"resolution",
                     QStringLiteral("preview at 1/%1 (%2) of the file's %3 × %4 × %5 voxels (%6, over the %7 memory budget); "
                                    "isosurfaces are extracted at full resolution from the file")
                         .arg(p->factor)
                         .arg(p->averaged ? QStringLiteral("block means") : QStringLiteral("every %1th voxel").arg(p->factor))
                         .arg(p->fullDims[0])
                         .arg(p->fullDims[1])
                         .arg(p->fullDims[2])
                         .arg(QString::fromStdString(volume::formatBytes(p->fullBytes)), QString::fromStdString(volume::formatBytes(p->budgetBytes))),
                     true});
    rows.append({"spacing (mm)", triple(g.spacingMm[0], g.spacingMm[1], g.spacingMm[2])});
    rows.append({"origin (LPS mm)", triple(g.originMm.x, g.originMm.y, g.originMm.z)});
    rows.append({"direction i", vec(g.direction.column(0))});
    rows.append({"direction j", vec(g.direction.column(1))});
    rows.append({"direction k", vec(g.direction.column(2))});
    rows.append({"scalar type", QString::fromUtf8(volume::scalarTypeName(v.scalarType()))});
    const auto& s = data.defaults.stats;
    rows.append({"range", s.valid ? QStringLiteral("%1 … %2").arg(number(s.min, 6), number(s.max, 6)) : QStringLiteral("no finite voxels")});
    rows.append({"1st–99th percentile", s.valid ? QStringLiteral("%1 … %2").arg(number(s.p1, 6), number(s.p99, 6)) : QString()});
    rows.append({"uniform", r.uniform ? QStringLiteral("yes") : QStringLiteral("no")});
    rows.append({"slice spacing (mm)", number(r.nominalSliceSpacingMm, 6)});
    rows.append({"tilt (degrees)", number(r.tiltDegrees, 4), std::abs(r.tiltDegrees) > 1e-3});
    rows.append({"per-slice positions", g.isAffine() ? QStringLiteral("no (affine grid)") : QStringLiteral("yes (%1 slices)").arg(g.slicePositionsMm.size())});
    rows.append({"volume rendering", QString::fromStdString(volume::regularGridPlan(v).description), !g.isAffine()});
    if (r.gaps.empty()) {
        rows.append({"gaps", QStringLiteral("none")});
    } else {
        rows.append({"gaps", QString::number(r.gaps.size()), true});
        for (const auto& gap : r.gaps)
            rows.append({QStringLiteral("  after slice %1").arg(gap.afterSlice),
                         QStringLiteral("%1 mm (%2 missing)").arg(number(gap.spacingMm, 5), number(gap.missingSlices, 3)), true});
    }
    for (const auto& bin : r.spacingHistogram)
        rows.append({QStringLiteral("  spacing %1 mm").arg(number(bin.spacingMm, 5)), QStringLiteral("%1 pairs").arg(bin.count)});
    if (data.loaded.format == volume::VolumeFormat::DicomSeries) {
        rows.append({"series", QString::number(data.loaded.series.size())});
        rows.append({"selected series", QString::fromStdString(data.loaded.selectedSeries)});
    }
    if (const auto it = v.metadata.find("Modality"); it != v.metadata.end())
        rows.append({"modality", QString::fromStdString(it->second)});
    rows.append({"display", data.defaults.ct ? QStringLiteral("CT: W/L %1/%2").arg(number(data.defaults.window), number(data.defaults.level))
                                             : QStringLiteral("W/L %1/%2 (1st–99th percentile)").arg(number(data.defaults.window), number(data.defaults.level))});
    const auto warnings = geometryWarnings(data);
    if (warnings.isEmpty()) {
        rows.append({"warnings", QStringLiteral("none")});
    } else {
        rows.append({"warnings", QString::number(warnings.size()), true});
        for (const auto& w : warnings) rows.append({QStringLiteral("  ⚠"), w, true});
    }
    return rows;
}

GeometryReportPanel::GeometryReportPanel(QWidget* parent) : QDockWidget(tr("Geometry report"), parent) {
    setObjectName(QStringLiteral("GeometryReportDock"));
    m_tree = new QTreeWidget(this);
    m_tree->setColumnCount(2);
    m_tree->setHeaderLabels({tr("Field"), tr("Value")});
    m_tree->setRootIsDecorated(false);
    m_tree->setAlternatingRowColors(true);
    m_tree->setWordWrap(true);
    m_tree->header()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
    m_tree->header()->setStretchLastSection(true);
    setWidget(m_tree);
    setData(nullptr);
}

void GeometryReportPanel::setData(const LoadedData* loaded, bool hidePatient) {
    m_tree->clear();
    if (!loaded) {
        auto* item = new QTreeWidgetItem(m_tree, {tr("no volume"), tr("File > Open…")});
        item->setForeground(0, Qt::gray);
        return;
    }
    for (auto row : geometryReportRows(*loaded)) {
        if (hidePatient) row.value = QString::fromStdString(redactPatient(row.value.toStdString(), *loaded));
        auto* item = new QTreeWidgetItem(m_tree, {row.field, row.value});
        item->setToolTip(1, row.value);
        if (row.warning) {
            item->setBackground(0, QColor(255, 236, 150));
            item->setBackground(1, QColor(255, 236, 150));
            item->setForeground(0, QColor(120, 70, 0));
            item->setForeground(1, QColor(120, 70, 0));
        }
    }
}

}  // namespace isolab::app
