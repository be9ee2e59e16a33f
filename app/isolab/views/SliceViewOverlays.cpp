// SliceView: what is drawn over the slice — the dose wash, crosshair lines, isosurface contours and measurements.
#include "SliceView.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "vtk/VtkAdaptors.h"
#include "SliceViewPipeline.h"
#include "isolab/volume/MarchingSquares.h"

namespace isolab::app {

using detail::kContourZ;
using detail::kCrosshairZ;
using detail::kMeasurementZ;
using detail::LineLayer;
using detail::styleText;

void SliceView::setOverlay(const volume::Volume* overlay, double maxValue, const QString& units) {
    m_pipeline->overlay.setVolume(overlay, maxValue, units);
    updateOverlays();
    render();
}

void SliceView::setOverlayVisible(bool visible) {
    m_pipeline->overlay.setVisible(visible);
    updateOverlays();
    render();
}

bool SliceView::overlayShown() const {
    const auto& p = *m_pipeline;
    return p.overlay.hasVolume() && p.overlay.isVisible() && p.overlay.sampled() != nullptr && p.imageValid;
}

double SliceView::overlayValueAt(int x, int y) const { return m_pipeline->overlay.valueAt(x, y); }

void SliceView::setLabels(const volume::Volume* labels, const std::vector<LabelColour>& colours, double opacity) {
    m_pipeline->labels.setLabels(labels, colours, opacity);
    updateOverlays();
    render();
}

volume::Label SliceView::labelAt(int x, int y) const { return m_pipeline->labels.labelAt(x, y); }
int64_t SliceView::labelledPixels() const { return m_pipeline->labels.labelledPixels(); }

Vec3d SliceView::planeNormal() const {
    const auto& p = *m_pipeline;
    if (!p.slice) return {0, 0, 1};
    return geom::normalized(geom::cross(p.slice->rightMm, p.slice->downMm));
}

void SliceView::setBrushRadiusMm(double radius) {
    m_pipeline->brushRadiusMm = std::max(radius, 0.0);
    updateBrushCircle();
    render();
}

void SliceView::updateBrushCircle() {
    auto& p = *m_pipeline;
    const bool brush = p.tool == SliceTool::Paint || p.tool == SliceTool::Erase;
    if (!brush || !p.brushAt || !p.slice) {
        p.brushCircle.actor->VisibilityOff();
        return;
    }
    const auto& s = *p.slice;
    const Vec3d d = *p.brushAt - s.originMm;
    const auto c = worldOfPixel(geom::dot(d, s.rightMm) / s.pixelSizeMm, geom::dot(d, s.downMm) / s.pixelSizeMm);
    std::vector<std::array<double, 3>> circle;
    constexpr int kSegments = 48;
    for (int i = 0; i <= kSegments; ++i) {
        const double a = 2 * 3.14159265358979323846 * i / kSegments;
        circle.push_back({c[0] + p.brushRadiusMm * std::cos(a), c[1] + p.brushRadiusMm * std::sin(a), kMeasurementZ});
    }
    p.brushCircle.mapper->SetInputData(polyDataFromPolylines({circle}));
    p.brushCircle.actor->GetProperty()->SetColor(p.tool == SliceTool::Erase ? 1.0 : 1.0, p.tool == SliceTool::Erase ? 0.4 : 1.0,
                                                 p.tool == SliceTool::Erase ? 0.4 : 1.0);
    p.brushCircle.actor->VisibilityOn();
}

void SliceView::updateOverlays() {
    auto& p = *m_pipeline;
    p.overlay.update(p.slice && p.imageValid ? &*p.slice : nullptr);
    p.labels.update(p.slice && p.imageValid ? &*p.slice : nullptr);
    updateBrushCircle();
    updateCrosshairLines();
    updateContours();
    updateMeasurementGeometry();
}

void SliceView::updateCrosshairLines() {
    auto& p = *m_pipeline;
    if (!p.slice || !p.crosshairSet) {
        p.crosshairLines.actor->VisibilityOff();
        return;
    }
    const auto& s = *p.slice;
    const Vec3d d = p.crosshair - s.originMm;
    const double u = geom::dot(d, s.rightMm) / s.pixelSizeMm, v = geom::dot(d, s.downMm) / s.pixelSizeMm;
    const auto c = worldOfPixel(u, v);
    const double x0 = -0.5 * s.pixelSizeMm, x1 = (s.width - 0.5) * s.pixelSizeMm;
    const double y0 = -0.5 * s.pixelSizeMm, y1 = (s.height - 0.5) * s.pixelSizeMm;
    p.crosshairLines.mapper->SetInputData(polyDataFromPolylines({{{x0, c[1], kCrosshairZ}, {x1, c[1], kCrosshairZ}},
                                                                 {{c[0], y0, kCrosshairZ}, {c[0], y1, kCrosshairZ}}}));
    p.crosshairLines.actor->VisibilityOn();
}

void SliceView::updateContours() {
    auto& p = *m_pipeline;
    p.contourPolylines = 0;
    while (p.contourLayers.size() < p.contours.size()) {
        p.contourLayers.push_back(std::make_unique<LineLayer>());
        p.contourLayers.back()->init(p.renderer, 1, 1, 0, 1.5);
    }
    for (std::size_t i = 0; i < p.contourLayers.size(); ++i) {
        auto& layer = *p.contourLayers[i];
        if (i >= p.contours.size() || !p.slice) {
            layer.actor->VisibilityOff();
            continue;
        }
        const auto& spec = p.contours[i];
        const auto contours = volume::marchingSquares(*p.slice, spec.level, spec.saddle);
        std::vector<std::vector<std::array<double, 3>>> lines;
        lines.reserve(contours.polylines.size());
        for (const auto& polyline : contours.polylines) {
            auto& line = lines.emplace_back();
            line.reserve(polyline.size());
            for (const auto& q : polyline) {
                const auto w = worldOfPixel(q[0], q[1]);
                line.push_back({w[0], w[1], kContourZ});
            }
        }
        p.contourPolylines += static_cast<int>(lines.size());
        layer.mapper->SetInputData(polyDataFromPolylines(lines));
        layer.actor->GetProperty()->SetColor(spec.colour[0], spec.colour[1], spec.colour[2]);
        layer.actor->SetVisibility(!lines.empty());
    }
}

void SliceView::updateMeasurementGeometry() {
    auto& p = *m_pipeline;
    for (auto& label : p.measurementLabels) p.renderer->RemoveViewProp(label);
    p.measurementLabels.clear();
    p.visibleMeasurements = 0;
    if (!p.slice) {
        p.measurementLines.actor->VisibilityOff();
        return;
    }
    const auto& s = *p.slice;
    const Vec3d normal = geom::cross(s.rightMm, s.downMm);
    const double tolerance = 0.5 * p.range.stepMm + 1e-6;
    auto onPlane = [&](const Vec3d& q) { return std::abs(geom::dot(q - s.originMm, normal)) <= tolerance; };
    auto world = [&](const Vec3d& q) {
        const Vec3d d = q - s.originMm;
        const auto w = worldOfPixel(geom::dot(d, s.rightMm) / s.pixelSizeMm, geom::dot(d, s.downMm) / s.pixelSizeMm);
        return std::array<double, 3>{w[0], w[1], kMeasurementZ};
    };
    std::vector<std::vector<std::array<double, 3>>> lines;
    auto addLabel = [&](const std::array<double, 3>& at, const std::string& text) {
        auto label = vtkSmartPointer<vtkTextActor>::New();
        styleText(label, 14, 1.0, 0.9, 0.3);
        label->GetPositionCoordinate()->SetCoordinateSystemToWorld();
        label->GetPositionCoordinate()->SetValue(at[0], at[1], at[2]);
        label->SetInput(text.c_str());
        p.renderer->AddViewProp(label);
        p.measurementLabels.push_back(label);
    };
    for (const auto& m : p.measurements) {
        if (!std::all_of(m.pointsMm.begin(), m.pointsMm.end(), onPlane)) continue;
        ++p.visibleMeasurements;
        auto& line = lines.emplace_back();
        for (const auto& q : m.pointsMm) line.push_back(world(q));
        addLabel(line.back(), m.text());
    }
    if (!p.pendingPoints.empty()) {
        auto& line = lines.emplace_back();
        for (const auto& q : p.pendingPoints) line.push_back(world(q));
        if (line.size() == 1) {  // a single point: a small cross
            const double r = 3 * s.pixelSizeMm;
            const auto c = line[0];
            line = {{c[0] - r, c[1], c[2]}, {c[0] + r, c[1], c[2]}};
            lines.push_back({{c[0], c[1] - r, c[2]}, {c[0], c[1] + r, c[2]}});
        }
    }
    p.measurementLines.mapper->SetInputData(polyDataFromPolylines(lines));
    p.measurementLines.actor->SetVisibility(!lines.empty());
}

void SliceView::setContours(std::vector<ContourSpec> contours) {
    m_pipeline->contours = std::move(contours);
    updateContours();
    render();
}

int SliceView::contourPolylineCount() const { return m_pipeline->contourPolylines; }

void SliceView::setMeasurements(const std::vector<Measurement>& measurements) {
    m_pipeline->measurements = measurements;
    updateMeasurementGeometry();
    render();
}

int SliceView::visibleMeasurementCount() const { return m_pipeline->visibleMeasurements; }

}  // namespace isolab::app
