#pragma once
/// @file SliceView.h
/// @brief One patient-plane slice of the document's volume (axial, coronal or sagittal), in true
/// physical proportions and the radiological convention of SliceImage.h, with orientation labels at
/// the edges and "axial 57/120  z = 12.5 mm" in the corner. Mouse wheel, PageUp/PageDown and the
/// arrow keys step one voxel along the axis. VTK stays in the .cpp.

#include <QImage>
#include <QWidget>

#include <memory>

#include "isolab/volume/SliceImage.h"

namespace isolab::app {

class SliceView : public QWidget {
    Q_OBJECT
public:
    explicit SliceView(volume::SliceAxis axis, QWidget* parent = nullptr);
    ~SliceView() override;

    volume::SliceAxis axis() const { return m_axis; }

    /// Shows a volume (copied: voxels are shared) at its centre slice; nullptr clears the view.
    void setVolume(const volume::Volume* volume, double window, double level);
    void setWindowLevel(double window, double level);

    int sliceIndex() const;
    int sliceCount() const;
    void setSliceIndex(int index);
    void stepSlice(int delta);
    /// The corner caption as shown ("axial 57/120  z = 12.5 mm"), empty without a volume.
    QString caption() const;

    /// Renders now and returns the view's pixels (the OpenGL framebuffer, not QWidget::grab).
    QImage grabImage();
    /// The OpenGL child that shows the slice (for placing grabImage() in a window capture).
    QWidget* renderWidget() const;
    void render();

signals:
    void sliceChanged(int index);

protected:
    bool eventFilter(QObject* watched, QEvent* event) override;

private:
    void updateSlice();
    void fitCamera();

    struct Pipeline;
    volume::SliceAxis m_axis;
    std::unique_ptr<Pipeline> m_pipeline;
};

}  // namespace isolab::app
