#include "SurfaceView.h"

#include <QPointer>

#include <QMouseEvent>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

#include <QVTKOpenGLNativeWidget.h>
#include <vtkActor.h>
#include <vtkCellData.h>
#include <vtkPolyData.h>
#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkPoints.h>
#include <vtkUnsignedCharArray.h>
#include <vtkPointData.h>
#include <vtkCamera.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkNew.h>
#include <vtkPolyDataMapper.h>
#include <vtkPropPicker.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>

#include <map>
#include <optional>

#include "OrientationMarker.h"
#include "vtk/VtkAdaptors.h"

namespace isolab::app {

struct SurfaceView::Pipeline {
    QVTKOpenGLNativeWidget* widget = nullptr;
    vtkNew<vtkGenericOpenGLRenderWindow> renderWindow;
    vtkNew<vtkRenderer> renderer;
    vtkNew<vtkPolyDataMapper> mapper;
    vtkNew<vtkActor> actor;
    OrientationMarker marker;
    struct Layer {
        vtkSmartPointer<vtkActor> actor;
        const geom::TriangleMesh* mesh = nullptr;
        std::shared_ptr<const geom::TriangleMesh> keep;
    };
    std::map<int, Layer> layers;
    std::map<int, vtkSmartPointer<vtkActor>> models;
    bool cameraLocked = false;

