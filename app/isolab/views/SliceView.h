#pragma once
/// @file SliceView.h
/// @brief One patient-plane slice of the document's volume (axial, coronal or sagittal), in true
/// physical proportions and the radiological convention of SliceImage.h, with orientation labels at
/// the edges, "axial 57/120  z = 12.5 mm" in the corner, the linked crosshair, a probe (value and
/// LPS mm under the cursor), isosurface contours and measurements. VTK stays in the .cpp.
///
/// Mouse and keys (Navigate tool): wheel, PageUp/PageDown and arrows step one voxel along the axis;
/// left click or shift-move sets the crosshair; left drag changes window/level; ctrl-wheel or
/// right drag zooms; middle drag pans; double click asks for the view to be maximised. The
/// Distance and Angle tools place 2 or 3 points with left clicks.
///
/// Oblique mode (setOblique): the plane of the view's axis turned about the screen's vertical and
/// horizontal axes (obliquePlane, SliceNavigation.h) through the crosshair, resliced with
/// volume::resliceOblique. Alt + left drag turns it (right/left about the vertical, down/up about
/// the horizontal, 0.25° a pixel), Alt + arrows by 5°; the wheel and PageUp/PageDown move the
/// plane (and the crosshair) along its normal.

#include <QImage>
#include <QPointF>
#include <QWidget>

#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "core/ViewerState.h"
#include "isolab/volume/MarchingSquares.h"
#include "isolab/volume/SliceImage.h"
#include "SliceLabels.h"

namespace isolab::app {

/// Navigate, the measurement tools, and the segmentation tools: Paint and Erase drag a brush
/// (paintStroke), Seed clicks a seed point (seedPicked).
enum class SliceTool { Navigate, Distance, Angle, Paint, Erase, Seed };

/// An isosurface contour to draw: the level, the line colour (RGB in [0, 1]) and the face saddle
/// rule of the surface's method (MC33: the asymptotic decider, so contour and surface agree).
struct ContourSpec {
    double level = 0;
    std::array<double, 3> colour{1, 1, 0};
    volume::SaddleRule saddle = volume::SaddleRule::AsymptoticDecider;
};

class SliceView : public QWidget {
    Q_OBJECT
public:
    explicit SliceView(volume::SliceAxis axis, QWidget* parent = nullptr);
    ~SliceView() override;

    volume::SliceAxis axis() const { return m_axis; }

    /// Oblique mode on or off (off: the patient plane of axis()).
    void setOblique(bool on);
    bool isOblique() const;
    /// Rotation of the oblique plane, degrees (wrapped to (−180, 180]); the view updates when oblique.
    void setObliqueAngles(double aboutVerticalDegrees, double aboutHorizontalDegrees);
    std::array<double, 2> obliqueAngles() const;

    /// Shows a volume (copied: voxels are shared) at its centre slice; nullptr clears the view.
    /// intensitySpan (max − min of the data) scales window/level drags; 0: four windows.
    void setVolume(const volume::Volume* volume, double window, double level, double intensitySpan = 0);
    void setWindowLevel(double window, double level);
    WindowLevel windowLevel() const;

    int sliceIndex() const;
    int sliceCount() const;
    void setSliceIndex(int index);
    void stepSlice(int delta);
    /// The corner caption as shown ("axial 57/120  z = 12.5 mm"), empty without a volume.
    QString caption() const;
    /// Text in the top right corner (patient and series lines; MainWindow leaves out what the
    /// "hide patient details" switch hides); empty hides it.
    void setInfoText(const QString& text);
    QString infoText() const;
    /// The slice as resampled (null without a volume).
    const volume::SliceImage* slice() const;

    /// Moves to the slice through p (LPS mm) and draws the crosshair lines through it.
    void setCrosshair(const Vec3d& p);
    Vec3d crosshair() const;
    void setContours(std::vector<ContourSpec> contours);
    /// Number of contour polylines drawn on the current slice.
    int contourPolylineCount() const;
    void setMeasurements(const std::vector<Measurement>& measurements);
    /// Measurements drawn on the current slice (those with every point within half a slice step).
    int visibleMeasurementCount() const;
    void setTool(SliceTool tool);
    SliceTool tool() const;

