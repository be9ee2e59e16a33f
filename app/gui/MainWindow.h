#pragma once
/// @file MainWindow.h
/// @brief The Isolab main window: axial, coronal and sagittal slice views and the 3-D view in a
/// 2×2 grid, the geometry report dock, a warning banner, and loading / isosurface extraction on
/// worker threads with progress in the status bar.

#include <QImage>
#include <QMainWindow>

#include <array>
#include <filesystem>
#include <optional>

#include "../core/BackgroundJob.h"
#include "../core/Document.h"

class QDoubleSpinBox;
class QLabel;
class QProgressBar;

namespace isolab::app {

class GeometryReportPanel;
class SliceView;
class SurfaceView;

class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    explicit MainWindow(QWidget* parent = nullptr);
    ~MainWindow() override;

    /// Isosurface level for the next loads instead of the volume's default.
    void setLevelOverride(std::optional<double> level) { m_levelOverride = level; }
    /// Screenshot mode: once the data is loaded and the isosurface is done, saves the window to
    /// path and exits the event loop with 0 (3 when the data cannot be read, 1 when a view stays
    /// black). Errors go to stderr instead of message boxes.
    void setScreenshotPath(const QString& path);
    /// Screenshot mode without data: takes the screenshot once the window is on screen.
    void scheduleScreenshot();

    /// Loads a volume file or DICOM folder in the background; on failure the previous data stays.
    void openPath(const QString& path);

    /// The whole window with every OpenGL view's framebuffer composed in. problem is set when a
    /// view came out black.
    QImage captureWindow(QString* problem = nullptr);

private:
    void openFileDialog();
    void openDicomDialog();
    void onLoaded(const std::filesystem::path& path, const Result<LoadedData>& result);
    void showVolume();
    void startSurface(double level);
    void onSurface(const Result<Surface>& result);
    void updateBanner();
    void updateProgress();
    void reportError(const QString& title, const QString& text);
    void finishScreenshot(int attempt);

    Document m_document;
    std::array<SliceView*, 3> m_sliceViews{};
    SurfaceView* m_surfaceView = nullptr;
    GeometryReportPanel* m_reportPanel = nullptr;
    QLabel* m_banner = nullptr;
    QLabel* m_statusText = nullptr;
    QProgressBar* m_progress = nullptr;
    QDoubleSpinBox* m_levelBox = nullptr;

    std::optional<double> m_levelOverride;
    QString m_screenshotPath;
    bool m_screenshotPending = false;

    // Declared last: destroyed (threads joined) before the document and views they report to.
    BackgroundJob m_loadJob;
    BackgroundJob m_surfaceJob;
};

}  // namespace isolab::app
