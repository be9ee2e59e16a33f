#include "SliceView.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QVBoxLayout>
#include <QWheelEvent>

#include <QVTKOpenGLNativeWidget.h>
#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCoordinate.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageActor.h>
#include <vtkImageMapper3D.h>
#include <vtkImageProperty.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "../core/SliceNavigation.h"
#include "SliceOverlay.h"
#include "../vtk/VtkAdaptors.h"
#include "isolab/volume/MarchingSquares.h"
#include "isolab/volume/SliceReslicer.h"

namespace isolab::app {

namespace {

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

}  // namespace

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
    LineLayer crosshairLines;
    std::vector<std::unique_ptr<LineLayer>> contourLayers;
    LineLayer measurementLines;
    std::vector<vtkSmartPointer<vtkTextActor>> measurementLabels;

    std::optional<volume::Volume> volume;
    std::optional<volume::SliceImage> slice;
    SliceOverlay overlay;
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

namespace {

void styleText(vtkTextActor* actor, int fontSize, double r, double g, double b) {
    auto* text = actor->GetTextProperty();
    text->SetFontSize(fontSize);
    text->SetColor(r, g, b);
    text->SetFontFamilyToArial();
    text->BoldOn();
    text->ShadowOn();
    actor->SetTextScaleModeToNone();
    actor->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
}

/// The orientation letter of an LPS direction: its largest component's ("L"/"R", "P"/"A", "S"/"I").
const char* directionLabel(const Vec3d& d) {
    const double ax = std::abs(d.x), ay = std::abs(d.y), az = std::abs(d.z);
    if (ax >= ay && ax >= az) return d.x > 0 ? "L" : "R";
    if (ay >= az) return d.y > 0 ? "P" : "A";
    return d.z > 0 ? "S" : "I";
}

double wrapDegrees(double a) {
    a = std::fmod(a, 360.0);
    if (a <= -180) a += 360;
    if (a > 180) a -= 360;
    return a;
}

}  // namespace

SliceView::SliceView(volume::SliceAxis axis, QWidget* parent)
    : QWidget(parent), m_axis(axis), m_pipeline(std::make_unique<Pipeline>()) {
    auto& p = *m_pipeline;
    p.widget = new QVTKOpenGLNativeWidget(this);
    p.widget->setRenderWindow(p.renderWindow);
    p.widget->setFocusPolicy(Qt::StrongFocus);
    p.widget->setMouseTracking(true);
    p.widget->installEventFilter(this);
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(p.widget);
    setMinimumSize(120, 120);

    p.renderWindow->AddRenderer(p.renderer);
    p.renderer->SetBackground(0, 0, 0);
    p.renderer->GetActiveCamera()->ParallelProjectionOn();

    // Greyscale ramp; the image property's window/level sets its range. NaN (outside the volume) is black.
    p.greyscale->SetNumberOfTableValues(256);
    p.greyscale->SetHueRange(0, 0);
    p.greyscale->SetSaturationRange(0, 0);
    p.greyscale->SetValueRange(0, 1);
    p.greyscale->SetAlphaRange(1, 1);
    p.greyscale->SetRampToLinear();
    p.greyscale->SetNanColor(0, 0, 0, 1);
    p.greyscale->Build();
    auto* property = p.imageActor->GetProperty();
    property->SetLookupTable(p.greyscale);
    property->UseLookupTableScalarRangeOff();
    property->SetInterpolationTypeToLinear();
    p.imageActor->VisibilityOff();
    p.renderer->AddViewProp(p.imageActor);
    p.overlay.init(p.renderer);

    p.crosshairLines.init(p.renderer, 0.25, 0.85, 1.0, 1.0);
    p.measurementLines.init(p.renderer, 1.0, 0.85, 0.2, 2.0);

    // Edge labels: left, right, top, bottom.
    const std::array<std::array<double, 2>, 4> positions{{{0.015, 0.5}, {0.985, 0.5}, {0.5, 0.985}, {0.5, 0.015}}};
    const auto labels = volume::sliceAxisLabels(axis);
    for (std::size_t e = 0; e < 4; ++e) {
        auto* actor = p.edgeLabels[e].GetPointer();
        styleText(actor, 18, 1.0, 0.85, 0.25);
        actor->SetInput(labels[e]);
        actor->SetPosition(positions[e][0], positions[e][1]);
        auto* text = actor->GetTextProperty();
        text->SetJustification(e == 0 ? VTK_TEXT_LEFT : (e == 1 ? VTK_TEXT_RIGHT : VTK_TEXT_CENTERED));
        text->SetVerticalJustification(e == 2 ? VTK_TEXT_TOP : (e == 3 ? VTK_TEXT_BOTTOM : VTK_TEXT_CENTERED));
        actor->VisibilityOff();
        p.renderer->AddViewProp(actor);
    }
    styleText(p.captionActor, 14, 0.85, 0.9, 1.0);
    p.captionActor->GetTextProperty()->BoldOff();
    p.captionActor->GetTextProperty()->SetVerticalJustificationToTop();
    p.captionActor->SetPosition(0.015, 0.95);
    p.captionActor->VisibilityOff();
    p.renderer->AddViewProp(p.captionActor);
    styleText(p.probeActor, 13, 0.8, 1.0, 0.8);
    p.probeActor->GetTextProperty()->BoldOff();
    p.probeActor->GetTextProperty()->SetVerticalJustificationToBottom();
    p.probeActor->SetPosition(0.015, 0.06);
    p.probeActor->VisibilityOff();
    p.renderer->AddViewProp(p.probeActor);
    styleText(p.infoActor, 13, 0.85, 0.9, 1.0);
    p.infoActor->GetTextProperty()->BoldOff();
    p.infoActor->GetTextProperty()->SetJustificationToRight();
    p.infoActor->GetTextProperty()->SetVerticalJustificationToTop();
    p.infoActor->SetPosition(0.985, 0.95);
    p.infoActor->VisibilityOff();
    p.renderer->AddViewProp(p.infoActor);
    // No VTK interactor style: every mouse event is handled in eventFilter.
    if (auto* interactor = p.renderWindow->GetInteractor()) interactor->SetInteractorStyle(nullptr);
}

SliceView::~SliceView() = default;

void SliceView::setVolume(const volume::Volume* vol, double window, double level, double intensitySpan) {
    auto& p = *m_pipeline;
    p.window = window;
    p.level = level;
    p.intensitySpan = intensitySpan;
    p.pendingPoints.clear();
    p.probeText.clear();
    p.probeActor->VisibilityOff();
    if (!vol || vol->empty()) {
        p.volume.reset();
        p.slice.reset();
        p.imageValid = false;
        p.imageActor->VisibilityOff();
        for (auto& label : p.edgeLabels) label->VisibilityOff();
        p.captionActor->VisibilityOff();
        p.crosshairSet = false;
        updateOverlays();
        render();
        return;
    }
    p.volume = *vol;
    p.range = sliceRange(*p.volume, m_axis);
    p.index = p.range.centreIndex();
    p.imageValid = false;
    p.zoom = 1;
    p.panX = p.panY = 0;
    updateSlice();
    fitCamera();
    render();
    emit sliceChanged(p.index);
}

void SliceView::setWindowLevel(double window, double level) {
    auto& p = *m_pipeline;
    p.window = window;
    p.level = level;
    p.imageActor->GetProperty()->SetColorWindow(window);
    p.imageActor->GetProperty()->SetColorLevel(level);
    render();
}

WindowLevel SliceView::windowLevel() const { return {m_pipeline->window, m_pipeline->level}; }

int SliceView::sliceIndex() const { return m_pipeline->index; }
int SliceView::sliceCount() const { return m_pipeline->volume ? m_pipeline->range.count : 0; }
const volume::SliceImage* SliceView::slice() const { return m_pipeline->slice ? &*m_pipeline->slice : nullptr; }

void SliceView::setSliceIndex(int index) {
    auto& p = *m_pipeline;
    if (!p.volume) return;
    const int clamped = std::clamp(index, 0, p.range.count - 1);
    if (clamped == p.index && p.imageValid) return;
    p.index = clamped;
    updateSlice();
    render();
    emit sliceChanged(p.index);
}

void SliceView::stepSlice(int delta) {
    auto& p = *m_pipeline;
    if (!p.oblique || !p.slice) {
        setSliceIndex(p.index + delta);
        return;
    }
    // The oblique plane moves along its normal by one finest-spacing step, taking the crosshair along.
    const auto& s = *p.slice;
    const Vec3d normal = geom::cross(s.rightMm, s.downMm);
    const Vec3d centre = s.patientAt(0.5 * (s.width - 1), 0.5 * (s.height - 1));
    const Vec3d moved = centre + normal * (delta * p.range.stepMm);
    setCrosshair(moved);
    emit crosshairRequested(moved);
}

void SliceView::setInfoText(const QString& text) {
    auto& p = *m_pipeline;
    p.infoText = text;
    p.infoActor->SetInput(text.toUtf8().constData());
    p.infoActor->SetVisibility(!text.isEmpty());
    render();
}

QString SliceView::infoText() const { return m_pipeline->infoText; }

QString SliceView::caption() const {
    const auto& p = *m_pipeline;
    if (!p.volume) return {};
    if (p.oblique && p.slice) {
        const auto& s = *p.slice;
        return QString::fromStdString(
            obliqueCaption(p.obliqueVertical, p.obliqueHorizontal, s.patientAt(0.5 * (s.width - 1), 0.5 * (s.height - 1))));
    }
    return QString::fromStdString(sliceCaption(m_axis, p.range, p.index));
}

void SliceView::updateSlice() {
    auto& p = *m_pipeline;
    if (!p.volume) return;
    if (p.oblique) {
        updateObliqueSlice();
        return;
    }
    const auto labels = volume::sliceAxisLabels(m_axis);
    for (std::size_t e = 0; e < 4; ++e) p.edgeLabels[e]->SetInput(labels[e]);
    auto slice = volume::resliceFast(*p.volume, m_axis, p.range.positionMm(p.index));
    if (!slice || slice->width <= 0 || slice->height <= 0) {
        p.imageValid = false;
        p.slice.reset();
        p.imageActor->VisibilityOff();
        p.captionActor->SetInput(slice ? "empty slice" : slice.errorText().c_str());
        p.captionActor->VisibilityOn();
        updateOverlays();
        return;
    }
    const bool sizeChanged = !p.imageValid || std::abs(p.imageWidthMm - slice->width * slice->pixelSizeMm) > 1e-9 ||
                             std::abs(p.imageHeightMm - slice->height * slice->pixelSizeMm) > 1e-9;
    p.imageWidthMm = slice->width * slice->pixelSizeMm;
    p.imageHeightMm = slice->height * slice->pixelSizeMm;
    p.imageActor->GetMapper()->SetInputData(imageDataFromSlice(*slice));
    auto* property = p.imageActor->GetProperty();
    property->SetLookupTable(slice->rgb.empty() ? p.greyscale.GetPointer() : nullptr);
    p.slice = std::move(*slice);
    property->SetColorWindow(p.window);
    property->SetColorLevel(p.level);
    p.imageActor->VisibilityOn();
    p.imageValid = true;
    // An image without a place in the patient has no orientation to label.
    for (auto& label : p.edgeLabels) label->SetVisibility(p.volume->report.placedInPatientSpace);
    p.captionActor->SetInput(sliceCaption(m_axis, p.range, p.index).c_str());
    p.captionActor->VisibilityOn();
    updateOverlays();
    if (sizeChanged) fitCamera();
}

void SliceView::updateObliqueSlice() {
    auto& p = *m_pipeline;
    const auto& g = p.volume->geometry;
    const auto d = p.volume->dims();
    const Vec3d centre = p.crosshairSet ? p.crosshair
                                        : g.patientFromVoxel(0.5 * double(d[0] - 1), 0.5 * double(d[1] - 1), 0.5 * double(d[2] - 1));
    const ObliquePlane plane = obliquePlane(m_axis, p.obliqueVertical, p.obliqueHorizontal);
    // Square pixels of the finest spacing, over the volume's diagonal, so that any turn fits.
    const auto& sp = g.spacingMm;
    const double pixelMm = std::min({sp[0], sp[1], sp[2]});
    const double diagonalMm = geom::norm(Vec3d{double(d[0]) * sp[0], double(d[1]) * sp[1], double(d[2]) * sp[2]});
    // Odd, so that the centre pixel lies on the crosshair.
    const int size = std::clamp(static_cast<int>(std::ceil(diagonalMm / pixelMm)) + 1, 16, 1024) | 1;
    const double sizedPixelMm = std::max(pixelMm, diagonalMm / (size - 1));
    auto slice = volume::resliceOblique(*p.volume, centre, plane.rightMm, plane.downMm, sizedPixelMm, size, size);
    if (!slice) {
        p.imageValid = false;
        p.slice.reset();
        p.imageActor->VisibilityOff();
        p.captionActor->SetInput(slice.errorText().c_str());
        p.captionActor->VisibilityOn();
        updateOverlays();
        return;
    }
    const bool sizeChanged = !p.imageValid || std::abs(p.imageWidthMm - slice->width * slice->pixelSizeMm) > 1e-9;
    p.imageWidthMm = slice->width * slice->pixelSizeMm;
    p.imageHeightMm = slice->height * slice->pixelSizeMm;
    p.imageActor->GetMapper()->SetInputData(imageDataFromSlice(*slice));
    p.imageActor->GetProperty()->SetLookupTable(slice->rgb.empty() ? p.greyscale.GetPointer() : nullptr);
    p.slice = std::move(*slice);
    p.imageActor->GetProperty()->SetColorWindow(p.window);
    p.imageActor->GetProperty()->SetColorLevel(p.level);
    p.imageActor->VisibilityOn();
    p.imageValid = true;
    const std::array<Vec3d, 4> edges{-plane.rightMm, plane.rightMm, -plane.downMm, plane.downMm};
    for (std::size_t e = 0; e < 4; ++e) {
        p.edgeLabels[e]->SetInput(directionLabel(edges[e]));
        p.edgeLabels[e]->SetVisibility(p.volume->report.placedInPatientSpace);
    }
    p.captionActor->SetInput(obliqueCaption(p.obliqueVertical, p.obliqueHorizontal, centre).c_str());
    p.captionActor->VisibilityOn();
    updateOverlays();
    if (sizeChanged) fitCamera();
}

void SliceView::setOblique(bool on) {
    auto& p = *m_pipeline;
    if (p.oblique == on) return;
    p.oblique = on;
    p.pendingPoints.clear();
    if (!p.volume) return;
    if (!on && p.crosshairSet) p.index = p.range.indexOf(geom::dot(p.crosshair, volume::sliceAxisNormal(m_axis)));
    p.imageValid = false;
    updateSlice();
    fitCamera();
    render();
}

bool SliceView::isOblique() const { return m_pipeline->oblique; }

void SliceView::setObliqueAngles(double aboutVerticalDegrees, double aboutHorizontalDegrees) {
    auto& p = *m_pipeline;
    p.obliqueVertical = wrapDegrees(aboutVerticalDegrees);
    p.obliqueHorizontal = wrapDegrees(aboutHorizontalDegrees);
    if (!p.oblique || !p.volume) return;
    updateSlice();
    render();
}

std::array<double, 2> SliceView::obliqueAngles() const { return {m_pipeline->obliqueVertical, m_pipeline->obliqueHorizontal}; }

void SliceView::rotateOblique(double dVerticalDegrees, double dHorizontalDegrees) {
    auto& p = *m_pipeline;
    setObliqueAngles(p.obliqueVertical + dVerticalDegrees, p.obliqueHorizontal + dHorizontalDegrees);
    emit obliqueAnglesChanged(p.obliqueVertical, p.obliqueHorizontal);
}

std::array<double, 2> SliceView::worldOfPixel(double x, double y) const {
    const auto& s = *m_pipeline->slice;
    return {x * s.pixelSizeMm, (s.height - 1 - y) * s.pixelSizeMm};
}

void SliceView::setOverlay(const volume::Volume* overlay, double maxValue, const QString& units) {
    m_pipeline->overlay.setVolume(overlay, maxValue, units);
    updateOverlays();
    render();
}

void SliceView::setOverlayVisible(bool visible) {
    m_pipeline->overlay.setVisible(visible);
    updateOverlays();
    render();
}

bool SliceView::overlayShown() const {
    const auto& p = *m_pipeline;
    return p.overlay.hasVolume() && p.overlay.isVisible() && p.overlay.sampled() != nullptr && p.imageValid;
}

double SliceView::overlayValueAt(int x, int y) const { return m_pipeline->overlay.valueAt(x, y); }

void SliceView::updateOverlays() {
    auto& p = *m_pipeline;
    p.overlay.update(p.slice && p.imageValid ? &*p.slice : nullptr);
    updateCrosshairLines();
    updateContours();
    updateMeasurementGeometry();
}

void SliceView::updateCrosshairLines() {
    auto& p = *m_pipeline;
    if (!p.slice || !p.crosshairSet) {
        p.crosshairLines.actor->VisibilityOff();
        return;
    }
    const auto& s = *p.slice;
    const Vec3d d = p.crosshair - s.originMm;
    const double u = geom::dot(d, s.rightMm) / s.pixelSizeMm, v = geom::dot(d, s.downMm) / s.pixelSizeMm;
    const auto c = worldOfPixel(u, v);
    const double x0 = -0.5 * s.pixelSizeMm, x1 = (s.width - 0.5) * s.pixelSizeMm;
    const double y0 = -0.5 * s.pixelSizeMm, y1 = (s.height - 0.5) * s.pixelSizeMm;
    p.crosshairLines.mapper->SetInputData(polyDataFromPolylines({{{x0, c[1], kCrosshairZ}, {x1, c[1], kCrosshairZ}},
                                                                 {{c[0], y0, kCrosshairZ}, {c[0], y1, kCrosshairZ}}}));
    p.crosshairLines.actor->VisibilityOn();
}

void SliceView::updateContours() {
    auto& p = *m_pipeline;
    p.contourPolylines = 0;
    while (p.contourLayers.size() < p.contours.size()) {
        p.contourLayers.push_back(std::make_unique<LineLayer>());
        p.contourLayers.back()->init(p.renderer, 1, 1, 0, 1.5);
    }
    for (std::size_t i = 0; i < p.contourLayers.size(); ++i) {
        auto& layer = *p.contourLayers[i];
        if (i >= p.contours.size() || !p.slice) {
            layer.actor->VisibilityOff();
            continue;
        }
        const auto& spec = p.contours[i];
        const auto contours = volume::marchingSquares(*p.slice, spec.level, spec.saddle);
        std::vector<std::vector<std::array<double, 3>>> lines;
        lines.reserve(contours.polylines.size());
        for (const auto& polyline : contours.polylines) {
            auto& line = lines.emplace_back();
            line.reserve(polyline.size());
            for (const auto& q : polyline) {
                const auto w = worldOfPixel(q[0], q[1]);
                line.push_back({w[0], w[1], kContourZ});
            }
        }
        p.contourPolylines += static_cast<int>(lines.size());
        layer.mapper->SetInputData(polyDataFromPolylines(lines));
        layer.actor->GetProperty()->SetColor(spec.colour[0], spec.colour[1], spec.colour[2]);
        layer.actor->SetVisibility(!lines.empty());
    }
}

void SliceView::updateMeasurementGeometry() {
    auto& p = *m_pipeline;
    for (auto& label : p.measurementLabels) p.renderer->RemoveViewProp(label);
    p.measurementLabels.clear();
    p.visibleMeasurements = 0;
    if (!p.slice) {
        p.measurementLines.actor->VisibilityOff();
        return;
    }
    const auto& s = *p.slice;
    const Vec3d normal = geom::cross(s.rightMm, s.downMm);
    const double tolerance = 0.5 * p.range.stepMm + 1e-6;
    auto onPlane = [&](const Vec3d& q) { return std::abs(geom::dot(q - s.originMm, normal)) <= tolerance; };
    auto world = [&](const Vec3d& q) {
        const Vec3d d = q - s.originMm;
        const auto w = worldOfPixel(geom::dot(d, s.rightMm) / s.pixelSizeMm, geom::dot(d, s.downMm) / s.pixelSizeMm);
        return std::array<double, 3>{w[0], w[1], kMeasurementZ};
    };
    std::vector<std::vector<std::array<double, 3>>> lines;
    auto addLabel = [&](const std::array<double, 3>& at, const std::string& text) {
        auto label = vtkSmartPointer<vtkTextActor>::New();
        styleText(label, 14, 1.0, 0.9, 0.3);
        label->GetPositionCoordinate()->SetCoordinateSystemToWorld();
        label->GetPositionCoordinate()->SetValue(at[0], at[1], at[2]);
        label->SetInput(text.c_str());
        p.renderer->AddViewProp(label);
        p.measurementLabels.push_back(label);
    };
    for (const auto& m : p.measurements) {
        if (!std::all_of(m.pointsMm.begin(), m.pointsMm.end(), onPlane)) continue;
        ++p.visibleMeasurements;
        auto& line = lines.emplace_back();
        for (const auto& q : m.pointsMm) line.push_back(world(q));
        addLabel(line.back(), m.text());
    }
    if (!p.pendingPoints.empty()) {
        auto& line = lines.emplace_back();
        for (const auto& q : p.pendingPoints) line.push_back(world(q));
        if (line.size() == 1) {  // a single point: a small cross
            const double r = 3 * s.pixelSizeMm;
            const auto c = line[0];
            line = {{c[0] - r, c[1], c[2]}, {c[0] + r, c[1], c[2]}};
            lines.push_back({{c[0], c[1] - r, c[2]}, {c[0], c[1] + r, c[2]}});
        }
    }
    p.measurementLines.mapper->SetInputData(polyDataFromPolylines(lines));
    p.measurementLines.actor->SetVisibility(!lines.empty());
}

void SliceView::setCrosshair(const Vec3d& point) {
    auto& p = *m_pipeline;
    const bool moved = !p.crosshairSet || !(point == p.crosshair);
    p.crosshair = point;
    p.crosshairSet = true;
    if (!p.volume) return;
    if (p.oblique) {
        if (moved || !p.imageValid) updateSlice();
        render();
        return;
    }
    const int index = p.range.indexOf(geom::dot(point, volume::sliceAxisNormal(m_axis)));
    if (index != p.index || !p.imageValid) {
        p.index = index;
        updateSlice();
        emit sliceChanged(p.index);
    } else {
        updateCrosshairLines();
    }
    render();
}

Vec3d SliceView::crosshair() const { return m_pipeline->crosshair; }

void SliceView::setContours(std::vector<ContourSpec> contours) {
    m_pipeline->contours = std::move(contours);
    updateContours();
    render();
}

int SliceView::contourPolylineCount() const { return m_pipeline->contourPolylines; }

void SliceView::setMeasurements(const std::vector<Measurement>& measurements) {
    m_pipeline->measurements = measurements;
    updateMeasurementGeometry();
    render();
}

int SliceView::visibleMeasurementCount() const { return m_pipeline->visibleMeasurements; }

void SliceView::setTool(SliceTool tool) {
    m_pipeline->tool = tool;
    m_pipeline->pendingPoints.clear();
    updateMeasurementGeometry();
    m_pipeline->widget->setCursor(tool == SliceTool::Navigate ? Qt::ArrowCursor : Qt::CrossCursor);
    render();
}

SliceTool SliceView::tool() const { return m_pipeline->tool; }

double SliceView::zoom() const { return m_pipeline->zoom; }
void SliceView::setZoom(double zoom) {
    m_pipeline->zoom = std::clamp(zoom, 0.1, 50.0);
    fitCamera();
    render();
}
QPointF SliceView::panMm() const { return {m_pipeline->panX, m_pipeline->panY}; }
void SliceView::setPanMm(const QPointF& pan) {
    m_pipeline->panX = pan.x();
    m_pipeline->panY = pan.y();
    fitCamera();
    render();
}
void SliceView::resetView() {
    m_pipeline->zoom = 1;
    m_pipeline->panX = m_pipeline->panY = 0;
    fitCamera();
    render();
}

void SliceView::setUnitsHu(bool hu) { m_pipeline->unitsHu = hu; }

void SliceView::fitCamera() {
    auto& p = *m_pipeline;
    if (!p.imageValid) return;
    double bounds[6] = {0, 1, 0, 1, 0, 0};
    p.imageActor->GetBounds(bounds);
    const double cx = 0.5 * (bounds[0] + bounds[1]) + p.panX;
    const double cy = 0.5 * (bounds[2] + bounds[3]) + p.panY;
    // Bounds are pixel centres; whole pixels are shown, so add half a pixel on each side.
    const double spacing = p.slice ? p.slice->pixelSizeMm : 1.0;
    const double widthMm = bounds[1] - bounds[0] + spacing;
    const double heightMm = bounds[3] - bounds[2] + spacing;

    const double viewAspect = p.widget->height() > 0 ? double(p.widget->width()) / p.widget->height() : 1.0;
    const double halfHeight = 0.5 * heightMm;
    const double halfWidthAsHeight = 0.5 * widthMm / std::max(1e-6, viewAspect);
    auto* camera = p.renderer->GetActiveCamera();
    camera->ParallelProjectionOn();
    camera->SetFocalPoint(cx, cy, 0);
    camera->SetPosition(cx, cy, 1000);
    camera->SetViewUp(0, 1, 0);
    camera->SetParallelScale(1.02 * std::max(halfHeight, halfWidthAsHeight) / p.zoom);
    p.renderer->ResetCameraClippingRange();
}

std::optional<Vec3d> SliceView::patientAtWidget(const QPointF& position) const {
    const auto& p = *m_pipeline;
    if (!p.slice || p.widget->height() <= 0) return std::nullopt;
    auto* camera = p.renderer->GetActiveCamera();
    double focal[3];
    camera->GetFocalPoint(focal);
    const double mmPerPixel = 2 * camera->GetParallelScale() / p.widget->height();
    const double wx = focal[0] + (position.x() - 0.5 * p.widget->width()) * mmPerPixel;
    const double wy = focal[1] - (position.y() - 0.5 * p.widget->height()) * mmPerPixel;
    const auto& s = *p.slice;
    const double px = wx / s.pixelSizeMm, py = (s.height - 1) - wy / s.pixelSizeMm;
    return s.patientAt(px, py);
}

QPointF SliceView::widgetAtPatient(const Vec3d& q) const {
    const auto& p = *m_pipeline;
    if (!p.slice || p.widget->height() <= 0) return {};
    const auto& s = *p.slice;
    const Vec3d d = q - s.originMm;
    const auto w = worldOfPixel(geom::dot(d, s.rightMm) / s.pixelSizeMm, geom::dot(d, s.downMm) / s.pixelSizeMm);
    auto* camera = p.renderer->GetActiveCamera();
    double focal[3];
    camera->GetFocalPoint(focal);
    const double pixelsPerMm = p.widget->height() / (2 * camera->GetParallelScale());
    return {0.5 * p.widget->width() + (w[0] - focal[0]) * pixelsPerMm, 0.5 * p.widget->height() - (w[1] - focal[1]) * pixelsPerMm};
}

QString SliceView::probeText() const { return m_pipeline->probeText; }

void SliceView::probeAt(const QPointF& position) {
    auto& p = *m_pipeline;
    const auto q = patientAtWidget(position);
    if (!q || !p.volume) return;
    Vec3d voxel;
    double value = std::numeric_limits<double>::quiet_NaN();
    if (volume::voxelFromPatient(*p.volume, *q, voxel)) value = volume::sampleTrilinear(*p.volume, voxel);
    QString valueText = std::isnan(value) ? QStringLiteral("outside") : QString::number(value, 'f', std::abs(value) < 100 ? 1 : 0);
    if (!std::isnan(value) && p.unitsHu) valueText += QStringLiteral(" HU");
    if (!std::isnan(value) && p.volume->colour) {
        // Colour images: the colour of the nearest voxel, then the luminance the scalars hold.
        const auto& d = p.volume->dims();
        const auto at = [&](double c, int64_t n) { return std::clamp<int64_t>(std::llround(c), 0, n - 1); };
        const int64_t n = p.volume->index(at(voxel.x, d[0]), at(voxel.y, d[1]), at(voxel.z, d[2]));
        const auto& rgb = p.volume->colour->rgb;
        valueText = QStringLiteral("RGB %1 %2 %3  Y %4")
                        .arg(rgb[0].dataAs<uint8_t>()[n])
                        .arg(rgb[1].dataAs<uint8_t>()[n])
                        .arg(rgb[2].dataAs<uint8_t>()[n])
                        .arg(value, 0, 'f', 0);
    }
    p.probeText = QStringLiteral("LPS (%1, %2, %3) mm   %4")
                      .arg(q->x, 0, 'f', 1)
                      .arg(q->y, 0, 'f', 1)
                      .arg(q->z, 0, 'f', 1)
                      .arg(valueText);
    p.probeActor->SetInput(p.probeText.toUtf8().constData());
    p.probeActor->VisibilityOn();
    emit probed(p.probeText);
}

void SliceView::render() {
    auto& p = *m_pipeline;
    if (p.widget->isVisible()) p.renderWindow->Render();
    else p.widget->update();
}

QImage SliceView::grabImage() {
    fitCamera();
    m_pipeline->renderWindow->Render();
    return m_pipeline->widget->grabFramebuffer();
}

QWidget* SliceView::renderWidget() const { return m_pipeline->widget; }

bool SliceView::handleMouse(QEvent* event) {
    auto& p = *m_pipeline;
    auto* mouse = static_cast<QMouseEvent*>(event);
    const QPointF pos = mouse->localPos();
    switch (event->type()) {
    case QEvent::MouseButtonDblClick:
        if (mouse->button() == Qt::LeftButton && p.tool == SliceTool::Navigate) emit maximiseRequested();
        return true;
    case QEvent::MouseButtonPress: {
        emit activated();
        p.widget->setFocus();
        if (p.dragButton != Qt::NoButton) return true;
        if (mouse->button() == Qt::LeftButton && p.tool != SliceTool::Navigate) {
            if (const auto q = patientAtWidget(pos)) {
                p.pendingPoints.push_back(*q);
                const auto kind = p.tool == SliceTool::Distance ? Measurement::Kind::Distance : Measurement::Kind::Angle;
                if (static_cast<int>(p.pendingPoints.size()) == Measurement::pointsNeeded(kind)) {
                    Measurement m;
                    m.kind = kind;
                    m.pointsMm = std::move(p.pendingPoints);
                    p.pendingPoints.clear();
                    updateMeasurementGeometry();
                    emit measurementCompleted(m);
                } else {
                    updateMeasurementGeometry();
                }
                render();
            }
            return true;
        }
        p.dragButton = mouse->button();
        p.pressPosition = p.lastPosition = pos;
        p.dragged = false;
        p.dragStart = {p.window, p.level};
        p.rotating = p.oblique && mouse->button() == Qt::LeftButton && (mouse->modifiers() & Qt::AltModifier);
        p.rotateStart = {p.obliqueVertical, p.obliqueHorizontal};
        return true;
    }
    case QEvent::MouseMove: {
        const QPointF delta = pos - p.lastPosition;
        p.lastPosition = pos;
        if (p.dragButton == Qt::NoButton) {
            probeAt(pos);
            if (mouse->modifiers() & Qt::ShiftModifier) {
                if (const auto q = patientAtWidget(pos)) emit crosshairRequested(*q);
            }
            render();
            return true;
        }
        if ((pos - p.pressPosition).manhattanLength() > 3) p.dragged = true;
        if (!p.dragged) return true;
        if (p.rotating) {
            const QPointF total = pos - p.pressPosition;
            constexpr double kDegreesPerPixel = 0.25;
            setObliqueAngles(p.rotateStart[0] + total.x() * kDegreesPerPixel, p.rotateStart[1] + total.y() * kDegreesPerPixel);
            emit obliqueAnglesChanged(p.obliqueVertical, p.obliqueHorizontal);
        } else if (p.dragButton == Qt::LeftButton) {
            const double span = p.intensitySpan > 0 ? p.intensitySpan : 4 * p.dragStart.window;
            const QPointF total = pos - p.pressPosition;
            const auto wl = dragWindowLevel(p.dragStart, total.x(), total.y(), std::max(1, p.widget->height()), span);
            setWindowLevel(wl.window, wl.level);
            emit windowLevelDragged(wl);
        } else if (p.dragButton == Qt::RightButton) {
            setZoom(p.zoom * std::exp(-delta.y() * 0.01));
        } else if (p.dragButton == Qt::MiddleButton) {
            auto* camera = p.renderer->GetActiveCamera();
            const double mmPerPixel = 2 * camera->GetParallelScale() / std::max(1, p.widget->height());
            p.panX -= delta.x() * mmPerPixel;
            p.panY += delta.y() * mmPerPixel;
            fitCamera();
            render();
        }
        return true;
    }
    case QEvent::MouseButtonRelease: {
        if (mouse->button() != p.dragButton) return true;
        const auto button = p.dragButton;
        p.dragButton = Qt::NoButton;
        if (p.rotating) {
            p.rotating = false;
            return true;
        }
        if (button == Qt::LeftButton) {
            if (p.dragged) {
                emit windowLevelDragFinished(p.dragStart, {p.window, p.level});
            } else if (const auto q = patientAtWidget(pos)) {
                emit crosshairRequested(*q);
            }
        }
        return true;
    }
    default: return false;
    }
}

bool SliceView::eventFilter(QObject* watched, QEvent* event) {
    if (watched != m_pipeline->widget) return QWidget::eventFilter(watched, event);
    switch (event->type()) {
    case QEvent::Wheel: {
        auto* wheel = static_cast<QWheelEvent*>(event);
        const int delta = wheel->angleDelta().y();
        if (delta != 0) {
            if (wheel->modifiers() & Qt::ControlModifier) setZoom(zoom() * std::pow(1.15, delta / 120.0));
            else stepSlice(delta > 0 ? 1 : -1);
        }
        return true;
    }
    case QEvent::MouseButtonPress:
    case QEvent::MouseButtonRelease:
    case QEvent::MouseButtonDblClick:
    case QEvent::MouseMove: return handleMouse(event);
    case QEvent::Resize: fitCamera(); return false;
    case QEvent::KeyPress: {
        auto* key = static_cast<QKeyEvent*>(event);
        if (m_pipeline->oblique && (key->modifiers() & Qt::AltModifier)) {
            constexpr double kStepDegrees = 5;
            switch (key->key()) {
            case Qt::Key_Left: rotateOblique(-kStepDegrees, 0); return true;
            case Qt::Key_Right: rotateOblique(kStepDegrees, 0); return true;
            case Qt::Key_Up: rotateOblique(0, -kStepDegrees); return true;
            case Qt::Key_Down: rotateOblique(0, kStepDegrees); return true;
            default: break;
            }
        }
        switch (key->key()) {
        case Qt::Key_PageUp:
        case Qt::Key_Up:
        case Qt::Key_Right: stepSlice(1); return true;
        case Qt::Key_PageDown:
        case Qt::Key_Down:
        case Qt::Key_Left: stepSlice(-1); return true;
        case Qt::Key_Escape:
            m_pipeline->pendingPoints.clear();
            updateMeasurementGeometry();
            render();
            return true;
        default: break;
        }
        break;
    }
    default: break;
    }
    return QWidget::eventFilter(watched, event);
}

}  // namespace isolab::app
