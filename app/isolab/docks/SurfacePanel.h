#pragma once
/// @file SurfacePanel.h
/// @brief Dock listing the isosurfaces: level by slider and spinbox (live), colour, opacity,
/// visibility, smoothing (Taubin iterations) and decimation (fraction kept) as isolab-cli's
/// `iso --smooth N --decimate F`, add (at a level or a CT preset), remove, export. It only asks; MainWindow computes
/// off the GUI thread and commits through the undo stack.

#include <QDockWidget>

#include <array>
#include <vector>

#include "core/ViewerState.h"

class QDoubleSpinBox;
class QSpinBox;
class QListWidget;
class QPushButton;
class QSlider;
class QCheckBox;
class QToolButton;

namespace isolab::app {

class SurfacePanel : public QDockWidget {
    Q_OBJECT
public:
    explicit SurfacePanel(QWidget* parent = nullptr);

    /// Shows the layers; dataMin/dataMax set the slider's range. The controls are not overwritten
    /// while the user drags the slider.
    void setSurfaces(const std::vector<SurfaceLayer>& layers, double dataMin, double dataMax, bool ct);
    int selectedId() const { return m_selectedId; }
    void select(int id);

    QSlider* levelSlider() const { return m_slider; }
    QDoubleSpinBox* levelBox() const { return m_levelBox; }
    QCheckBox* smoothBox() const { return m_smooth; }
    QSpinBox* smoothIterationsBox() const { return m_smoothIterations; }
    QCheckBox* decimateBox() const { return m_decimate; }
    QCheckBox* largestBox() const { return m_largest; }
    QDoubleSpinBox* decimateFractionBox() const { return m_decimateFraction; }
    /// The smoothing and decimation the controls show.
    SurfacePostProcessing postProcessing() const;

signals:
    void levelRequested(int id, double level);
    /// Smoothing or decimation of a layer changed (re-extracted off the GUI thread, one undo step).
    void postProcessRequested(int id, isolab::app::SurfacePostProcessing post);
    void appearanceRequested(int id, std::array<double, 3> colour, double opacity, bool visible);
    void addRequested(QString name, double level, std::array<double, 3> colour, double opacity);
    void removeRequested(int id);
    void exportRequested(int id);

private:
    void showSelected();
    double levelOfSlider(int value) const;
    int sliderOfLevel(double level) const;
    const SurfaceLayer* selected() const;

    std::vector<SurfaceLayer> m_layers;
    double m_min = 0, m_max = 1;
    bool m_ct = false;
    int m_selectedId = 0;
    QListWidget* m_list = nullptr;
    QSlider* m_slider = nullptr;
    QDoubleSpinBox* m_levelBox = nullptr;
    QPushButton* m_colourButton = nullptr;
    QSlider* m_opacity = nullptr;
    QCheckBox* m_visible = nullptr;
    QCheckBox* m_smooth = nullptr;
    QSpinBox* m_smoothIterations = nullptr;
    QCheckBox* m_decimate = nullptr;
    QCheckBox* m_largest = nullptr;
    QDoubleSpinBox* m_decimateFraction = nullptr;
    QToolButton* m_addButton = nullptr;
    QPushButton* m_removeButton = nullptr;
    QPushButton* m_exportButton = nullptr;
};

}  // namespace isolab::app
