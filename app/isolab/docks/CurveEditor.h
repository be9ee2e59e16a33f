#pragma once
/// @file CurveEditor.h
/// @brief The Timeline dock's curve editor: one animation track (a node's keyed property) drawn
/// as curves of value over time, evaluated by the track's own interpolation (SceneTime.h), with
/// its keys as handles. A number is one curve, a 3-vector three (x, y, z in red, green, blue), a
/// transform its translation's three, a list its first eight numbers. Drag a key to move it in
/// time and value (Shift: in time only), click the background to set the time, double-click to
/// key there, Delete removes the selected key. The widget only draws and reports; the Timeline
/// dock turns what it reports into undoable commands (SceneKeys.h).

#include <QWidget>

#include <optional>
#include <vector>

#include "isolab/plugin/Scene.h"
#include "isolab/plugin/SceneTime.h"

namespace isolab::app {

class CurveEditor : public QWidget {
    Q_OBJECT
public:
    explicit CurveEditor(QWidget* parent = nullptr);

    /// Shows @p track of @p scene (nullopt: nothing keyed, an empty plot with a hint) over the
    /// time span [start, end], with the current time marked.
    void setTrack(const plugin::Scene& scene, std::optional<plugin::AnimationTrack> track, double start, double end, double time);
    void setTime(double time);
    const std::optional<plugin::AnimationTrack>& track() const { return m_track; }

    /// The key values' components drawn (indices into a key's numbers): 3, 7, 11 for a transform.
    const std::vector<std::size_t>& components() const { return m_components; }
    /// Where key @p key's component @p component (an index into components()) is drawn.
    QPointF keyPosition(std::size_t key, std::size_t component) const;
    /// The time and value at a widget position, and back.
    double timeAt(double x) const;
    double valueAt(double y) const;
    /// The key (and component) drawn within a few pixels of @p pos, if any.
    std::optional<std::pair<std::size_t, std::size_t>> keyAt(QPointF pos) const;
    /// The selected key's index, or -1.
    int selectedKey() const { return m_selectedKey; }

    QSize sizeHint() const override { return {600, 160}; }
    QSize minimumSizeHint() const override { return {200, 90}; }

signals:
    /// A key was dragged from time @p from to @p to, its numbers now @p value (all of them).
    void keyMoved(double from, double to, std::vector<double> value);
    /// A click on the background: show this time.
    void timeClicked(double time);
    /// A double-click on the background: key the property at this time.
    void keyRequested(double time);
    /// Delete pressed with a key selected.
    void deleteRequested(double time);

protected:
    void paintEvent(QPaintEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void mouseDoubleClickEvent(QMouseEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;

private:
    QRectF plotRect() const;
    void sampleCurves(const plugin::Scene& scene);
    /// The dragged key's numbers and time for the mouse at @p pos.
    std::pair<double, std::vector<double>> dragged(QPointF pos, bool timeOnly) const;

    std::optional<plugin::AnimationTrack> m_track;
    std::vector<std::size_t> m_components;
    /// The curves: per component, the value at each of m_sampleTimes.
    std::vector<double> m_sampleTimes;
    std::vector<std::vector<double>> m_samples;
    double m_start = 0, m_end = 1, m_time = 0;
    double m_low = 0, m_high = 1;
    int m_selectedKey = -1;
    std::size_t m_selectedComponent = 0;
    bool m_dragging = false;
    std::optional<QPointF> m_dragPos;
    QPointF m_pressPos;
};

}  // namespace isolab::app