    /// Zoom factor relative to "fit" (1) and pan of the view centre, mm on the screen.
    double zoom() const;
    void setZoom(double zoom);
    QPointF panMm() const;
    void setPanMm(const QPointF& pan);
    /// Fit the slice to the view again (zoom 1, no pan).
    void resetView();

    /// LPS mm of a point of renderWidget() (widget pixels) on the slice plane; nullopt without a slice.
    std::optional<Vec3d> patientAtWidget(const QPointF& position) const;
    /// Widget pixel position of an LPS point projected on the slice plane.
    QPointF widgetAtPatient(const Vec3d& p) const;
    /// The probe line as shown ("L 12.3  P −4.0  S 20.5 mm   value 40 HU"), empty before any probe.
    QString probeText() const;
    /// Whether values are HU (CT): the probe says "HU".
    void setUnitsHu(bool hu);

    /// A volume washed over the slices in colour (an RT dose on its CT); nullptr removes it. The
    /// overlay keeps its own exact geometry: it is resampled on each slice's pixels.
    void setOverlay(const volume::Volume* overlay, double maxValue, const QString& units);
    void setOverlayVisible(bool visible);
    bool overlayShown() const;  ///< an overlay is set, visible and drawn on the current slice
    /// The overlay's value at a pixel of slice() (NaN outside it or without an overlay).
    double overlayValueAt(int x, int y) const;

    /// A label map drawn over the slices (its own exact geometry, nearest voxel), the segments in
    /// @p colours shown at @p opacity with opaque outlines; nullptr removes it.
    void setLabels(const volume::Volume* labels, const std::vector<LabelColour>& colours, double opacity);
    /// The label shown at a pixel of slice() (0: none).
    volume::Label labelAt(int x, int y) const;
    /// Pixels of the current slice that show a segment.
    int64_t labelledPixels() const;
    /// The unit normal of the slice plane (towards the viewer's back: right × down).
    Vec3d planeNormal() const;
    /// The brush circle's radius (Paint and Erase tools), mm on the slice.
    void setBrushRadiusMm(double radius);

    /// Renders now and returns the view's pixels (the OpenGL framebuffer, not QWidget::grab).
    QImage grabImage();
    /// The OpenGL child that shows the slice (for placing grabImage() in a window capture).
    QWidget* renderWidget() const;
    void render();

signals:
    void sliceChanged(int index);
    void crosshairRequested(const isolab::geom::Vec3d& p);
    void probed(const QString& text);
    /// During a left drag: the window/level to show now.
    void windowLevelDragged(const isolab::app::WindowLevel& wl);
    /// At the end of a left drag: from start to end (one undo step).
    void windowLevelDragFinished(const isolab::app::WindowLevel& start, const isolab::app::WindowLevel& end);
    void maximiseRequested();
    void measurementCompleted(const isolab::app::Measurement& m);
    /// The oblique plane was turned by the mouse or the keys.
    void obliqueAnglesChanged(double aboutVerticalDegrees, double aboutHorizontalDegrees);
    /// Paint and Erase tools: a left press (phase 0), each move while pressed (1) and the release
    /// (2), at patient point @p p on the slice with the slice's normal.
    void paintStroke(const isolab::geom::Vec3d& p, const isolab::geom::Vec3d& normal, int phase);
    /// Seed tool: a left click at patient point @p p.
    void seedPicked(const isolab::geom::Vec3d& p);
    /// Any mouse press: this view becomes the current one.
    void activated();

protected:
    bool eventFilter(QObject* watched, QEvent* event) override;

private:
    void updateSlice();
    void updateObliqueSlice();
    void rotateOblique(double dVerticalDegrees, double dHorizontalDegrees);
    void fitCamera();
    void updateOverlays();
    void updateCrosshairLines();
    void updateContours();
    void updateMeasurementGeometry();
    void updateBrushCircle();
    void probeAt(const QPointF& position);
    bool handleMouse(QEvent* event);
    /// World (screen mm, y up) of a slice pixel (x right, y down) and back.
    std::array<double, 2> worldOfPixel(double x, double y) const;

    struct Pipeline;
    volume::SliceAxis m_axis;
    std::unique_ptr<Pipeline> m_pipeline;
};

}  // namespace isolab::app
