#pragma once
/// @file SegmentEditor.h
/// @brief The Segmentation dock (View ▸ Segmentation): the open volume's label map layer
/// (LabelMapDocument.h) and the tools that edit it, each one undo step on the window's stack:
/// paint and erase brushes in the slice views (a disc in the slice, or a ball in 3-D, radius in mm),
/// threshold, region growing from a seed clicked in a slice (connected threshold or confidence
/// connected), keep the largest island, remove small islands, open, close, fill between slices.
/// It lists the segments (name, colour, visibility) with their statistics from the true geometry
/// (volume in ml, mean, min and max), adds a surface per segment to the scene (multi-label surface
/// nets: neighbours share their boundaries exactly), and exports the label map (NIfTI, NRRD,
/// MetaImage) and the surfaces (STL, PLY, OBJ). Long tools run on a worker thread with progress and
/// Cancel; a cancelled or failed tool changes nothing.

#include <QDockWidget>

#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "core/BackgroundJob.h"
#include "core/Document.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTableWidget;

namespace isolab::app {

class PluginPanels;
class SliceView;
enum class SliceTool;

class SegmentEditor : public QDockWidget {
    Q_OBJECT
public:
    SegmentEditor(Document& document, PluginPanels& panels, std::array<SliceView*, 3> views, QWidget* parent = nullptr);
    ~SegmentEditor() override;

    // The tools, as the buttons run them (for tests and scripts). Each returns false, with the
    // reason in statusText(), when it cannot start (no volume, no segment chosen, bad values).
    /// Adds the label map node with one segment (one undo step); true when there is one already.
    bool newSegmentation();
    /// Adds a segment with the next free label and makes it current.
    bool addSegment();
    /// Clears the current segment's voxels and removes it from the list.
    bool removeSegment();
    void setCurrentLabel(volume::Label label);
    volume::Label currentLabel() const;
    void setBrushRadiusMm(double radius);
    void setBrush3d(bool ball);
    void setOnlyBackground(bool on);
    /// The threshold and region growing interval.
    void setRange(double lower, double upper);
    bool applyThreshold();
    /// Region growing from @p seedMm (LPS) with the chosen method (0: connected threshold, 1: confidence).
    bool growFrom(const Vec3d& seedMm);
    void setGrowMethod(int method);
    bool keepLargest();
    bool removeSmall(int minVoxels);
    bool openSegment(double radiusMm);
    bool closeSegment(double radiusMm);
    bool fillBetween();
    /// Adds one mesh node per segment (with its colour) to the scene, smoothing iterations as set.
    bool makeSurfaces(int smoothing = 10);
    /// NIfTI, NRRD or MetaImage by extension, or ".dcm": a DICOM SEG of the image (the segments'
    /// names and colours; anonymised when asked or when patient details are hidden).
    Status exportLabelMap(const QString& path);
    void setAnonymiseExports(bool on);
    /// Writes one mesh per segment: @p path for a single segment, else "<stem>-<label><ext>".
    Status exportSurfaces(const QString& path, int smoothing = 10);
    /// Paint (0) or erase (1) in the slice views; -1: the Navigate tool again.
    void useBrush(int mode);

    bool busy() const;
    QString statusText() const;
    /// The statistics rows as shown ("1  Segment 1  12.34 ml  mean 40.0  min 10  max 80").
    QStringList statisticsRows() const;

signals:
    /// A tool's job is over (done, failed or cancelled) and the statistics are up to date.
    void idle();
    /// The slice views should use this tool (MainWindow::setTool).
    void toolRequested(isolab::app::SliceTool tool);

private:
    void buildUi();
    void syncFromDocument();
    void syncViews(const volume::Volume* labels);
    void refreshStatistics();
    void onPaintStroke(int view, const Vec3d& p, const Vec3d& normal, int phase);
    void onSeedPicked(const Vec3d& p);
    using Edit = std::function<Result<int64_t>(volume::Volume& labels, JobContext& job)>;
    /// Runs @p edit on a copy of the label map on the worker thread; on success pushes the new map
    /// as one undo step named @p text.
    bool runEdit(const QString& text, Edit edit);
    bool ready(bool needsSegment = true);
    void setStatus(const QString& text);
    void pushSegments(std::vector<SegmentInfo> segments, const QString& text, std::shared_ptr<const volume::Volume> voxels = nullptr);

    Document& m_document;
    PluginPanels& m_panels;
    std::array<SliceView*, 3> m_views;
    BackgroundJob m_job;
    BackgroundJob m_statsJob;
    std::vector<volume::SegmentStatistics> m_statistics;
    std::shared_ptr<volume::Volume> m_stroke;  ///< the map a brush stroke paints into, until release
    int64_t m_strokeChanged = 0;
    bool m_syncing = false;
    QString m_status;

    QTableWidget* m_table = nullptr;
    QPushButton* m_newButton = nullptr;
    QPushButton* m_paintButton = nullptr;
    QPushButton* m_eraseButton = nullptr;
    QDoubleSpinBox* m_radius = nullptr;
    QCheckBox* m_ball = nullptr;
    QCheckBox* m_onlyBackground = nullptr;
    QDoubleSpinBox* m_lower = nullptr;
    QDoubleSpinBox* m_upper = nullptr;
    QComboBox* m_growMethod = nullptr;
    QPushButton* m_seedButton = nullptr;
    QSpinBox* m_minVoxels = nullptr;
    QDoubleSpinBox* m_morphRadius = nullptr;
    QSpinBox* m_smoothing = nullptr;
    QDoubleSpinBox* m_opacity = nullptr;
    QCheckBox* m_anonymise = nullptr;
    QProgressBar* m_progress = nullptr;
    QPushButton* m_cancel = nullptr;
    QLabel* m_statusLabel = nullptr;
};

}  // namespace isolab::app
