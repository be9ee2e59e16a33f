// SliceView: interaction — mouse and keys (slices, crosshair, window/level, zoom, pan, oblique turns), measurement tool, probe.
#include "SliceView.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QWheelEvent>

#include <vtkCamera.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "SliceViewPipeline.h"
#include "isolab/volume/SliceReslicer.h"

namespace isolab::app {

void SliceView::setTool(SliceTool tool) {
    m_pipeline->tool = tool;
    m_pipeline->pendingPoints.clear();
    m_pipeline->painting = false;
    updateMeasurementGeometry();
    updateBrushCircle();
    m_pipeline->widget->setCursor(tool == SliceTool::Navigate ? Qt::ArrowCursor : Qt::CrossCursor);
    render();
}

SliceTool SliceView::tool() const { return m_pipeline->tool; }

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
        if (mouse->button() == Qt::LeftButton && (p.tool == SliceTool::Paint || p.tool == SliceTool::Erase || p.tool == SliceTool::Seed)) {
            if (const auto q = patientAtWidget(pos)) {
                if (p.tool == SliceTool::Seed) {
                    emit seedPicked(*q);
                } else {
                    p.painting = true;
                    p.dragButton = Qt::LeftButton;
                    p.brushAt = *q;
                    emit paintStroke(*q, planeNormal(), 0);
                }
            }
            return true;
        }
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
        if (p.tool == SliceTool::Paint || p.tool == SliceTool::Erase) {
            p.brushAt = patientAtWidget(pos);
            updateBrushCircle();
            if (p.painting && p.brushAt) emit paintStroke(*p.brushAt, planeNormal(), 1);
            probeAt(pos);
            render();
            return true;
        }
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
        if (p.painting) {
            p.painting = false;
            const auto q = patientAtWidget(pos);
            emit paintStroke(q ? *q : (p.brushAt ? *p.brushAt : Vec3d{}), planeNormal(), 2);
            return true;
        }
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
