#pragma once
/// @file AnimationExport.h
/// @brief File ▸ Export Animation…: the 3-D view (its own VTK rendering, what the user sees) at
/// every frame of a span of scene time, into a video through a plugin's video exporter
/// (VideoExporter.h; the animation plugin's FFmpeg one) and/or a numbered PNG sequence
/// (frame_0000.png, ...). Each frame sets the scene time (PluginPanels::setTime, so the Timeline
/// and the 3-D view follow), renders the view and grabs its framebuffer. A size other than the
/// view's is a scaled grab: the view's picture scaled (smoothly) to cover the size and cropped at
/// the centre, never stretched; for an exact frame, size the 3-D view itself (View ▸ 1×1).
///
/// A QProgressDialog shows the frames and its Cancel stops the export. A cancelled or failed
/// export leaves no new file (the sink discards its unfinished video; the PNGs go to a temporary
/// folder moved into place at the end, geom's AtomicFolder) and the scene time is put back.
/// The ray-traced animation is the animate verb's (panel Render animation), not this.

#include <QObject>
#include <QSize>
#include <QString>

#include <functional>

#include "isolab/geom/Result.h"

class QAction;
class QImage;
class QProgressDialog;
class QWidget;

namespace isolab::plugin {
class Registry;
}

namespace isolab::app {

class PluginPanels;
class SurfaceView;

struct AnimationExportSettings {
    double startS = 0, endS = 10;  ///< the span of scene time, seconds; end > start
    double framesPerSecond = 24;   ///< > 0; frames at start, start + 1/fps, ... up to end
    QSize size;                    ///< pixels of the frames (even for a video)
    QString videoPath;             ///< a video file (any extension a loaded video exporter takes), or empty
    QString sequenceFolder;        ///< a folder for frame_0000.png, ..., or empty
    int quality = 18;              ///< the video's constant quality (VideoFormat::quality)
};

/// The frames a span holds: floor((end - start) × fps) + 1, the animate verb's count.
int animationFrameCount(const AnimationExportSettings& settings);

/// The checks of AnimationExport::run() (a message per problem: end not after start, fps not
/// above 0, no output, a span outside the Timeline's range [@p timelineStartS, @p timelineEndS],
/// no video exporter in @p registry, an extension none takes, an odd size for a video), writing nothing.
Status checkAnimationExport(const AnimationExportSettings& settings, const plugin::Registry& registry, double timelineStartS, double timelineEndS);

class AnimationExport : public QObject {
    Q_OBJECT
public:
    /// @p parent: the window the dialogs belong to.
    AnimationExport(PluginPanels& panels, SurfaceView& view, QWidget* parent);
    ~AnimationExport() override;

    /// "Export Animation…" (File menu): the dialog, then the export; errors go to the panels'
    /// error reporter (a dialog unless replaced).
    QAction* action() const { return m_action; }
    /// The dialog's defaults: the Timeline's range, 24 frames per second, the 3-D view's pixel
    /// size rounded down to even, the last outputs chosen.
    AnimationExportSettings defaults() const;
    /// checkAnimationExport against the loaded plugins and the Timeline.
    Status check(const AnimationExportSettings& settings) const;
    /// Exports with progress and Cancel; fails with "cancelled" when cancelled. Nothing is left
    /// behind by a failure, and the scene time is restored either way.
    Status run(const AnimationExportSettings& settings);
    /// The export's progress dialog while run() runs (its cancel() is the Cancel button), else null.
    QProgressDialog* progressDialog() const { return m_progress; }
    /// Called after frame @p index (from 0) is written, before the next (tests cancel from it).
    void setFrameObserver(std::function<void(int index)> observer) { m_observer = std::move(observer); }
    /// Opens the dialog; on OK runs the export and reports its outcome.
    void openDialog();

private:
    /// The 3-D view at the current time, @p size pixels, as an opaque RGBA8888 image.
    QImage frame(QSize size) const;

    PluginPanels& m_panels;
    SurfaceView& m_view;
    QWidget* m_parent;
    QAction* m_action = nullptr;
    QProgressDialog* m_progress = nullptr;
    std::function<void(int)> m_observer;
    QString m_lastVideo, m_lastFolder;
};

}  // namespace isolab::app
