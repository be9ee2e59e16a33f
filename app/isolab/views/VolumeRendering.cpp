#include "VolumeRendering.h"

#include <vtkActor.h>
#include <vtkActorCollection.h>
#include <vtkBoxRepresentation.h>
#include <vtkBoxWidget2.h>
#include <vtkCallbackCommand.h>
#include <vtkColorTransferFunction.h>
#include <vtkCommand.h>
#include <vtkImageData.h>
#include <vtkInteractorObserver.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPlane.h>
#include <vtkPlaneCollection.h>
#include <vtkPoints.h>
#include <vtkProperty.h>
#include <vtkPolyData.h>
#include <vtkRenderWindow.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkSmartVolumeMapper.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

#include <algorithm>
#include <cmath>

#include "vtk/VtkVolumeAdaptor.h"

namespace isolab::app {

namespace {
/// vtkOpenGLGPUVolumeRayCastMapper's clipping planes (its shader's in_clippingPlanes[49]).
constexpr int kMaximumPlanes = 8;
}  // namespace

struct VolumeRendering::Pipeline {
    vtkRenderer* renderer = nullptr;
    vtkSmartPointer<vtkInteractorObserver> style;
    vtkNew<vtkVolume> volume;
    vtkNew<vtkSmartVolumeMapper> mapper;
    vtkNew<vtkVolumeProperty> property;
    vtkNew<vtkColorTransferFunction> colour;
    vtkNew<vtkPiecewiseFunction> opacity;
    vtkNew<vtkPiecewiseFunction> gradient;
    vtkNew<vtkPlaneCollection> planes;
    vtkNew<vtkCallbackCommand> interaction;
    // The crop box's handles (setCropHandles).
    vtkRenderWindowInteractor* interactor = nullptr;
    vtkSmartPointer<vtkBoxWidget2> box;
    vtkNew<vtkBoxRepresentation> boxShape;
    vtkNew<vtkCallbackCommand> boxMoved;
    bool handles = false, dragging = false;
    CropEdited cropEdited;
    std::string planeWarning;  ///< clip planes over the ray caster's limit (status().error)
    unsigned long startTag = 0, endTag = 0;
    std::shared_ptr<const volume::Volume> pending;  ///< set, not yet converted (converted once first shown)
    std::optional<VtkVolumeImage> image;
    std::string error;
    VolumeRenderingSettings settings;
    bool interacting = false;
    double fullSampleDistance = 1;
    bool depthPeelingBefore = false;
    vtkNew<vtkCallbackCommand> peeling;
    unsigned long peelingTag = 0;
};

VolumeRendering::VolumeRendering(vtkRenderer* renderer, vtkRenderWindowInteractor* interactor) : m_pipeline(std::make_unique<Pipeline>()) {
    auto& p = *m_pipeline;
    p.renderer = renderer;
    p.depthPeelingBefore = renderer->GetUseDepthPeeling() != 0;
    p.property->SetColor(p.colour);
    p.property->SetScalarOpacity(p.opacity);
    p.property->SetInterpolationTypeToLinear();
    p.volume->SetMapper(p.mapper);
    p.volume->SetProperty(p.property);
    p.volume->VisibilityOff();
    p.volume->PickableOff();
    p.mapper->SetRequestedRenderModeToDefault();  // GPU ray cast where supported, else the CPU ray caster
    // Still renders at full quality (the sample distance set, every pixel a ray). While the camera
    // moves (the interactor's DesiredUpdateRate, 15/s, at or above InteractiveUpdateRate) the GPU
    // mapper may trade pixels for time (vtkSmartVolumeMapper's InteractiveAdjustSampleDistances,
    // on with interactiveQuality), and setInteracting() lengthens the sample distance.
    p.mapper->AutoAdjustSampleDistancesOff();
    p.mapper->SetInteractiveUpdateRate(1.0);
    renderer->AddVolume(p.volume);
    // Before each render: translucent surfaces (a skin layer) and the volume in depth order.
    p.peeling->SetClientData(m_pipeline.get());
    p.peeling->SetCallback([](vtkObject*, unsigned long, void* data, void*) {
        auto& q = *static_cast<Pipeline*>(data);
        bool translucent = false;
        if (q.volume->GetVisibility()) {
            vtkActorCollection* actors = q.renderer->GetActors();
            vtkCollectionSimpleIterator it;
            actors->InitTraversal(it);
            while (vtkActor* actor = actors->GetNextActor(it))
                if (actor->GetVisibility() && actor->HasTranslucentPolygonalGeometry()) translucent = true;
        }
        // (Dual) depth peeling with the volume peeled too, only then: it renders the volume once per
        // peel. Otherwise the renderer as it was.
        q.renderer->SetUseDepthPeeling(translucent || q.depthPeelingBefore);
        q.renderer->SetUseDepthPeelingForVolumes(translucent);
        if (translucent) {
            if (auto* window = q.renderer->GetRenderWindow()) {
                window->SetAlphaBitPlanes(1);
                window->SetMultiSamples(0);
            }
            q.renderer->SetMaximumNumberOfPeels(8);
            q.renderer->SetOcclusionRatio(0);
        }
    });
    p.peelingTag = renderer->AddObserver(vtkCommand::StartEvent, p.peeling);
    p.interactor = interactor;
    if (interactor) {
        p.box = vtkSmartPointer<vtkBoxWidget2>::New();
        p.box->SetInteractor(interactor);
        p.box->SetCurrentRenderer(renderer);
        p.box->SetRepresentation(p.boxShape);
        p.box->RotationEnabledOff();  // the box stays axis-aligned in LPS, as the settings hold it
        p.boxShape->SetPlaceFactor(1.0);
        p.boxShape->OutlineCursorWiresOff();
        p.boxShape->GetOutlineProperty()->SetColor(1.0, 0.8, 0.2);
        p.boxMoved->SetClientData(this);
        p.boxMoved->SetCallback([](vtkObject*, unsigned long event, void* self, void*) {
            auto& q = *static_cast<VolumeRendering*>(self)->m_pipeline;
            const bool final = event == vtkCommand::EndInteractionEvent;
            q.dragging = !final;
            if (q.cropEdited) q.cropEdited(static_cast<VolumeRendering*>(self)->cropHandlesBounds(), final);
        });
        p.box->AddObserver(vtkCommand::InteractionEvent, p.boxMoved);
        p.box->AddObserver(vtkCommand::EndInteractionEvent, p.boxMoved);
    }
    if (interactor && interactor->GetInteractorStyle()) {
        p.style = interactor->GetInteractorStyle();
        p.interaction->SetClientData(this);
        p.interaction->SetCallback([](vtkObject*, unsigned long event, void* self, void*) {
            auto* rendering = static_cast<VolumeRendering*>(self);
            rendering->setInteracting(event == vtkCommand::StartInteractionEvent);
            if (event == vtkCommand::EndInteractionEvent && rendering->m_pipeline->volume->GetVisibility())
                if (auto* window = rendering->m_pipeline->renderer->GetRenderWindow()) window->Render();  // full quality again
        });
        p.startTag = p.style->AddObserver(vtkCommand::StartInteractionEvent, p.interaction);
        p.endTag = p.style->AddObserver(vtkCommand::EndInteractionEvent, p.interaction);
    }
}

VolumeRendering::~VolumeRendering() {
    auto& p = *m_pipeline;
    if (p.style) {
        p.style->RemoveObserver(p.startTag);
        p.style->RemoveObserver(p.endTag);
    }
    if (p.box) p.box->SetEnabled(0);
    p.renderer->RemoveObserver(p.peelingTag);
    p.renderer->RemoveVolume(p.volume);
}

Status VolumeRendering::setVolume(std::shared_ptr<const volume::Volume> volume) {
    auto& p = *m_pipeline;
    p.image.reset();
    p.error.clear();
    p.mapper->RemoveAllInputs();
    p.pending = std::move(volume);
    apply();
    if (!p.error.empty()) return Status::failure(p.error);
    return Ok{};
}

void VolumeRendering::setSettings(const VolumeRenderingSettings& settings) {
    m_pipeline->settings = settings;
    apply();
}

const VolumeRenderingSettings& VolumeRendering::settings() const { return m_pipeline->settings; }

void VolumeRendering::setInteracting(bool on) {
    auto& p = *m_pipeline;
    p.interacting = on && p.settings.interactiveQuality;
    p.mapper->SetSampleDistance(static_cast<float>(p.fullSampleDistance * (p.interacting ? p.settings.interactiveFactor : 1.0)));
}

void VolumeRendering::apply() {
    auto& p = *m_pipeline;
    const auto& s = p.settings;
    // The conversion (a resampling for a gapped series) waits until the rendering is first shown.
    if (s.enabled && p.pending) {
        auto image = vtkImageFromVolume(std::move(p.pending));
        p.pending.reset();
        if (image) {
            p.image = std::move(*image);
            p.mapper->SetInputData(p.image->image);
            p.volume->SetUserMatrix(p.image->patientFromImage);
        } else {
            p.error = image.errorText();
        }
    }
    p.volume->SetVisibility(s.enabled && p.image.has_value());
    p.colour->RemoveAllPoints();
    p.opacity->RemoveAllPoints();
    for (const auto& point : s.points) {
        p.colour->AddRGBPoint(point.value, point.colour[0], point.colour[1], point.colour[2]);
        p.opacity->AddPoint(point.value, point.opacity);
    }
    p.gradient->RemoveAllPoints();
    for (const auto& point : s.gradientOpacity) p.gradient->AddPoint(point.magnitude, point.opacity);
    if (s.gradientOpacity.empty()) {
        p.property->DisableGradientOpacityOn();
    } else {
        p.property->SetGradientOpacity(p.gradient);
        p.property->DisableGradientOpacityOff();
    }
    // Shading is a composite-mode effect; MIP and MinIP show the extreme value's colour as it is.
    p.property->SetShade(s.shading && s.mode == VolumeRenderMode::Composite);
    p.property->SetAmbient(s.ambient);
    p.property->SetDiffuse(s.diffuse);
    p.property->SetSpecular(s.specular);
    p.property->SetSpecularPower(s.specularPower);
    switch (s.mode) {
    case VolumeRenderMode::Composite: p.mapper->SetBlendModeToComposite(); break;
    case VolumeRenderMode::MaximumIntensity: p.mapper->SetBlendModeToMaximumIntensity(); break;
    case VolumeRenderMode::MinimumIntensity: p.mapper->SetBlendModeToMinimumIntensity(); break;
    }
    // The crop box and the clip planes, all in world (LPS mm) coordinates: the box as six planes so
    // that it is a box in the patient even when the grid is sheared.
    p.planes->RemoveAllItems();
    auto addPlane = [&](const std::array<double, 3>& origin, const std::array<double, 3>& normal) {
        vtkNew<vtkPlane> plane;
        plane->SetOrigin(origin[0], origin[1], origin[2]);
        plane->SetNormal(normal[0], normal[1], normal[2]);
        p.planes->AddItem(plane);
    };
    // Only the box's faces that cut the volume become planes: the GPU ray caster takes eight in all.
    std::array<double, 6> bounds{-1e300, 1e300, -1e300, 1e300, -1e300, 1e300};
    if (p.image) p.volume->GetBounds(bounds.data());
    if (s.cropping)
        for (int axis = 0; axis < 3; ++axis) {
            std::array<double, 3> low{0, 0, 0}, high{0, 0, 0}, up{0, 0, 0}, down{0, 0, 0};
            low[axis] = s.cropMm[2 * axis];
            high[axis] = s.cropMm[2 * axis + 1];
            up[axis] = 1;
            down[axis] = -1;
            if (low[axis] > bounds[2 * axis]) addPlane(low, up);
            if (high[axis] < bounds[2 * axis + 1]) addPlane(high, down);
        }
    std::size_t dropped = 0;
    for (const auto& plane : s.clipPlanes) {
        if (p.planes->GetNumberOfItems() < kMaximumPlanes) addPlane(plane.originMm, plane.normal);
        else ++dropped;
    }
    p.planeWarning = dropped == 0 ? std::string()
                                  : std::to_string(dropped) + " clip plane(s) not applied: the ray caster takes " +
                                        std::to_string(kMaximumPlanes) + " planes, crop box faces included";
    if (p.planes->GetNumberOfItems() > 0) p.mapper->SetClippingPlanes(p.planes);
    else p.mapper->RemoveAllClippingPlanes();

    p.mapper->SetInteractiveAdjustSampleDistances(s.interactiveQuality);
    double distance = s.sampleDistanceMm;
    if (!(distance > 0) && p.image) {
        const auto& spacing = p.image->voxels->geometry.spacingMm;
        distance = 0.5 * std::min({spacing[0], spacing[1], spacing[2]});
    }
    p.fullSampleDistance = distance > 0 ? distance : 1;
    setInteracting(p.interacting);
    placeCropHandles();
}

void VolumeRendering::setCropHandles(bool on, CropEdited edited) {
    auto& p = *m_pipeline;
    p.handles = on;
    p.cropEdited = std::move(edited);
    placeCropHandles();
}

bool VolumeRendering::cropHandlesShown() const { return m_pipeline->box && m_pipeline->box->GetEnabled() != 0; }

std::array<double, 6> VolumeRendering::cropHandlesBounds() const {
    // The hexahedron's corners (the handles lie outside the box's faces only as spheres).
    vtkNew<vtkPolyData> shape;
    m_pipeline->boxShape->GetPolyData(shape);
    std::array<double, 6> b{1e300, -1e300, 1e300, -1e300, 1e300, -1e300};
    for (vtkIdType i = 0; i < std::min<vtkIdType>(8, shape->GetNumberOfPoints()); ++i) {
        double x[3];
        shape->GetPoint(i, x);
        for (int a = 0; a < 3; ++a) {
            b[static_cast<std::size_t>(2 * a)] = std::min(b[static_cast<std::size_t>(2 * a)], x[a]);
            b[static_cast<std::size_t>(2 * a + 1)] = std::max(b[static_cast<std::size_t>(2 * a + 1)], x[a]);
        }
    }
    return b;
}

void VolumeRendering::placeCropHandles() {
    auto& p = *m_pipeline;
    if (!p.box) return;
    const bool show = p.handles && p.settings.enabled && p.settings.cropping && p.volume->GetVisibility();
    if (show && !p.dragging) {
        std::array<double, 6> b = p.settings.cropMm;
        p.boxShape->PlaceWidget(b.data());
    }
    if (show != (p.box->GetEnabled() != 0)) {
        if (!show) p.dragging = false;
        p.box->SetEnabled(show ? 1 : 0);
    }
}

VolumeRenderingStatus VolumeRendering::status() const {
    const auto& p = *m_pipeline;
    VolumeRenderingStatus s;
    s.hasVolume = p.image.has_value() || p.pending != nullptr;
    s.error = p.error.empty() ? p.planeWarning : p.error;
    s.shown = p.volume->GetVisibility() != 0;
    switch (p.mapper->GetLastUsedRenderMode()) {
    case vtkSmartVolumeMapper::GPURenderMode: s.mapper = "GPU ray cast"; break;
    case vtkSmartVolumeMapper::RayCastRenderMode: s.mapper = "CPU ray cast"; break;
    case vtkSmartVolumeMapper::OSPRayRenderMode: s.mapper = "OSPRay"; break;
    default: s.mapper = "none yet"; break;
    }
    if (p.image) {
        s.resampled = p.image->resampled;
        s.gridDescription = p.image->gridDescription;
        p.volume->GetBounds(s.boundsMm.data());
    }
    s.sampleDistanceMm = p.mapper->GetSampleDistance();
    s.interacting = p.interacting;
    return s;
}

vtkVolume* VolumeRendering::prop() const { return m_pipeline->volume; }

}  // namespace isolab::app
