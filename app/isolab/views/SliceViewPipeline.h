#pragma once
/// @file SliceViewPipeline.h
/// @brief Internal to the SliceView*.cpp files: the view's VTK pipeline and state (SliceView::Pipeline),
/// its line layers and the text style of its labels.

#include <QPointF>
#include <QString>

#include <QVTKOpenGLNativeWidget.h>
#include <vtkActor.h>
#include <vtkCoordinate.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageActor.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "core/SliceNavigation.h"
#include "SliceOverlay.h"
#include "SliceLabels.h"
#include "SliceView.h"

namespace isolab::app {

namespace detail {

/// Depths of the overlays above the image (the camera looks down −z from z = 1000).
constexpr double kContourZ = 1, kCrosshairZ = 2, kMeasurementZ = 3;

struct LineLayer {
    vtkNew<vtkPolyDataMapper> mapper;
    vtkNew<vtkActor> actor;
    void init(vtkRenderer* renderer, double r, double g, double b, double width) {
        actor->SetMapper(mapper);
        actor->GetProperty()->SetColor(r, g, b);
        actor->GetProperty()->SetLineWidth(static_cast<float>(width));
        actor->GetProperty()->LightingOff();
        actor->VisibilityOff();
        actor->PickableOff();
        renderer->AddActor(actor);
    }
};

inline void styleText(vtkTextActor* actor, int fontSize, double r, double g, double b) {
    auto* text = actor->GetTextProperty();
    text->SetFontSize(fontSize);
    text->SetColor(r, g, b);
    text->SetFontFamilyToArial();
    text->BoldOn();
    text->ShadowOn();
    actor->SetTextScaleModeToNone();
    actor->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
}

}  // namespace detail

struct SliceView::Pipeline {
    QVTKOpenGLNativeWidget* widget = nullptr;
    vtkNew<vtkGenericOpenGLRenderWindow> renderWindow;
    vtkNew<vtkRenderer> renderer;
    vtkNew<vtkImageActor> imageActor;
    vtkNew<vtkLookupTable> greyscale;
    std::array<vtkNew<vtkTextActor>, 4> edgeLabels;  // left, right, top, bottom
    vtkNew<vtkTextActor> captionActor;
    vtkNew<vtkTextActor> probeActor;
    vtkNew<vtkTextActor> infoActor;
    QString infoText;
    detail::LineLayer crosshairLines;
    std::vector<std::unique_ptr<detail::LineLayer>> contourLayers;
    detail::LineLayer measurementLines;
    std::vector<vtkSmartPointer<vtkTextActor>> measurementLabels;

    std::optional<volume::Volume> volume;
    std::optional<volume::SliceImage> slice;
    SliceOverlay overlay;
    SliceLabels labels;
    detail::LineLayer brushCircle;
    double brushRadiusMm = 5;
    std::optional<Vec3d> brushAt;  // the cursor on the slice (Paint and Erase tools)
    bool painting = false;
    SliceRange range;
    int index = 0;
    double window = 1, level = 0;
    double intensitySpan = 0;
    double imageWidthMm = 0, imageHeightMm = 0;
    bool imageValid = false;
    bool unitsHu = false;

    Vec3d crosshair;
    bool crosshairSet = false;
    std::vector<ContourSpec> contours;
    int contourPolylines = 0;
    std::vector<Measurement> measurements;
    int visibleMeasurements = 0;
    SliceTool tool = SliceTool::Navigate;
    std::vector<Vec3d> pendingPoints;

    double zoom = 1;
    double panX = 0, panY = 0;  // mm on the screen, y up

    bool oblique = false;
    double obliqueVertical = 0, obliqueHorizontal = 0;  // degrees

    // Mouse state.
    Qt::MouseButton dragButton = Qt::NoButton;
    bool rotating = false;
    std::array<double, 2> rotateStart{};
    QPointF pressPosition, lastPosition;
    bool dragged = false;
    WindowLevel dragStart;
    QString probeText;
};

}  // namespace isolab::app
