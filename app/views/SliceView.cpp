#include "SliceView.h"

#include <QKeyEvent>
#include <QVBoxLayout>
#include <QWheelEvent>

#include <QVTKOpenGLNativeWidget.h>
#include <vtkCamera.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageActor.h>
#include <vtkImageMapper3D.h>
#include <vtkImageProperty.h>
#include <vtkInteractorStyleImage.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkRenderer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "../core/SliceNavigation.h"
#include "../vtk/VtkAdaptors.h"

namespace isolab::app {

struct SliceView::Pipeline {
    QVTKOpenGLNativeWidget* widget = nullptr;
    vtkNew<vtkGenericOpenGLRenderWindow> renderWindow;
    vtkNew<vtkRenderer> renderer;
    vtkNew<vtkImageActor> imageActor;
    vtkNew<vtkLookupTable> greyscale;
    std::array<vtkNew<vtkTextActor>, 4> edgeLabels;  // left, right, top, bottom
    vtkNew<vtkTextActor> captionActor;

    std::optional<volume::Volume> volume;
    SliceRange range;
    int index = 0;
    double window = 1, level = 0;
    double imageWidthMm = 0, imageHeightMm = 0;
    bool imageValid = false;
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

}  // namespace

SliceView::SliceView(volume::SliceAxis axis, QWidget* parent)
    : QWidget(parent), m_axis(axis), m_pipeline(std::make_unique<Pipeline>()) {
    auto& p = *m_pipeline;
    p.widget = new QVTKOpenGLNativeWidget(this);
    p.widget->setRenderWindow(p.renderWindow);
    p.widget->setFocusPolicy(Qt::StrongFocus);
    p.widget->installEventFilter(this);
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(p.widget);
    setMinimumSize(160, 160);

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

    vtkNew<vtkInteractorStyleImage> style;
    style->SetInteractionModeToImage2D();
    if (auto* interactor = p.renderWindow->GetInteractor()) interactor->SetInteractorStyle(style);
}

SliceView::~SliceView() = default;

void SliceView::setVolume(const volume::Volume* vol, double window, double level) {
    auto& p = *m_pipeline;
    p.window = window;
    p.level = level;
    if (!vol || vol->empty()) {
        p.volume.reset();
        p.imageValid = false;
        p.imageActor->VisibilityOff();
        for (auto& label : p.edgeLabels) label->VisibilityOff();
        p.captionActor->VisibilityOff();
        render();
        return;
    }
    p.volume = *vol;
    p.range = sliceRange(*p.volume, m_axis);
    p.index = p.range.centreIndex();
    p.imageValid = false;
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

int SliceView::sliceIndex() const { return m_pipeline->index; }
int SliceView::sliceCount() const { return m_pipeline->volume ? m_pipeline->range.count : 0; }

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

void SliceView::stepSlice(int delta) { setSliceIndex(m_pipeline->index + delta); }

QString SliceView::caption() const {
    const auto& p = *m_pipeline;
    if (!p.volume) return {};
    return QString::fromStdString(sliceCaption(m_axis, p.range, p.index));
}

void SliceView::updateSlice() {
    auto& p = *m_pipeline;
    if (!p.volume) return;
    auto slice = volume::reslice(*p.volume, m_axis, p.range.positionMm(p.index));
    if (!slice || slice->width <= 0 || slice->height <= 0) {
        p.imageValid = false;
        p.imageActor->VisibilityOff();
        p.captionActor->SetInput(slice ? "empty slice" : slice.errorText().c_str());
        p.captionActor->VisibilityOn();
        return;
    }
    const bool sizeChanged = !p.imageValid || std::abs(p.imageWidthMm - slice->width * slice->pixelSizeMm) > 1e-9 ||
                             std::abs(p.imageHeightMm - slice->height * slice->pixelSizeMm) > 1e-9;
    p.imageWidthMm = slice->width * slice->pixelSizeMm;
    p.imageHeightMm = slice->height * slice->pixelSizeMm;
    p.imageActor->GetMapper()->SetInputData(imageDataFromSlice(*slice));
    auto* property = p.imageActor->GetProperty();
    property->SetColorWindow(p.window);
    property->SetColorLevel(p.level);
    p.imageActor->VisibilityOn();
    p.imageValid = true;
    for (auto& label : p.edgeLabels) label->VisibilityOn();
    p.captionActor->SetInput(sliceCaption(m_axis, p.range, p.index).c_str());
    p.captionActor->VisibilityOn();
    if (sizeChanged) fitCamera();
}

void SliceView::fitCamera() {
    auto& p = *m_pipeline;
    if (!p.imageValid) return;
    auto* image = vtkImageData::SafeDownCast(p.imageActor->GetMapper()->GetInput());
    double bounds[6] = {0, 1, 0, 1, 0, 0};
    if (image) p.imageActor->GetBounds(bounds);
    const double cx = 0.5 * (bounds[0] + bounds[1]);
    const double cy = 0.5 * (bounds[2] + bounds[3]);
    // Bounds are pixel centres; whole pixels are shown, so add half a pixel on each side.
    const double spacing = image ? image->GetSpacing()[0] : 1.0;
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
    camera->SetParallelScale(1.02 * std::max(halfHeight, halfWidthAsHeight));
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

bool SliceView::eventFilter(QObject* watched, QEvent* event) {
    if (watched != m_pipeline->widget) return QWidget::eventFilter(watched, event);
    if (event->type() == QEvent::Wheel) {
        auto* wheel = static_cast<QWheelEvent*>(event);
        const int delta = wheel->angleDelta().y();
        if (delta != 0) stepSlice(delta > 0 ? 1 : -1);
        return true;  // no zoom: the wheel browses slices
    }
    if (event->type() == QEvent::Resize) {
        fitCamera();
        return false;
    }
    if (event->type() == QEvent::KeyPress) {
        auto* key = static_cast<QKeyEvent*>(event);
        switch (key->key()) {
        case Qt::Key_PageUp:
        case Qt::Key_Up:
        case Qt::Key_Right: stepSlice(1); return true;
        case Qt::Key_PageDown:
        case Qt::Key_Down:
        case Qt::Key_Left: stepSlice(-1); return true;
        default: break;
        }
    }
    return QWidget::eventFilter(watched, event);
}

}  // namespace isolab::app
