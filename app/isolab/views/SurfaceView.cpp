#include "SurfaceView.h"

#include <QVBoxLayout>

#include <algorithm>

#include <QVTKOpenGLNativeWidget.h>
#include <vtkActor.h>
#include <vtkPolyData.h>
#include <vtkAnnotatedCubeActor.h>
#include <vtkAxesActor.h>
#include <vtkCaptionActor2D.h>
#include <vtkCamera.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkNew.h>
#include <vtkOrientationMarkerWidget.h>
#include <vtkPolyDataMapper.h>
#include <vtkPropAssembly.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkTextProperty.h>
#include <vtkSmartPointer.h>

#include <map>

#include "vtk/VtkAdaptors.h"

namespace isolab::app {

struct SurfaceView::Pipeline {
    QVTKOpenGLNativeWidget* widget = nullptr;
    vtkNew<vtkGenericOpenGLRenderWindow> renderWindow;
    vtkNew<vtkRenderer> renderer;
    vtkNew<vtkPolyDataMapper> mapper;
    vtkNew<vtkActor> actor;
    vtkNew<vtkAnnotatedCubeActor> cube;
    vtkNew<vtkAxesActor> axes;
    vtkNew<vtkPropAssembly> orientation;
    vtkNew<vtkOrientationMarkerWidget> marker;
    struct Layer {
        vtkSmartPointer<vtkActor> actor;
        const geom::TriangleMesh* mesh = nullptr;
        std::shared_ptr<const geom::TriangleMesh> keep;
    };
    std::map<int, Layer> layers;
    std::map<int, vtkSmartPointer<vtkActor>> models;
    bool cameraLocked = false;
};

namespace {

void styleSurface(vtkActor* actor) {
    auto* property = actor->GetProperty();
    property->SetInterpolationToPhong();
    property->SetAmbient(0.1);
    property->SetDiffuse(0.8);
    property->SetSpecular(0.35);
    property->SetSpecularPower(30);
}

}  // namespace

SurfaceView::SurfaceView(QWidget* parent) : QWidget(parent), m_pipeline(std::make_unique<Pipeline>()) {
    auto& p = *m_pipeline;
    p.widget = new QVTKOpenGLNativeWidget(this);
    p.widget->setRenderWindow(p.renderWindow);
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(p.widget);
    setMinimumSize(160, 160);

    p.renderWindow->AddRenderer(p.renderer);
    p.renderer->GradientBackgroundOn();
    p.renderer->SetBackground(0.08, 0.09, 0.12);
    p.renderer->SetBackground2(0.30, 0.32, 0.38);

    p.mapper->ScalarVisibilityOff();
    p.actor->SetMapper(p.mapper);
    auto* property = p.actor->GetProperty();
    property->SetInterpolationToPhong();
    property->SetColor(0.93, 0.87, 0.76);  // bone
    property->SetAmbient(0.1);
    property->SetDiffuse(0.8);
    property->SetSpecular(0.35);
    property->SetSpecularPower(30);
    p.actor->VisibilityOff();
    p.renderer->AddActor(p.actor);

    // LPS: +x left, +y posterior, +z superior.
    p.cube->SetXPlusFaceText("L");
    p.cube->SetXMinusFaceText("R");
    p.cube->SetYPlusFaceText("P");
    p.cube->SetYMinusFaceText("A");
    p.cube->SetZPlusFaceText("S");
    p.cube->SetZMinusFaceText("I");
    p.cube->SetFaceTextScale(0.6);
    p.cube->GetCubeProperty()->SetColor(0.25, 0.35, 0.55);
    p.cube->GetTextEdgesProperty()->SetColor(0.9, 0.9, 0.9);
    p.cube->GetXPlusFaceProperty()->SetColor(1.0, 0.45, 0.45);
    p.cube->GetXMinusFaceProperty()->SetColor(1.0, 0.45, 0.45);
    p.cube->GetYPlusFaceProperty()->SetColor(0.5, 1.0, 0.5);
    p.cube->GetYMinusFaceProperty()->SetColor(0.5, 1.0, 0.5);
    p.cube->GetZPlusFaceProperty()->SetColor(0.55, 0.7, 1.0);
    p.cube->GetZMinusFaceProperty()->SetColor(0.55, 0.7, 1.0);

    // Axes from the cube's centre towards +L, +P, +S, so the front view shows more than the A face.
    p.axes->SetXAxisLabelText("L");
    p.axes->SetYAxisLabelText("P");
    p.axes->SetZAxisLabelText("S");
    p.axes->SetTotalLength(1.5, 1.5, 1.5);
    p.axes->SetShaftTypeToCylinder();
    p.axes->SetCylinderRadius(0.03);
    p.axes->SetConeRadius(0.12);
    for (auto* caption : {p.axes->GetXAxisCaptionActor2D(), p.axes->GetYAxisCaptionActor2D(), p.axes->GetZAxisCaptionActor2D()}) {
        caption->GetCaptionTextProperty()->SetFontSize(16);
        caption->GetCaptionTextProperty()->BoldOn();
        caption->GetCaptionTextProperty()->ShadowOn();
        caption->GetCaptionTextProperty()->ItalicOff();
    }
    p.orientation->AddPart(p.cube);
    p.orientation->AddPart(p.axes);

    vtkNew<vtkInteractorStyleTrackballCamera> style;
    if (auto* interactor = p.renderWindow->GetInteractor()) {
        interactor->SetInteractorStyle(style);
        p.marker->SetOrientationMarker(p.orientation);
        p.marker->SetInteractor(interactor);
        p.marker->SetDefaultRenderer(p.renderer);
        p.marker->SetViewport(0.0, 0.0, 0.3, 0.3);
        p.marker->SetEnabled(1);
        p.marker->InteractiveOff();
    }
    resetCamera();
}

SurfaceView::~SurfaceView() {
    m_pipeline->marker->SetEnabled(0);
}

void SurfaceView::setSurface(const geom::TriangleMesh* mesh) {
    auto& p = *m_pipeline;
    const bool hadSurface = p.actor->GetVisibility() != 0;
    if (!mesh || mesh->triangles.empty()) {
        p.actor->VisibilityOff();
        render();
        return;
    }
    p.mapper->SetInputData(polyDataFromMesh(*mesh));
    p.actor->VisibilityOn();
    if (!hadSurface && !p.cameraLocked) resetCamera();
    p.renderer->ResetCameraClippingRange();  // a camera set before the geometry (a session) must not clip it away
    render();
}

void SurfaceView::setSurfaces(const std::vector<SurfaceLayer>& layers) {
    auto& p = *m_pipeline;
    const bool hadSurface = visibleSurfaceCount() > 0;
    p.actor->VisibilityOff();
    std::map<int, Pipeline::Layer> next;
    for (const auto& layer : layers) {
        auto it = p.layers.find(layer.id);
        Pipeline::Layer entry;
        if (it != p.layers.end()) {
            entry = it->second;
            p.layers.erase(it);
        } else {
            entry.actor = vtkSmartPointer<vtkActor>::New();
            auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
            mapper->ScalarVisibilityOff();
            entry.actor->SetMapper(mapper);
            styleSurface(entry.actor);
            p.renderer->AddActor(entry.actor);
        }
        if (entry.mesh != layer.mesh.get()) {
            entry.mesh = layer.mesh.get();
            entry.keep = layer.mesh;
            if (layer.mesh) entry.actor->GetMapper()->SetInputDataObject(polyDataFromMesh(*layer.mesh));
        }
        auto* property = entry.actor->GetProperty();
        property->SetColor(layer.colour[0], layer.colour[1], layer.colour[2]);
        property->SetOpacity(layer.opacity);
        entry.actor->SetVisibility(layer.visible && layer.mesh && !layer.mesh->triangles.empty());
        next[layer.id] = entry;
    }
    for (auto& [id, old] : p.layers) p.renderer->RemoveActor(old.actor);
    p.layers = std::move(next);
    if (!hadSurface && visibleSurfaceCount() > 0 && !p.cameraLocked) resetCamera();
    p.renderer->ResetCameraClippingRange();  // a camera set before the geometry (a session) must not clip it away
    render();
}

void SurfaceView::setModelMesh(int id, const geom::TriangleMesh& mesh, std::array<double, 3> colour) {
    auto& p = *m_pipeline;
    const bool wasEmpty = visibleSurfaceCount() == 0 && p.models.empty();
    auto& actor = p.models[id];
    if (!actor) {
        actor = vtkSmartPointer<vtkActor>::New();
        auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
        mapper->ScalarVisibilityOff();
        actor->SetMapper(mapper);
        styleSurface(actor);
        p.renderer->AddActor(actor);
    }
    actor->GetMapper()->SetInputDataObject(polyDataFromMesh(mesh));
    actor->GetProperty()->SetColor(colour[0], colour[1], colour[2]);
    actor->SetVisibility(!mesh.triangles.empty());
    if (wasEmpty && !p.cameraLocked) resetCamera();
    p.renderer->ResetCameraClippingRange();
    render();
}

void SurfaceView::removeModelMesh(int id) {
    auto& p = *m_pipeline;
    auto it = p.models.find(id);
    if (it == p.models.end()) return;
    p.renderer->RemoveActor(it->second);
    p.models.erase(it);
    render();
}

std::vector<int> SurfaceView::modelIds() const {
    std::vector<int> ids;
    for (const auto& [id, actor] : m_pipeline->models) ids.push_back(id);
    return ids;
}

long long SurfaceView::modelTriangleCount(int id) const {
    auto it = m_pipeline->models.find(id);
    if (it == m_pipeline->models.end()) return -1;
    auto* polyData = vtkPolyData::SafeDownCast(it->second->GetMapper()->GetInputDataObject(0, 0));
    return polyData ? static_cast<long long>(polyData->GetNumberOfPolys()) : 0;
}

std::optional<std::array<double, 6>> SurfaceView::modelBounds(int id) const {
    auto it = m_pipeline->models.find(id);
    if (it == m_pipeline->models.end()) return std::nullopt;
    auto* polyData = vtkPolyData::SafeDownCast(it->second->GetMapper()->GetInputDataObject(0, 0));
    if (!polyData) return std::nullopt;
    std::array<double, 6> b{};
    polyData->GetBounds(b.data());
    return b;
}

int SurfaceView::visibleSurfaceCount() const {
    int n = m_pipeline->actor->GetVisibility() ? 1 : 0;
    for (const auto& [id, layer] : m_pipeline->layers) n += layer.actor->GetVisibility() ? 1 : 0;
    return n;
}

CameraState SurfaceView::camera() const {
    auto* camera = m_pipeline->renderer->GetActiveCamera();
    CameraState c;
    double v[3];
    camera->GetPosition(v);
    c.position = {v[0], v[1], v[2]};
    camera->GetFocalPoint(v);
    c.focalPoint = {v[0], v[1], v[2]};
    camera->GetViewUp(v);
    c.viewUp = {v[0], v[1], v[2]};
    c.viewAngleDegrees = camera->GetViewAngle();
    c.parallelScale = camera->GetParallelScale();
    c.valid = true;
    return c;
}

void SurfaceView::setCamera(const CameraState& c) {
    if (!c.valid) return;
    auto& p = *m_pipeline;
    auto* camera = p.renderer->GetActiveCamera();
    camera->SetPosition(c.position.x, c.position.y, c.position.z);
    camera->SetFocalPoint(c.focalPoint.x, c.focalPoint.y, c.focalPoint.z);
    camera->SetViewUp(c.viewUp.x, c.viewUp.y, c.viewUp.z);
    camera->SetViewAngle(c.viewAngleDegrees);
    camera->SetParallelScale(c.parallelScale);
    p.renderer->ResetCameraClippingRange();
    p.cameraLocked = true;
    render();
}

void SurfaceView::resetCamera() {
    auto& p = *m_pipeline;
    p.cameraLocked = false;
    auto* camera = p.renderer->GetActiveCamera();
    double bounds[6] = {-1, 1, -1, 1, -1, 1};
    if (p.actor->GetVisibility()) p.actor->GetBounds(bounds);
    bool first = !p.actor->GetVisibility();
    std::vector<vtkActor*> shown;
    for (const auto& [id, layer] : p.layers) shown.push_back(layer.actor);
    for (const auto& [id, model] : p.models) shown.push_back(model);
    for (vtkActor* actor : shown) {
        if (!actor->GetVisibility()) continue;
        double b[6];
        actor->GetBounds(b);
        for (int i = 0; i < 3; ++i) {
            bounds[2 * i] = first ? b[2 * i] : std::min(bounds[2 * i], b[2 * i]);
            bounds[2 * i + 1] = first ? b[2 * i + 1] : std::max(bounds[2 * i + 1], b[2 * i + 1]);
        }
        first = false;
    }
    const double centre[3] = {0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]), 0.5 * (bounds[4] + bounds[5])};
    // From the front: the camera is anterior (-P, i.e. -y in LPS) of the centre, superior (+z) up.
    camera->SetFocalPoint(centre);
    camera->SetPosition(centre[0], centre[1] - 1, centre[2]);
    camera->SetViewUp(0, 0, 1);
    p.renderer->ResetCamera(bounds);
    p.renderer->ResetCameraClippingRange();
}

void SurfaceView::render() {
    auto& p = *m_pipeline;
    if (p.widget->isVisible()) p.renderWindow->Render();
    else p.widget->update();
}

QImage SurfaceView::grabImage() {
    m_pipeline->renderWindow->Render();
    return m_pipeline->widget->grabFramebuffer();
}

QWidget* SurfaceView::renderWidget() const { return m_pipeline->widget; }

}  // namespace isolab::app
