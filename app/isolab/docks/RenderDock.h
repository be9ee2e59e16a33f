#pragma once
/// @file RenderDock.h
/// @brief The "Render" dock: the current scene (the document's visible isosurfaces and the plugin
/// panels' models) rendered by a plugin's scene renderer (the ray tracer) from the 3-D view's
/// camera, off the GUI thread, tile by tile into a progressive preview; beside the 3-D view it shows
/// ray tracing and scan conversion (VTK) of the same scene from the same camera.
///
/// A render reads a copy of the scene (meshes shared, immutable); it never changes the document. A
/// cancelled or failed render leaves the previous image; errors show in the dock's status line.

#include <QDockWidget>
#include <QImage>
#include <QString>

#include <memory>
#include <string>
#include <vector>

#include "core/BackgroundJob.h"
#include "core/ViewerState.h"
#include "isolab/geom/Result.h"
#include "isolab/plugin/Scene.h"
#include "isolab/plugin/SceneRenderer.h"

class QAction;
class QCheckBox;
class QComboBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QSpinBox;

namespace isolab::plugin {
class Context;
class Registry;
}  // namespace isolab::plugin

namespace isolab::app {

class Document;
class SurfaceView;

/// The scene a render draws: a copy of the document's scene (the volume node with its isosurface
/// layers and their materials; the plugins' primitive, csg, mesh... nodes with their materials,
/// lights and transforms), where each mesh without a material of its own or an ancestor's gets one
/// in the colour the 3-D view draws it in, and empty meshes are hidden. Fails only when the scene
/// is not a well-formed tree.
Result<plugin::Scene> assembleRenderScene(const plugin::Scene& scene);

/// The 3-D view's VTK camera as a renderer camera: position, focal point (target), view-up and
/// the vertical view angle, unchanged (both are right-handed with +up at the top).
plugin::RenderView renderViewFromCamera(const CameraState& camera);

/// An 8-bit sRGB RGBA render as a QImage (Format_RGBA8888, row 0 at the top).
QImage imageFromRender(const plugin::RenderedImage& image);

class RenderDock : public QDockWidget {
    Q_OBJECT
public:
    /// Renders @p document's scene; @p registry: where the scene renderers come from (the
    /// process's plugin host's). Both are kept by reference and must outlive the dock.
    RenderDock(Document& document, SurfaceView* view, const plugin::Registry& registry, QWidget* parent = nullptr);
    ~RenderDock() override;

    /// "Ray trace view" (Ctrl+R): shows the dock and renders.
    QAction* renderAction() const { return m_renderAction; }
    /// "Cancel render" (Esc in the dock).
    QAction* cancelAction() const { return m_cancelAction; }

    /// Whether any loaded plugin offers a scene renderer.
    bool hasRenderer() const;
    /// Picks the renderer by id; false when there is none of that id.
    bool setRenderer(const std::string& id);
    std::string rendererId() const;
    /// Render size in pixels; matching the 3-D view (the default) follows its pixel size.
    void setMatchViewSize(bool match);
    bool matchViewSize() const;
    void setRenderSize(int width, int height);  ///< also stops matching the view
    /// The size the next render has (the 3-D view's pixel size when matching it).
    QSize renderSize() const;
    /// The scene time renders are made at (the Timeline dock's; SceneTime.h).
    void setTime(double seconds) { m_time = seconds; }
    double time() const { return m_time; }
    /// 1 to 4: N×N samples per pixel.
    void setSamplesPerAxis(int n);
    int samplesPerAxis() const;

    /// The request the next render makes: size, antialiasing, the 3-D view's camera, headlight.
    plugin::RenderRequest currentRequest() const;
    /// The scene the next render draws (assembleRenderScene of the document and the models).
    Result<plugin::Scene> currentScene() const;

    /// Starts a render (cancelling one in progress); false, with the reason in the status line,
    /// when it cannot start (no renderer, nothing to draw, bad scene).
    bool startRender();
    /// Stops the render in progress: its tiles and result are dropped, the previous image is shown.
    void cancelRender();
    bool rendering() const { return m_job.isRunning(); }

    /// The last finished render (null before the first).
    const QImage& image() const { return m_image; }
    /// What the preview shows now: the render in progress, or the last image.
    const QImage& preview() const { return m_preview; }
    /// Seconds and rays of the last finished render (0 before).
    double lastSeconds() const { return m_lastSeconds; }
    std::uint64_t lastRays() const { return m_lastRays; }
    QString statusText() const;
    /// Writes the last image as PNG atomically (temporary file, then rename).
    Status saveImage(const QString& path) const;
    /// The scene the next render draws with the 3-D view's camera as a camera node (and, when it
    /// has no light, a point light at the camera: the headlight), as a document scene file
    /// (atomic): `isolab-cli render FILE --width W --height H` and isolab-view draw the same picture.
    Status exportScene(const QString& path) const;
    /// "Export scene…" (Render menu): asks for a file and exports.
    QAction* exportAction() const { return m_exportAction; }

signals:
    /// A finished tile was copied into the preview (rect in image pixels).
    void tileShown(const QRect& rect);
    /// A render ended: ok when its image is shown; false when it failed or was cancelled.
    void renderFinished(bool ok);

private:
    double m_time = 0;
    void refreshRenderers();
    void updateSizeControls();
    void setBusy(bool busy);
    void setStatus(const QString& text, bool error = false);
    void showTile(quint64 generation, const QRect& rect, const QImage& pixels);
    void finishRender(quint64 generation, const Result<plugin::RenderedImage>& result, const QStringList& warnings);
    void saveDialog();
    void exportDialog();

    Document& m_document;
    SurfaceView* m_view;
    const plugin::Registry& m_registry;

    class Preview;
    Preview* m_previewWidget = nullptr;
    QComboBox* m_rendererBox = nullptr;
    QCheckBox* m_matchView = nullptr;
    QSpinBox* m_width = nullptr;
    QSpinBox* m_height = nullptr;
    QComboBox* m_antialias = nullptr;
    QPushButton* m_renderButton = nullptr;
    QPushButton* m_cancelButton = nullptr;
    QPushButton* m_saveButton = nullptr;
    QProgressBar* m_progress = nullptr;
    QLabel* m_status = nullptr;
    QAction* m_renderAction = nullptr;
    QAction* m_cancelAction = nullptr;
    QAction* m_exportAction = nullptr;

    QImage m_image;    ///< last finished render
    QImage m_preview;  ///< shown: the render in progress or m_image
    double m_lastSeconds = 0;
    std::uint64_t m_lastRays = 0;
    quint64 m_generation = 0;  ///< of the current render; tiles and results of older ones are dropped
    std::shared_ptr<plugin::Context> m_context;  ///< of the render in progress

    // Last: destroyed (its thread joined) before what the render reports to.
    BackgroundJob m_job;
};

}  // namespace isolab::app
