#include "TransferFunctionEditor.h"

#include <QColorDialog>
#include <QLinearGradient>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>

#include <algorithm>
#include <cmath>

namespace isolab::app {

namespace {
constexpr double kPickPixels = 7;
constexpr double kBarHeight = 12;

QColor colourOf(const std::array<double, 3>& c) { return QColor::fromRgbF(std::clamp(c[0], 0.0, 1.0), std::clamp(c[1], 0.0, 1.0), std::clamp(c[2], 0.0, 1.0)); }
}  // namespace

TransferFunctionEditor::TransferFunctionEditor(bool colours, QWidget* parent) : QWidget(parent), m_colours(colours) {
    setMinimumSize(180, 100);
    setMouseTracking(false);
    setToolTip(tr("Drag a point; double-click to add one%1; right-click a point to remove it")
                   .arg(colours ? tr(" (or, on a point, to change its colour)") : QString()));
}

void TransferFunctionEditor::setRange(double low, double high) {
    m_low = low;
    m_high = high > low ? high : low + 1;
    update();
}

void TransferFunctionEditor::setPoints(const std::vector<TransferPoint>& points) {
    if (m_dragging >= 0) return;  // the drag's own edit comes back from the document
    m_points = points;
    update();
}

QRectF TransferFunctionEditor::plotRect() const {
    const double bar = m_colours ? kBarHeight + 4 : 0;
    return QRectF(6, 6, std::max(10, width() - 12), std::max(10.0, height() - 12 - bar));
}

QPointF TransferFunctionEditor::pointPosition(int index) const {
    const auto& p = m_points[static_cast<std::size_t>(index)];
    const QRectF r = plotRect();
    const double x = r.left() + (std::clamp(p.value, m_low, m_high) - m_low) / (m_high - m_low) * r.width();
    const double y = r.bottom() - std::clamp(p.opacity, 0.0, 1.0) * r.height();
    return {x, y};
}

TransferPoint TransferFunctionEditor::pointAt(QPointF pos) const {
    const QRectF r = plotRect();
    const double fx = std::clamp((pos.x() - r.left()) / r.width(), 0.0, 1.0);
    const double fy = std::clamp((r.bottom() - pos.y()) / r.height(), 0.0, 1.0);
    TransferPoint t = evaluateTransfer(m_points, m_low + fx * (m_high - m_low));
    t.opacity = fy;
    return t;
}

int TransferFunctionEditor::pointNear(QPointF pos) const {
    int best = -1;
    double bestDistance = kPickPixels;
    for (int i = 0; i < static_cast<int>(m_points.size()); ++i) {
        const QPointF at = pointPosition(i);
        const double d = std::hypot(at.x() - pos.x(), at.y() - pos.y());
        if (d <= bestDistance) {
            bestDistance = d;
            best = i;
        }
    }
    return best;
}

void TransferFunctionEditor::paintEvent(QPaintEvent*) {
    QPainter painter(this);
    painter.setRenderHint(QPainter::Antialiasing);
    const QRectF r = plotRect();
    painter.fillRect(rect(), palette().window());
    painter.fillRect(r, QColor(28, 30, 36));
    painter.setPen(QPen(QColor(70, 74, 84), 1, Qt::DotLine));
    for (int i = 1; i < 4; ++i) painter.drawLine(QPointF(r.left(), r.top() + i * r.height() / 4), QPointF(r.right(), r.top() + i * r.height() / 4));
    if (m_points.empty()) return;
    if (m_colours) {
        const QRectF bar(r.left(), r.bottom() + 4, r.width(), kBarHeight);
        QLinearGradient gradient(bar.topLeft(), bar.topRight());
        for (const auto& p : m_points) gradient.setColorAt(std::clamp((p.value - m_low) / (m_high - m_low), 0.0, 1.0), colourOf(p.colour));
        painter.fillRect(bar, gradient);
    }
    // The opacity curve, filled below in the colours.
    QPainterPath curve;
    curve.moveTo(r.left(), pointPosition(0).y());
    for (int i = 0; i < static_cast<int>(m_points.size()); ++i) curve.lineTo(pointPosition(i));
    curve.lineTo(r.right(), pointPosition(static_cast<int>(m_points.size()) - 1).y());
    QPainterPath fill = curve;
    fill.lineTo(r.bottomRight());
    fill.lineTo(r.bottomLeft());
    fill.closeSubpath();
    QLinearGradient under(r.topLeft(), r.topRight());
    for (const auto& p : m_points) {
        QColor c = m_colours ? colourOf(p.colour) : QColor(200, 200, 200);
        c.setAlpha(90);
        under.setColorAt(std::clamp((p.value - m_low) / (m_high - m_low), 0.0, 1.0), c);
    }
    painter.fillPath(fill, under);
    painter.setPen(QPen(QColor(235, 235, 235), 1.5));
    painter.drawPath(curve);
    for (int i = 0; i < static_cast<int>(m_points.size()); ++i) {
        painter.setPen(QPen(i == m_dragging ? QColor(255, 200, 60) : QColor(240, 240, 240), 1.5));
        painter.setBrush(m_colours ? colourOf(m_points[static_cast<std::size_t>(i)].colour) : QColor(120, 160, 220));
        painter.drawEllipse(pointPosition(i), 5, 5);
    }
}

void TransferFunctionEditor::mousePressEvent(QMouseEvent* event) {
    const int index = pointNear(event->localPos());
    if (event->button() == Qt::RightButton) {
        if (index >= 0 && m_points.size() > 2) {
            m_points.erase(m_points.begin() + index);
            update();
            emit pointsEdited(m_points);
        }
        return;
    }
    if (event->button() == Qt::LeftButton && index >= 0) {
        m_dragging = index;
        update();
    }
}

void TransferFunctionEditor::mouseMoveEvent(QMouseEvent* event) {
    if (m_dragging < 0) return;
    const auto i = static_cast<std::size_t>(m_dragging);
    const TransferPoint at = pointAt(event->localPos());
    // A point stays between its neighbours: the curve is a function of the value.
    const double lo = i > 0 ? m_points[i - 1].value : -1e300;
    const double hi = i + 1 < m_points.size() ? m_points[i + 1].value : 1e300;
    m_points[i].value = std::clamp(at.value, lo, hi);
    m_points[i].opacity = at.opacity;
    update();
    emit pointsDragged(m_points);
}

void TransferFunctionEditor::mouseReleaseEvent(QMouseEvent* event) {
    if (m_dragging < 0 || event->button() != Qt::LeftButton) return;
    m_dragging = -1;
    update();
    emit pointsEdited(m_points);
}

void TransferFunctionEditor::mouseDoubleClickEvent(QMouseEvent* event) {
    if (event->button() != Qt::LeftButton) return;
    m_dragging = -1;
    const int index = pointNear(event->localPos());
    if (index >= 0) {
        if (!m_colours) return;
        auto& p = m_points[static_cast<std::size_t>(index)];
        const QColor chosen = QColorDialog::getColor(colourOf(p.colour), this, tr("Point colour"));
        if (!chosen.isValid()) return;
        p.colour = {chosen.redF(), chosen.greenF(), chosen.blueF()};
    } else {
        const TransferPoint added = pointAt(event->localPos());
        auto at = std::upper_bound(m_points.begin(), m_points.end(), added.value, [](double v, const TransferPoint& q) { return v < q.value; });
        m_points.insert(at, added);
    }
    update();
    emit pointsEdited(m_points);
}

}  // namespace isolab::app
