#pragma once
/// @file SurfaceView.h
/// @brief The 3-D view: isosurfaces in patient LPS mm, Phong-lit, with an L/P/S orientation cube,
/// seen from the patient's front (anterior) with superior up. VTK stays in the .cpp.

#include <QImage>
#include <QWidget>

#include <memory>

#include "isolab/geom/TriangleMesh.h"

namespace isolab::app {

class SurfaceView : public QWidget {
    Q_OBJECT
public:
    explicit SurfaceView(QWidget* parent = nullptr);
    ~SurfaceView() override;

    /// Shows a mesh (copied into VTK); nullptr or an empty mesh clears the view.
    void setSurface(const geom::TriangleMesh* mesh);
    /// Anterior view (camera on the -P side looking towards +P), S up, the surface filling the view.
    void resetCamera();

    QImage grabImage();
    QWidget* renderWidget() const;
    void render();

private:
    struct Pipeline;
    std::unique_ptr<Pipeline> m_pipeline;
};

}  // namespace isolab::app
