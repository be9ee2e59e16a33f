#pragma once
/// @file TimelineDock.h
/// @brief The "Timeline" dock: the document's scene time. A slider and a time field over the
/// animation's range (its first to last key; 0 to 10 s when nothing is animated, or the range the
/// user sets), play and pause at real speed, loop, and the keys of the node selected in the Scene
/// dock: the property to key (its transform or any numeric property), Set key (the property's
/// stored value at the current time), Delete key, the previous and next key, and the track's
/// interpolation (step, linear, Catmull-Rom, Kochanek-Bartels, Bezier). Every key edit is one undo
/// step (SceneKeys.h through PluginPanels::push); the keys live in the scene, so scene files and
/// sessions keep them. Below, the curve editor (CurveEditor.h) draws the property's track and
/// moves its keys by dragging. The 3-D view and the Render dock show the scene at the dock's time.

#include <QDockWidget>
#include <QElapsedTimer>

#include <string>
#include <vector>

#include "isolab/geom/Result.h"
#include "isolab/plugin/Scene.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QSlider;
class QTimer;
class QToolButton;

namespace isolab::app {

class CurveEditor;
class PluginPanels;

class TimelineDock : public QDockWidget {
    Q_OBJECT
public:
    explicit TimelineDock(PluginPanels& panels, QWidget* parent = nullptr);
    ~TimelineDock() override;

    /// The current time in seconds, and setting it (clamped to the range; the views follow).
    double time() const { return m_time; }
    void setTime(double seconds);
    /// The range the slider spans.
    double startTime() const;
    double endTime() const;
    /// Play at real speed from the current time; at the end, wrap when looping, else stop.
    void play();
    void pause();
    bool playing() const;
    void setLooping(bool loop);
    /// Advances playback by @p seconds of wall-clock time (the timer's tick; tests call it).
    void advance(double seconds);

    /// The node whose keys the dock edits (the Scene dock's single selection), and its property.
    void setNode(plugin::NodeId id);
    plugin::NodeId node() const { return m_node; }
    void setProperty(const std::string& property);
    std::string property() const;
    /// Key edits of the node's property at the current time (one undo step each).
    Status setKey();
    Status deleteKey();
    /// Moves the key at @p from to @p to, with @p value (empty: its own) (one undo step; the curve
    /// editor's drag).
    Status moveKey(double from, double to, const std::vector<double>& value = {});
    /// The curve editor below the controls.
    CurveEditor* curves() const { return m_curves; }
    /// Moves to the previous or next key of the node's property (false: none that way).
    bool previousKey();
    bool nextKey();
    /// Sets the interpolation of the node's property's track (one undo step).
    Status setInterpolation(const std::string& interpolation);
    /// The key times of the node's property.
    std::vector<double> keys() const;
    QString statusText() const;

signals:
    void timeChanged(double seconds);

private:
    void onSceneChanged();
    void updateRange();
    void updateKeys();
    void showStatus(const QString& text);
    void tick();

    PluginPanels& m_panels;
    double m_time = 0;
    plugin::NodeId m_node = plugin::kNoNode;
    bool m_updating = false;
    QSlider* m_slider = nullptr;
    QDoubleSpinBox* m_timeBox = nullptr;
    QDoubleSpinBox* m_startBox = nullptr;
    QDoubleSpinBox* m_endBox = nullptr;
    QToolButton* m_playButton = nullptr;
    QCheckBox* m_loop = nullptr;
    QComboBox* m_property = nullptr;
    QComboBox* m_interpolation = nullptr;
    QPushButton* m_setKey = nullptr;
    QPushButton* m_deleteKey = nullptr;
    QToolButton* m_previous = nullptr;
    QToolButton* m_next = nullptr;
    QLabel* m_keysLabel = nullptr;
    QLabel* m_status = nullptr;
    CurveEditor* m_curves = nullptr;
    QTimer* m_timer = nullptr;
    QElapsedTimer m_clock;
};

}  // namespace isolab::app
