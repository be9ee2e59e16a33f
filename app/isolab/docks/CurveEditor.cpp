// The Timeline dock's curve editor (CurveEditor.h).
#include "docks/CurveEditor.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>

#include <algorithm>
#include <cmath>

namespace isolab::app {

using namespace plugin;

namespace {

constexpr double kKeyPick = 6;  // pixels: how near a press must be to a key's handle
constexpr int kSamples = 240;   // points along each drawn curve
constexpr std::size_t kMostCurves = 8;
const QColor kComponentColours[] = {QColor(230, 80, 70), QColor(90, 200, 90), QColor(90, 140, 240), QColor(220, 200, 80),
                                    QColor(200, 110, 220), QColor(90, 210, 210), QColor(240, 150, 60), QColor(180, 180, 180)};

std::vector<double> numbersOf(const Value& value) {
    if (const auto* d = std::get_if<double>(&value)) return {*d};
    if (const auto* i = std::get_if<std::int64_t>(&value)) return {static_cast<double>(*i)};
    if (const auto* b = std::get_if<bool>(&value)) return {*b ? 1.0 : 0.0};
    if (const auto* v = std::get_if<Vec3>(&value)) return {(*v)[0], (*v)[1], (*v)[2]};
    if (const auto* l = std::get_if<std::vector<double>>(&value)) return *l;
    return {};
}

}  // namespace

CurveEditor::CurveEditor(QWidget* parent) : QWidget(parent) {
    setObjectName("timelineCurves");
    setFocusPolicy(Qt::ClickFocus);
    setMouseTracking(false);
    setToolTip(tr("The keyed property over time: drag a key to move it (Shift: in time only), click to set the time, "
                  "double-click to key there, Delete to remove the selected key"));
}

void CurveEditor::setTrack(const Scene& scene, std::optional<AnimationTrack> track, double start, double end, double time) {
    m_track = std::move(track);
    m_start = start;
    m_end = end > start ? end : start + 1;
    m_time = time;
    m_components.clear();
    if (m_track) {
        if (m_track->width == 16) m_components = {3, 7, 11};  // a transform: its translation
        else
            for (std::size_t i = 0; i < std::min(m_track->width, kMostCurves); ++i) m_components.push_back(i);
    }
    if (m_selectedKey >= 0 && (!m_track || static_cast<std::size_t>(m_selectedKey) >= m_track->times.size())) m_selectedKey = -1;
    m_dragging = false;
    m_dragPos.reset();
    sampleCurves(scene);
    update();
}

void CurveEditor::setTime(double time) {
    m_time = time;
    update();
}

void CurveEditor::sampleCurves(const Scene& scene) {
    m_sampleTimes.clear();
    m_samples.assign(m_components.size(), {});
    m_low = 0, m_high = 1;
    if (!m_track) return;
    // The span drawn covers the keys too, so a key outside the slider's range still shows.
    m_start = std::min(m_start, m_track->times.front());
    m_end = std::max(m_end, m_track->times.back());
    double low = INFINITY, high = -INFINITY;
    for (int i = 0; i <= kSamples; ++i) {
        const double t = m_start + (m_end - m_start) * i / kSamples;
        auto value = trackValueAt(scene, *m_track, t);
        if (!value) continue;
        const auto numbers = numbersOf(*value);
        m_sampleTimes.push_back(t);
        for (std::size_t c = 0; c < m_components.size(); ++c) {
            const double v = m_components[c] < numbers.size() ? numbers[m_components[c]] : 0.0;
            m_samples[c].push_back(v);
            low = std::min(low, v), high = std::max(high, v);
        }
    }
    for (std::size_t k = 0; k < m_track->times.size(); ++k)
        for (std::size_t c : m_components) {
            const double v = m_track->values[k * m_track->width + c];
            low = std::min(low, v), high = std::max(high, v);
        }
    if (!std::isfinite(low)) return;
    const double pad = high > low ? 0.08 * (high - low) : std::max(1.0, std::abs(low) * 0.1);
    m_low = low - pad, m_high = high + pad;
}

QRectF CurveEditor::plotRect() const { return QRectF(rect()).adjusted(48, 8, -8, -18); }

double CurveEditor::timeAt(double x) const {
    const QRectF r = plotRect();
    return m_start + (x - r.left()) / r.width() * (m_end - m_start);
}

double CurveEditor::valueAt(double y) const {
    const QRectF r = plotRect();
    return m_low + (r.bottom() - y) / r.height() * (m_high - m_low);
}

QPointF CurveEditor::keyPosition(std::size_t key, std::size_t component) const {
    const QRectF r = plotRect();
    const double t = m_track->times[key], v = m_track->values[key * m_track->width + m_components[component]];
    return {r.left() + (t - m_start) / (m_end - m_start) * r.width(), r.bottom() - (v - m_low) / (m_high - m_low) * r.height()};
}

std::optional<std::pair<std::size_t, std::size_t>> CurveEditor::keyAt(QPointF pos) const {
    if (!m_track) return std::nullopt;
    std::optional<std::pair<std::size_t, std::size_t>> best;
    double nearest = kKeyPick;
    for (std::size_t k = 0; k < m_track->times.size(); ++k)
        for (std::size_t c = 0; c < m_components.size(); ++c) {
            const QPointF d = keyPosition(k, c) - pos;
            const double distance = std::hypot(d.x(), d.y());
            if (distance <= nearest) nearest = distance, best = std::pair{k, c};
        }
    return best;
}

std::pair<double, std::vector<double>> CurveEditor::dragged(QPointF pos, bool timeOnly) const {
    const auto k = static_cast<std::size_t>(m_selectedKey);
    const std::size_t w = m_track->width;
    std::vector<double> value(m_track->values.begin() + static_cast<std::ptrdiff_t>(k * w), m_track->values.begin() + static_cast<std::ptrdiff_t>((k + 1) * w));
    // A switch (visible) stays 0 or 1; other values follow the mouse unless Shift holds them.
    if (!timeOnly) {
        const double v = valueAt(pos.y());
        value[m_components[m_selectedComponent]] = m_track->boolean ? (v >= 0.5 ? 1.0 : 0.0) : v;
    }
    return {timeAt(pos.x()), value};
}

void CurveEditor::paintEvent(QPaintEvent*) {
    QPainter p(this);
    p.setRenderHint(QPainter::Antialiasing);
    p.fillRect(rect(), QColor(30, 32, 38));
    const QRectF r = plotRect();
    p.setPen(QColor(70, 74, 84));
    p.drawRect(r);
    const auto x = [&](double t) { return r.left() + (t - m_start) / (m_end - m_start) * r.width(); };
    const auto y = [&](double v) { return r.bottom() - (v - m_low) / (m_high - m_low) * r.height(); };
    p.setPen(QColor(150, 150, 160));
    QFont font = p.font();
    font.setPointSizeF(std::max(6.0, font.pointSizeF() * 0.85));
    p.setFont(font);
    p.drawText(QRectF(r.left(), r.bottom() + 2, 80, 14), Qt::AlignLeft, QString::number(m_start, 'g', 4) + " s");
    p.drawText(QRectF(r.right() - 80, r.bottom() + 2, 80, 14), Qt::AlignRight, QString::number(m_end, 'g', 4) + " s");
    if (!m_track) {
        p.drawText(r, Qt::AlignCenter, tr("No keys: Set key records the selected property here"));
    } else {
        p.drawText(QRectF(0, r.top(), 44, 14), Qt::AlignRight, QString::number(m_high, 'g', 4));
        p.drawText(QRectF(0, r.bottom() - 14, 44, 14), Qt::AlignRight, QString::number(m_low, 'g', 4));
        if (m_low < 0 && m_high > 0) {
            p.setPen(QPen(QColor(70, 74, 84), 1, Qt::DashLine));
            p.drawLine(QPointF(r.left(), y(0)), QPointF(r.right(), y(0)));
        }
        for (std::size_t c = 0; c < m_components.size(); ++c) {
            QPainterPath path;
            for (std::size_t i = 0; i < m_sampleTimes.size(); ++i) {
                const QPointF q(x(m_sampleTimes[i]), y(m_samples[c][i]));
                i == 0 ? path.moveTo(q) : path.lineTo(q);
            }
            const QColor colour = kComponentColours[c % std::size(kComponentColours)];
            p.setPen(QPen(colour, 1.5));
            p.setBrush(Qt::NoBrush);
            p.drawPath(path);
            for (std::size_t k = 0; k < m_track->times.size(); ++k) {
                const bool selected = static_cast<int>(k) == m_selectedKey && c == m_selectedComponent;
                p.setPen(QPen(selected ? Qt::white : colour.darker(150), selected ? 2 : 1));
                p.setBrush(selected ? colour.lighter(130) : colour);
                p.drawRect(QRectF(keyPosition(k, c) - QPointF(3.5, 3.5), QSizeF(7, 7)));
            }
        }
        if (m_dragPos && m_selectedKey >= 0) {
            const auto [t, value] = dragged(*m_dragPos, false);
            p.setPen(QPen(Qt::white, 1, Qt::DotLine));
            p.setBrush(Qt::NoBrush);
            p.drawRect(QRectF(QPointF(x(t), y(value[m_components[m_selectedComponent]])) - QPointF(4.5, 4.5), QSizeF(9, 9)));
        }
        QStringList names;
        static const char* const xyz[] = {"x", "y", "z"};
        const bool vector = m_track->width == 3 || m_track->width == 16;
        for (std::size_t c = 0; c < m_components.size() && m_components.size() > 1; ++c)
            names << (vector ? QString(xyz[c]) : QString("[%1]").arg(m_components[c]));
        const QString legend = names.isEmpty() ? QString() : (m_track->width == 16 ? tr("translation ") : QString()) + names.join(", ");
        p.setPen(QColor(170, 170, 180));
        p.drawText(r.adjusted(6, 2, -6, -2), Qt::AlignTop | Qt::AlignHCenter,
                   QString::fromStdString(m_track->property) + (legend.isEmpty() ? QString() : " (" + legend + ")") + " · " +
                       QString::fromUtf8(interpolationName(m_track->interpolation)));
    }
    p.setPen(QPen(QColor(255, 190, 60), 1.5));
    p.drawLine(QPointF(x(m_time), r.top()), QPointF(x(m_time), r.bottom()));
}

void CurveEditor::mousePressEvent(QMouseEvent* event) {
    if (event->button() != Qt::LeftButton) return QWidget::mousePressEvent(event);
    m_pressPos = event->localPos();
    if (const auto hit = keyAt(event->localPos())) {
        m_selectedKey = static_cast<int>(hit->first);
        m_selectedComponent = hit->second;
        m_dragging = true;
    } else {
        m_selectedKey = -1;
        m_dragging = false;
        if (plotRect().contains(event->localPos())) emit timeClicked(timeAt(event->localPos().x()));
    }
    update();
}

void CurveEditor::mouseMoveEvent(QMouseEvent* event) {
    if (!m_dragging) return;
    if (!m_dragPos && (event->localPos() - m_pressPos).manhattanLength() < 3) return;  // a click, not a drag yet
    m_dragPos = event->localPos();
    update();
}

void CurveEditor::mouseReleaseEvent(QMouseEvent* event) {
    if (!m_dragging || event->button() != Qt::LeftButton) return QWidget::mouseReleaseEvent(event);
    m_dragging = false;
    if (!m_dragPos) return update();  // a click on a key only selects it
    m_dragPos.reset();
    const double from = m_track->times[static_cast<std::size_t>(m_selectedKey)];
    auto [to, value] = dragged(event->localPos(), event->modifiers() & Qt::ShiftModifier);
    update();
    emit keyMoved(from, to, std::move(value));
}

void CurveEditor::mouseDoubleClickEvent(QMouseEvent* event) {
    if (event->button() == Qt::LeftButton && !keyAt(event->localPos()) && plotRect().contains(event->localPos()))
        emit keyRequested(timeAt(event->localPos().x()));
}

void CurveEditor::keyPressEvent(QKeyEvent* event) {
    if ((event->key() == Qt::Key_Delete || event->key() == Qt::Key_Backspace) && m_track && m_selectedKey >= 0) {
        emit deleteRequested(m_track->times[static_cast<std::size_t>(m_selectedKey)]);
        m_selectedKey = -1;
        return;
    }
    QWidget::keyPressEvent(event);
}

}  // namespace isolab::app
