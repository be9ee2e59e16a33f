// SliceView: the widget and its pipeline — the volume, slice index and reslicing (axis-aligned and oblique), labels, camera, rendering.
#include "SliceView.h"

#include <QVBoxLayout>

#include <vtkCamera.h>
#include <vtkImageMapper3D.h>
#include <vtkImageProperty.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "vtk/VtkAdaptors.h"
#include "SliceViewPipeline.h"
#include "isolab/volume/SliceReslicer.h"

namespace isolab::app {

using detail::styleText;

namespace {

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
    p.labels.init(p.renderer);
    p.brushCircle.init(p.renderer, 1, 1, 1, 1.0);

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

}  // namespace isolab::app
