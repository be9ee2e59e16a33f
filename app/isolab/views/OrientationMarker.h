#pragma once
/// @file OrientationMarker.h
/// @brief The 3-D view's orientation marker: a cube lettered on all six faces in LPS (+x L, +y P,
/// +z S; each letter reads the right way round from outside its face, S and I with anterior up, as
/// an axial view from above or below is shown) and axes from its centre towards L, P and S, drawn
/// in a corner of the view that follows its camera.

#include <vtkNew.h>

class vtkAnnotatedCubeActor;
class vtkAxesActor;
class vtkOrientationMarkerWidget;
class vtkPropAssembly;
class vtkRenderer;
class vtkRenderWindowInteractor;

namespace isolab::app {

class OrientationMarker {
public:
    OrientationMarker();
    ~OrientationMarker();
    OrientationMarker(const OrientationMarker&) = delete;
    OrientationMarker& operator=(const OrientationMarker&) = delete;

    /// Shows the marker in the lower-left corner of @p scene's window, following its camera.
    void attach(vtkRenderWindowInteractor* interactor, vtkRenderer* scene);
    void detach();
    /// Before each render of @p scene: the corner at least kMinimumPixels square (a fixed share
    /// of a small view is too small to read), and an axis caption hidden while its axis points
    /// along the line of sight (it would sit on the face letter that names that direction).
    void update(vtkRenderer* scene);

    static constexpr int kMinimumPixels = 170;
    static constexpr double kShare = 0.3;  ///< of the view's smaller side, when that is larger

private:
    vtkNew<vtkAnnotatedCubeActor> m_cube;
    vtkNew<vtkAxesActor> m_axes;
    vtkNew<vtkPropAssembly> m_assembly;
    vtkNew<vtkOrientationMarkerWidget> m_widget;
    bool m_attached = false;
};

}  // namespace isolab::app
