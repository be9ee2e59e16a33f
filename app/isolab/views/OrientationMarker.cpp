#include "OrientationMarker.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <vtkAnnotatedCubeActor.h>
#include <vtkAxesActor.h>
#include <vtkCamera.h>
#include <vtkCaptionActor2D.h>
#include <vtkOrientationMarkerWidget.h>
#include <vtkPropAssembly.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTextProperty.h>

namespace isolab::app {

OrientationMarker::OrientationMarker() {
    // LPS: +x left, +y posterior, +z superior.
    m_cube->SetXPlusFaceText("L");
    m_cube->SetXMinusFaceText("R");
    m_cube->SetYPlusFaceText("P");
    m_cube->SetYMinusFaceText("A");
    m_cube->SetZPlusFaceText("S");
    m_cube->SetZMinusFaceText("I");
    // VTK letters the z faces for +y up; an axial view from above or below has anterior (-y) up.
    m_cube->SetZFaceTextRotation(90);
    m_cube->SetFaceTextScale(0.6);
    m_cube->GetCubeProperty()->SetColor(0.25, 0.35, 0.55);
    m_cube->GetTextEdgesProperty()->SetColor(0.9, 0.9, 0.9);
    m_cube->GetXPlusFaceProperty()->SetColor(1.0, 0.45, 0.45);
    m_cube->GetXMinusFaceProperty()->SetColor(1.0, 0.45, 0.45);
    m_cube->GetYPlusFaceProperty()->SetColor(0.5, 1.0, 0.5);
    m_cube->GetYMinusFaceProperty()->SetColor(0.5, 1.0, 0.5);
    m_cube->GetZPlusFaceProperty()->SetColor(0.55, 0.7, 1.0);
    m_cube->GetZMinusFaceProperty()->SetColor(0.55, 0.7, 1.0);

    // Axes from the cube's centre towards +L, +P, +S, so a view straight at one face still shows
    // where the other directions are.
    m_axes->SetXAxisLabelText("L");
    m_axes->SetYAxisLabelText("P");
    m_axes->SetZAxisLabelText("S");
    m_axes->SetTotalLength(1.5, 1.5, 1.5);
    m_axes->SetShaftTypeToCylinder();
    m_axes->SetCylinderRadius(0.03);
    m_axes->SetConeRadius(0.12);
    for (auto* caption : {m_axes->GetXAxisCaptionActor2D(), m_axes->GetYAxisCaptionActor2D(), m_axes->GetZAxisCaptionActor2D()}) {
        caption->GetCaptionTextProperty()->SetFontSize(16);
        caption->GetCaptionTextProperty()->BoldOn();
        caption->GetCaptionTextProperty()->ShadowOn();
        caption->GetCaptionTextProperty()->ItalicOff();
    }
    m_assembly->AddPart(m_cube);
    m_assembly->AddPart(m_axes);
}

OrientationMarker::~OrientationMarker() { detach(); }

void OrientationMarker::attach(vtkRenderWindowInteractor* interactor, vtkRenderer* scene) {
    m_widget->SetOrientationMarker(m_assembly);
    m_widget->SetInteractor(interactor);
    m_widget->SetDefaultRenderer(scene);
    m_widget->SetViewport(0.0, 0.0, kShare, kShare);
    m_widget->SetEnabled(1);
    m_widget->InteractiveOff();
    m_attached = true;
}

void OrientationMarker::detach() {
    if (m_attached) m_widget->SetEnabled(0);
    m_attached = false;
}

void OrientationMarker::update(vtkRenderer* scene) {
    if (!m_attached) return;
    if (vtkRenderWindow* window = scene->GetRenderWindow()) {
        const int* size = window->GetSize();
        if (size[0] > 0 && size[1] > 0) {
            const double side = std::max<double>(kMinimumPixels, kShare * std::min(size[0], size[1]));
            const double fx = std::min(0.5, side / size[0]), fy = std::min(0.5, side / size[1]);
            double* now = m_widget->GetViewport();
            if (std::abs(now[2] - fx) > 1e-9 || std::abs(now[3] - fy) > 1e-9) m_widget->SetViewport(0.0, 0.0, fx, fy);
        }
    }
    double direction[3];
    scene->GetActiveCamera()->GetDirectionOfProjection(direction);
    const std::array<vtkCaptionActor2D*, 3> captions{m_axes->GetXAxisCaptionActor2D(), m_axes->GetYAxisCaptionActor2D(),
                                                     m_axes->GetZAxisCaptionActor2D()};
    for (int axis = 0; axis < 3; ++axis) {
        const bool alongSight = std::abs(direction[axis]) > std::cos(25.0 * 3.14159265358979323846 / 180.0);
        // vtkAxesActor draws its captions whatever their visibility: hide by opacity.
        captions[static_cast<std::size_t>(axis)]->GetCaptionTextProperty()->SetOpacity(alongSight ? 0.0 : 1.0);
    }
}

}  // namespace isolab::app
