#pragma once
/// @file SurfaceView.h
/// @brief The 3-D view: isosurfaces in patient LPS mm, Phong-lit, with an L/P/S orientation cube,
/// seen from the patient's front (anterior) with superior up. VTK stays in the .cpp.

#include <QImage>
#include <QWidget>

#include <memory>

#include <vector>

#include "../core/ViewerState.h"
#include "isolab/geom/TriangleMesh.h"

namespace isolab::app {

class SurfaceView : public QWidget {
    Q_OBJECT
public:
    explicit SurfaceView(QWidget* parent = nullptr);
    ~SurfaceView() override;

    /// Shows a mesh (copied into VTK); nullptr or an empty mesh clears the view.
    void setSurface(const geom::TriangleMesh* mesh);
    /// Shows the layers (each its colour and opacity; hidden ones and those without a mesh are not
    /// drawn). A layer whose mesh pointer is unchanged is not copied again. The camera is reset when
    /// the first surface appears, unless setCamera() was called since the last reset.
    void setSurfaces(const std::vector<SurfaceLayer>& layers);
    /// Anterior view (camera on the -P side looking towards +P), S up, the surface filling the view.
    void resetCamera();
    CameraState camera() const;
    void setCamera(const CameraState& camera);
    /// Number of surfaces drawn.
    int visibleSurfaceCount() const;

    QImage grabImage();
    QWidget* renderWidget() const;
    void render();

private:
    struct Pipeline;
    std::unique_ptr<Pipeline> m_pipeline;
};

}  // namespace isolab::app
