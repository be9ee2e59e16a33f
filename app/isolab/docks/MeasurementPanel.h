#pragma once
/// @file MeasurementPanel.h
/// @brief Dock listing the measurements (distance in mm, angle in degrees), with Delete.

#include <QDockWidget>

#include <vector>

#include "core/ViewerState.h"

class QListWidget;
class QPushButton;

namespace isolab::app {

class MeasurementPanel : public QDockWidget {
    Q_OBJECT
public:
    explicit MeasurementPanel(QWidget* parent = nullptr);
    void setMeasurements(const std::vector<Measurement>& measurements);
    /// The rows as shown ("1  distance  23.41 mm").
    QStringList rows() const;

signals:
    void deleteRequested(int id);
    void toolRequested(int tool);  ///< 0 navigate, 1 distance, 2 angle

private:
    std::vector<Measurement> m_measurements;
    QListWidget* m_list = nullptr;
    QPushButton* m_delete = nullptr;
};

}  // namespace isolab::app
