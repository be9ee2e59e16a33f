#pragma once
/// @file DicomInfoPanel.h
/// @brief The "DICOM info" dock: patient, study and series of the loaded data (dicomInfoRows,
/// PatientInfo.h) and the "hide patient details" switch, which MainWindow remembers and applies
/// to the title, the overlays, sessions and screenshots too.

#include <QDockWidget>

class QCheckBox;
class QTreeWidget;

namespace isolab::app {

struct LoadedData;

class DicomInfoPanel : public QDockWidget {
    Q_OBJECT
public:
    explicit DicomInfoPanel(QWidget* parent = nullptr);

    /// Shows the data's tags (nullptr clears the panel) with the switch as given.
    void setData(const LoadedData* loaded, bool hidePatient);
    QCheckBox* hideBox() const { return m_hide; }
    /// Every field and value shown, one "group / field: value" per line (for tests and copying).
    QString shownText() const;

signals:
    void hidePatientToggled(bool hide);

private:
    QTreeWidget* m_tree = nullptr;
    QCheckBox* m_hide = nullptr;
};

}  // namespace isolab::app
