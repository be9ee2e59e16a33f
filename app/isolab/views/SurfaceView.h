#pragma once
/// @file SurfaceView.h
/// @brief The 3-D view: isosurfaces in patient LPS mm, Phong-lit, with an L/P/S orientation cube,
/// seen from the patient's front (anterior) with superior up. VTK stays in the .cpp.

#include <QImage>
#include <QWidget>

#include <array>
#include <optional>
#include <memory>
#include <vector>

#include "core/SplineEditing.h"
#include "core/ViewerState.h"
#include "views/VolumeRendering.h"
#include "isolab/geom/TriangleMesh.h"

namespace isolab::app {

class SurfaceView : public QWidget {
    Q_OBJECT
public:
    explicit SurfaceView(QWidget* parent = nullptr);
    ~SurfaceView() override;

    /// Shows a mesh (copied into VTK); nullptr or an empty mesh clears the view.
    void setSurface(const geom::TriangleMesh* mesh);
    /// Shows the layers (each its colour and opacity, or its mesh's vertex colours, unlit with
    /// bakedLighting, as setModelMesh draws them; hidden ones and those without a mesh are not
    /// drawn). A layer whose mesh pointer is unchanged is not copied again. The camera is reset when
    /// the first surface appears, unless setCamera() was called since the last reset.
    void setSurfaces(const std::vector<SurfaceLayer>& layers);
    /// Anterior view (camera on the -P side looking towards +P), S up, the surface filling the view.
    void resetCamera();
    CameraState camera() const;
    void setCamera(const CameraState& camera);
    /// Number of surfaces drawn.
    int visibleSurfaceCount() const;

    /// Shows a model mesh (a plugin's result, copied into VTK) under @p id, replacing the model
    /// already shown under that id. Models are drawn beside the isosurfaces; the camera is reset
    /// when the first thing appears in an empty view. A mesh with vertex colours is drawn in them
    /// (their sRGB encoding, interpolated across each triangle) instead of @p colour; with
    /// @p unlit as well (a mesh node's baked_lighting) it is drawn without lighting, so each
    /// vertex shows its colour as it is. @p unlit does nothing for a mesh without colours.
    /// @p opacity below 1 draws it translucent (a transparent material), depth-sorted with the rest.
    void setModelMesh(int id, const geom::TriangleMesh& mesh, std::array<double, 3> colour, bool unlit = false, double opacity = 1.0);
    /// Removes the model @p id (nothing when there is none).
    void removeModelMesh(int id);
    /// The models shown, by id.
    std::vector<int> modelIds() const;
    /// Triangles of the model @p id as drawn (VTK polygons), or -1 when it is not shown.
    long long modelTriangleCount(int id) const;
    /// Opacity of the model @p id as drawn, or -1 when it is not shown.
    double modelOpacity(int id) const;
    /// Bounds (xmin, xmax, ymin, ymax, zmin, zmax, LPS mm) of the model @p id as drawn; nullopt when
    /// it is not shown.
    std::optional<std::array<double, 6>> modelBounds(int id) const;

    /// Draws @p overlay (a curve's or surface's control net, knot points and curvature comb; the
    /// Spline dock's) on top of the scene, in its own layer, and makes its control points
    /// draggable: a left press within kPickTolerance pixels of one starts a drag in the plane
    /// through it parallel to the screen (the camera does not move), reported by the
    /// controlPoint* signals. An empty overlay removes it.
    void setEditOverlay(const splines::EditOverlay& overlay);
    const splines::EditOverlay& editOverlay() const;
    /// The control point of the overlay drawn nearest to @p widgetPos (logical pixels of
    /// renderWidget()), within @p tolerance pixels; -1 when none.
    int controlPointAt(QPointF widgetPos, double tolerance = kPickTolerance) const;
    /// The line of the overlay's polygon drawn nearest to @p widgetPos, within @p tolerance pixels
    /// of one of its segments; -1 when none.
    int overlayLineAt(QPointF widgetPos, double tolerance = kPickTolerance) const;
    /// Where @p world is drawn, in logical pixels of renderWidget().
    QPointF widgetPosition(const geom::Point3& world) const;
    /// The point under @p widgetPos at the screen depth of @p world (what a drag of a point at
    /// @p world to @p widgetPos means).
    geom::Point3 worldAtDepthOf(QPointF widgetPos, const geom::Point3& world) const;
    static constexpr double kPickTolerance = 8;
    /// The model drawn at @p widgetPos (the front-most), or -1 (background, an isosurface layer).
    int modelAt(QPointF widgetPos) const;

    /// Direct volume rendering (VolumeRendering.h) of @p volume in this view, on its patient
    /// geometry, composited by depth with the surfaces and models; null removes it. The camera is
    /// reset when it is the first thing shown. Fails (nothing shown) when a gapped series cannot be
    /// resampled.
    Status setRenderedVolume(std::shared_ptr<const volume::Volume> volume);
    /// What the volume rendering shows (off until settings.enabled).
    void setVolumeRendering(const VolumeRenderingSettings& settings);
    VolumeRenderingStatus volumeRenderingStatus() const;
    /// Interactive quality as while the camera moves (the trackball style's interaction events).
    void setVolumeInteracting(bool on);
    /// The volume rendering's crop box handles (VolumeRendering::setCropHandles): drags are
    /// reported by cropBoxDragged.
    void setCropHandles(bool on);
    bool cropHandlesShown() const;
    std::array<double, 6> cropHandlesBounds() const;

    QImage grabImage();
    QWidget* renderWidget() const;
    void render();

signals:
    void controlPointPressed(int index);
    /// During a drag: the point's new position, scene coordinates (mm).
    void controlPointDragged(int index, double x, double y, double z);
    /// The drag ended at this position.
    void controlPointReleased(int index, double x, double y, double z);
    /// A press near line @p index of the overlay's polygon (overlays that pick lines).
    void overlayLinePressed(int index);
    /// A left click (press and release without moving) on the model @p id (setModelMesh's id).
    void modelClicked(int id);
    /// The crop box's handles were dragged: its LPS bounds, @p final on release.
    void cropBoxDragged(const std::array<double, 6>& boundsMm, bool final);

protected:
    bool eventFilter(QObject* watched, QEvent* event) override;

private:
    /// Before each render: the orientation marker follows the view, the edit overlay the camera.
    void syncOverlayCamera() const;
    struct Pipeline;
    std::unique_ptr<Pipeline> m_pipeline;
};

}  // namespace isolab::app
