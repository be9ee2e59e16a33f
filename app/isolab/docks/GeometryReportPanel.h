#pragma once
/// @file GeometryReportPanel.h
/// @brief The "Geometry report" dock: format, dims, spacing, origin, direction, scalar type, range,
/// uniformity, tilt, gaps and warnings of the loaded volume (the same facts `isolab-cli info` prints).

#include <QDockWidget>
#include <QStringList>

class QTreeWidget;

namespace isolab::app {

struct LoadedData;

/// Field/value rows of a report, in display order (Qt-only; also used by tests).
struct ReportRow {
    QString field;
    QString value;
    bool warning = false;
};
QList<ReportRow> geometryReportRows(const LoadedData& data);

/// The load's warnings: the geometry report's and the reader's, without repeats.
QStringList geometryWarnings(const LoadedData& data);

class GeometryReportPanel : public QDockWidget {
    Q_OBJECT
public:
    explicit GeometryReportPanel(QWidget* parent = nullptr);

    /// Shows a report; nullptr clears the panel. hidePatient: paths named after the patient are
    /// redacted (redactPatient, PatientInfo.h).
    void setData(const LoadedData* loaded, bool hidePatient = false);

private:
    QTreeWidget* m_tree = nullptr;
};

}  // namespace isolab::app