    // The edit overlay: its own renderer in a layer above the scene, with a copy of the scene's
    // camera made before each render (so its clipping range is its own).
    vtkNew<vtkRenderer> overlayRenderer;
    vtkNew<vtkActor> overlayLines, overlayPoints, overlayKnots;
    vtkNew<vtkCallbackCommand> cameraCopy;
    splines::EditOverlay overlay;
    int dragging = -1;
    std::optional<QPointF> pressedAt;  ///< a left press the camera got, to tell a click from a turn
    geom::Point3 dragStart;
    std::unique_ptr<VolumeRendering> volume;  ///< last: destroyed before the renderer it draws in
};

namespace {

/// Poly data of line strips (each at least two points) with one RGB colour per strip.
vtkSmartPointer<vtkPolyData> linesData(const std::vector<std::pair<std::vector<geom::Point3>, std::array<unsigned char, 3>>>& strips) {
    auto points = vtkSmartPointer<vtkPoints>::New();
    auto lines = vtkSmartPointer<vtkCellArray>::New();
    auto colours = vtkSmartPointer<vtkUnsignedCharArray>::New();
    colours->SetNumberOfComponents(3);
    for (const auto& [strip, colour] : strips) {
        if (strip.size() < 2) continue;
        lines->InsertNextCell(static_cast<vtkIdType>(strip.size()));
        for (const auto& q : strip) lines->InsertCellPoint(points->InsertNextPoint(q.x, q.y, q.z));
        colours->InsertNextTypedTuple(colour.data());
    }
    auto data = vtkSmartPointer<vtkPolyData>::New();
    data->SetPoints(points);
    data->SetLines(lines);
    data->GetCellData()->SetScalars(colours);
    return data;
}

/// Poly data of vertices with one RGB colour each.
vtkSmartPointer<vtkPolyData> pointsData(const std::vector<std::pair<geom::Point3, std::array<unsigned char, 3>>>& dots) {
    auto points = vtkSmartPointer<vtkPoints>::New();
    auto verts = vtkSmartPointer<vtkCellArray>::New();
    auto colours = vtkSmartPointer<vtkUnsignedCharArray>::New();
    colours->SetNumberOfComponents(3);
    for (const auto& [q, colour] : dots) {
        const vtkIdType id = points->InsertNextPoint(q.x, q.y, q.z);
        verts->InsertNextCell(1, &id);
        colours->InsertNextTypedTuple(colour.data());
    }
    auto data = vtkSmartPointer<vtkPolyData>::New();
    data->SetPoints(points);
    data->SetVerts(verts);
    data->GetPointData()->SetScalars(colours);
    return data;
}

void styleSurface(vtkActor* actor) {
    auto* property = actor->GetProperty();
    property->SetInterpolationToPhong();
    property->SetAmbient(0.1);
    property->SetDiffuse(0.8);
    property->SetSpecular(0.35);
    property->SetSpecularPower(30);
}

/// How a surface actor shows @p mesh (the input of its mapper, polyDataFromMesh): in @p colour,
/// lit; or, when the mesh has vertex colours, in those, the point scalars' sRGB bytes as they are,
/// interpolated across each triangle (VTK takes them for the ambient and diffuse colours), and
/// with @p unlit (baked lighting: the colours are the final radiance) without lighting at all.
void styleColours(vtkActor* actor, const geom::TriangleMesh& mesh, const std::array<double, 3>& colour, bool unlit) {
    auto* mapper = actor->GetMapper();
    const bool coloured = mesh.hasColours();
    mapper->SetScalarVisibility(coloured);
    if (coloured) {
        mapper->SetColorModeToDirectScalars();
        mapper->SetScalarModeToUsePointData();
    }
    auto* property = actor->GetProperty();
    const bool baked = coloured && unlit;
    styleSurface(actor);
    property->SetLighting(!baked);
    if (baked) {
        property->SetInterpolationToGouraud();
        property->SetAmbient(1);
        property->SetDiffuse(0);
        property->SetSpecular(0);
    }
    // SetColor sets the specular colour too: a coloured mesh's highlight is white, not @p colour.
    if (coloured) property->SetColor(1, 1, 1);
    else property->SetColor(colour[0], colour[1], colour[2]);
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

    vtkNew<vtkInteractorStyleTrackballCamera> style;
    if (auto* interactor = p.renderWindow->GetInteractor()) {
        interactor->SetInteractorStyle(style);
        p.marker.attach(interactor, p.renderer);
    }

    // The overlay layer (the orientation marker has layer 1).
    p.renderWindow->SetNumberOfLayers(3);
    p.overlayRenderer->SetLayer(2);
    p.overlayRenderer->InteractiveOff();
    p.renderWindow->AddRenderer(p.overlayRenderer);
    for (vtkActor* actor : {p.overlayLines.Get(), p.overlayPoints.Get(), p.overlayKnots.Get()}) {
        vtkNew<vtkPolyDataMapper> mapper;
        mapper->SetScalarModeToDefault();
        actor->SetMapper(mapper);
        actor->GetProperty()->SetLighting(false);
        actor->VisibilityOff();
        p.overlayRenderer->AddActor(actor);
    }
    p.overlayLines->GetProperty()->SetLineWidth(1.5);
    p.overlayPoints->GetProperty()->SetPointSize(11);
    p.overlayPoints->GetProperty()->SetRenderPointsAsSpheres(true);
    p.overlayKnots->GetProperty()->SetPointSize(7);
    p.overlayKnots->GetProperty()->SetRenderPointsAsSpheres(true);
    p.cameraCopy->SetClientData(this);
    p.cameraCopy->SetCallback([](vtkObject*, unsigned long, void* self, void*) { static_cast<SurfaceView*>(self)->syncOverlayCamera(); });
    p.renderer->AddObserver(vtkCommand::StartEvent, p.cameraCopy);
    p.widget->installEventFilter(this);
    p.volume = std::make_unique<VolumeRendering>(p.renderer, p.renderWindow->GetInteractor());
    resetCamera();
}

void SurfaceView::syncOverlayCamera() const {
    auto& p = *m_pipeline;
    p.marker.update(p.renderer);
    if (p.overlay.empty()) return;
    vtkCamera* own = p.overlayRenderer->GetActiveCamera();
    own->DeepCopy(p.renderer->GetActiveCamera());
    p.overlayRenderer->ResetCameraClippingRange();
}

void SurfaceView::setEditOverlay(const splines::EditOverlay& overlay) {
    auto& p = *m_pipeline;
    p.overlay = overlay;
    const bool shown = !overlay.empty();
    p.overlayLines->SetVisibility(shown);
    p.overlayPoints->SetVisibility(shown);
    p.overlayKnots->SetVisibility(shown && !overlay.knotPoints.empty());
    if (!shown) {
        p.dragging = -1;
        render();
        return;
    }
    using Rgb = std::array<unsigned char, 3>;
    constexpr Rgb kNet{235, 200, 60}, kComb{220, 90, 220}, kHighlight{255, 60, 60}, kPoint{250, 225, 90}, kSelected{255, 70, 50}, kJoin{80, 220, 255}, kKnot{90, 230, 120};
    std::vector<std::pair<std::vector<geom::Point3>, Rgb>> strips;
    for (const auto& line : overlay.polygon) strips.push_back({line, kNet});
    for (const auto& tooth : overlay.comb) strips.push_back({{tooth[0], tooth[1]}, kComb});
    strips.push_back({overlay.combOutline, kComb});
    for (const auto& line : overlay.highlighted) strips.push_back({line, kHighlight});
    p.overlayLines->GetMapper()->SetInputDataObject(linesData(strips));
    std::vector<std::pair<geom::Point3, Rgb>> dots;
    for (std::size_t i = 0; i < overlay.controlPoints.size(); ++i) {
        const auto& q = overlay.controlPoints[i];
        const bool join = std::find(overlay.joinPoints.begin(), overlay.joinPoints.end(), q) != overlay.joinPoints.end();
        dots.push_back({q, static_cast<int>(i) == overlay.selected ? kSelected : (join ? kJoin : kPoint)});
    }
    p.overlayPoints->GetMapper()->SetInputDataObject(pointsData(dots));
    std::vector<std::pair<geom::Point3, Rgb>> knots;
    for (const auto& q : overlay.knotPoints) knots.push_back({q, kKnot});
    p.overlayKnots->GetMapper()->SetInputDataObject(pointsData(knots));
    render();
}

const splines::EditOverlay& SurfaceView::editOverlay() const { return m_pipeline->overlay; }

namespace {
/// @p world in display coordinates of @p r (physical pixels from the bottom left, and depth).
std::array<double, 3> displayOf(vtkRenderer* r, const geom::Point3& world) {
    r->SetWorldPoint(world.x, world.y, world.z, 1);
    r->WorldToDisplay();
    std::array<double, 3> d{};
    r->GetDisplayPoint(d.data());
    return d;
}
}  // namespace

QPointF SurfaceView::widgetPosition(const geom::Point3& world) const {
    auto& p = *m_pipeline;
    syncOverlayCamera();
    const auto d = displayOf(p.overlay.empty() ? p.renderer.Get() : p.overlayRenderer.Get(), world);
    const double ratio = p.widget->devicePixelRatioF();
    const int* size = p.renderWindow->GetSize();
    return {d[0] / ratio, (size[1] - d[1]) / ratio};
}

geom::Point3 SurfaceView::worldAtDepthOf(QPointF widgetPos, const geom::Point3& world) const {
    auto& p = *m_pipeline;
    syncOverlayCamera();
    vtkRenderer* r = p.overlay.empty() ? p.renderer.Get() : p.overlayRenderer.Get();
    const auto d = displayOf(r, world);
    const double ratio = p.widget->devicePixelRatioF();
    const int* size = p.renderWindow->GetSize();
    r->SetDisplayPoint(widgetPos.x() * ratio, size[1] - widgetPos.y() * ratio, d[2]);
    r->DisplayToWorld();
    double w[4];
    r->GetWorldPoint(w);
    if (w[3] != 0 && w[3] != 1)
        for (int i = 0; i < 3; ++i) w[i] /= w[3];
    return {w[0], w[1], w[2]};
}

int SurfaceView::overlayLineAt(QPointF widgetPos, double tolerance) const {
    const auto& lines = m_pipeline->overlay.polygon;
    int best = -1;
    double bestDistance = tolerance;
    for (std::size_t i = 0; i < lines.size(); ++i) {
        for (std::size_t k = 0; k + 1 < lines[i].size(); ++k) {
            const QPointF a = widgetPosition(lines[i][k]), b = widgetPosition(lines[i][k + 1]);
            const QPointF ab = b - a, ap = widgetPos - a;
            const double len2 = QPointF::dotProduct(ab, ab);
            const double t = len2 > 0 ? std::clamp(QPointF::dotProduct(ap, ab) / len2, 0.0, 1.0) : 0.0;
            const QPointF nearest = a + ab * t;
            const double d = std::hypot(widgetPos.x() - nearest.x(), widgetPos.y() - nearest.y());
            if (d <= bestDistance) {
                bestDistance = d;
                best = static_cast<int>(i);
            }
        }
    }
    return best;
}

int SurfaceView::controlPointAt(QPointF widgetPos, double tolerance) const {
    const auto& points = m_pipeline->overlay.controlPoints;
    int best = -1;
    double bestDistance = tolerance;
    for (std::size_t i = 0; i < points.size(); ++i) {
        const QPointF at = widgetPosition(points[i]);
        const double d = std::hypot(at.x() - widgetPos.x(), at.y() - widgetPos.y());
        if (d <= bestDistance) {
            bestDistance = d;
            best = static_cast<int>(i);
        }
    }
    return best;
}

int SurfaceView::modelAt(QPointF widgetPos) const {
    auto& p = *m_pipeline;
    vtkNew<vtkPropPicker> picker;
    const double ratio = p.widget->devicePixelRatioF();
    const int* size = p.renderWindow->GetSize();
    if (!picker->Pick(widgetPos.x() * ratio, size[1] - widgetPos.y() * ratio, 0, p.renderer)) return -1;
    vtkActor* actor = picker->GetActor();
    for (const auto& [id, model] : p.models)
        if (model.Get() == actor) return id;
    return -1;
}

bool SurfaceView::eventFilter(QObject* watched, QEvent* event) {
    auto& p = *m_pipeline;
    if (watched != p.widget) return QWidget::eventFilter(watched, event);
    const auto type = event->type();
    if (type != QEvent::MouseButtonPress && type != QEvent::MouseMove && type != QEvent::MouseButtonRelease)
        return QWidget::eventFilter(watched, event);
    auto* mouse = static_cast<QMouseEvent*>(event);
    // A click on a model (not a turn of the camera) selects it; the camera still gets the events.
    if (type == QEvent::MouseButtonPress && mouse->button() == Qt::LeftButton) p.pressedAt = mouse->localPos();
    if (type == QEvent::MouseButtonRelease && mouse->button() == Qt::LeftButton && p.pressedAt && p.dragging < 0) {
        const QPointF moved = mouse->localPos() - *p.pressedAt;
        p.pressedAt.reset();
        if (std::hypot(moved.x(), moved.y()) < 3)
            if (const int id = modelAt(mouse->localPos()); id >= 0) emit modelClicked(id);
    }
    if (p.overlay.empty()) return false;
    if (type == QEvent::MouseButtonPress) {
        if (mouse->button() != Qt::LeftButton || mouse->modifiers() != Qt::NoModifier) return false;
        const int index = controlPointAt(mouse->localPos());
        if (index < 0) {
            const int line = p.overlay.pickLines ? overlayLineAt(mouse->localPos()) : -1;
            if (line < 0) return false;  // the camera's
            p.pressedAt.reset();  // the overlay's click, not a model's
            emit overlayLinePressed(line);
            return true;
        }
        p.pressedAt.reset();
        if (!p.overlay.dragPoints) {
            emit controlPointPressed(index);
            return true;
        }
        p.dragging = index;
        p.dragStart = p.overlay.controlPoints[static_cast<std::size_t>(index)];
        emit controlPointPressed(index);
        return true;
    }
    if (p.dragging < 0) return false;
    const geom::Point3 at = worldAtDepthOf(mouse->localPos(), p.dragStart);
    const int index = p.dragging;
    if (type == QEvent::MouseMove) {
        emit controlPointDragged(index, at.x, at.y, at.z);
        return true;
    }
    if (mouse->button() != Qt::LeftButton) return true;
    p.dragging = -1;
    emit controlPointReleased(index, at.x, at.y, at.z);
    return true;
}

SurfaceView::~SurfaceView() {
    m_pipeline->marker.detach();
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
        if (layer.mesh) styleColours(entry.actor, *layer.mesh, layer.colour, layer.bakedLighting);
        entry.actor->GetProperty()->SetOpacity(layer.opacity);
        entry.actor->SetVisibility(layer.visible && layer.mesh && !layer.mesh->triangles.empty());
        next[layer.id] = entry;
    }
    for (auto& [id, old] : p.layers) p.renderer->RemoveActor(old.actor);
    p.layers = std::move(next);
    if (!hadSurface && visibleSurfaceCount() > 0 && !p.cameraLocked) resetCamera();
    p.renderer->ResetCameraClippingRange();  // a camera set before the geometry (a session) must not clip it away
    render();
}

void SurfaceView::setModelMesh(int id, const geom::TriangleMesh& mesh, std::array<double, 3> colour, bool unlit, double opacity) {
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
    styleColours(actor, mesh, colour, unlit);
    actor->GetProperty()->SetOpacity(std::clamp(opacity, 0.0, 1.0));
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

double SurfaceView::modelOpacity(int id) const {
    auto it = m_pipeline->models.find(id);
    return it == m_pipeline->models.end() ? -1.0 : it->second->GetProperty()->GetOpacity();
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
    if (p.volume && p.volume->status().shown) {
        const auto b = p.volume->status().boundsMm;
        for (int i = 0; i < 3; ++i) {
            bounds[2 * i] = first ? b[2 * i] : std::min(bounds[2 * i], b[2 * i]);
            bounds[2 * i + 1] = first ? b[2 * i + 1] : std::max(bounds[2 * i + 1], b[2 * i + 1]);
        }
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

Status SurfaceView::setRenderedVolume(std::shared_ptr<const volume::Volume> volume) {
    auto& p = *m_pipeline;
    const bool wasEmpty = visibleSurfaceCount() == 0 && p.models.empty() && !p.volume->status().shown;
    auto ok = p.volume->setVolume(std::move(volume));
    if (wasEmpty && p.volume->status().shown && !p.cameraLocked) resetCamera();
    p.renderer->ResetCameraClippingRange();
    render();
    return ok;
}

void SurfaceView::setVolumeRendering(const VolumeRenderingSettings& settings) {
    auto& p = *m_pipeline;
    const bool wasEmpty = visibleSurfaceCount() == 0 && p.models.empty() && !p.volume->status().shown;
    p.volume->setSettings(settings);
    if (wasEmpty && p.volume->status().shown && !p.cameraLocked) resetCamera();
    p.renderer->ResetCameraClippingRange();
    render();
}

VolumeRenderingStatus SurfaceView::volumeRenderingStatus() const { return m_pipeline->volume->status(); }

void SurfaceView::setVolumeInteracting(bool on) { m_pipeline->volume->setInteracting(on); }

void SurfaceView::setCropHandles(bool on) {
    QPointer<SurfaceView> self(this);
    m_pipeline->volume->setCropHandles(on, [self](const std::array<double, 6>& bounds, bool final) {
        if (self) emit self->cropBoxDragged(bounds, final);
    });
    render();
}

bool SurfaceView::cropHandlesShown() const { return m_pipeline->volume->cropHandlesShown(); }

std::array<double, 6> SurfaceView::cropHandlesBounds() const { return m_pipeline->volume->cropHandlesBounds(); }

QImage SurfaceView::grabImage() {
    m_pipeline->renderWindow->Render();
    return m_pipeline->widget->grabFramebuffer();
}

QWidget* SurfaceView::renderWidget() const { return m_pipeline->widget; }

}  // namespace isolab::app
