#include "ViewerState.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

namespace isolab::app {

const std::vector<SurfacePreset>& ctSurfacePresets() {
    static const std::vector<SurfacePreset> presets{
        {"Skin", -500, {0.96, 0.78, 0.66}, 0.45},
        {"Bone", 300, {0.93, 0.87, 0.76}, 1.0},
    };
    return presets;
}

const std::vector<WindowLevelPreset>& ctWindowLevelPresets() {
    static const std::vector<WindowLevelPreset> presets{
        {"CT brain", {80, 40}},
        {"CT soft tissue", {400, 40}},
        {"CT lung", {1500, -600}},
        {"CT bone", {1800, 400}},
    };
    return presets;
}

WindowLevel percentileWindowLevel(const IntensityStats& stats) {
    if (!stats.valid) return {};
    double window = stats.p99 - stats.p1;
    if (!(window > 0)) window = stats.max - stats.min;
    if (!(window > 0)) window = 1;
    return {window, 0.5 * (stats.p1 + stats.p99)};
}

WindowLevel dragWindowLevel(const WindowLevel& start, double dx, double dy, double viewPixels, double range) {
    const double perPixel = (range > 0 ? range : 1.0) / std::max(1.0, viewPixels);
    WindowLevel wl;
    wl.window = std::max(1e-3 * perPixel, start.window + dx * perPixel);
    wl.level = start.level + dy * perPixel;
    return wl;
}

double Measurement::value() const {
    if (!complete()) return std::numeric_limits<double>::quiet_NaN();
    if (kind == Kind::Distance) return geom::norm(pointsMm[1] - pointsMm[0]);
    const Vec3d a = pointsMm[0] - pointsMm[1], b = pointsMm[2] - pointsMm[1];
    const double na = geom::norm(a), nb = geom::norm(b);
    if (!(na > 0) || !(nb > 0)) return std::numeric_limits<double>::quiet_NaN();
    const double c = std::clamp(geom::dot(a, b) / (na * nb), -1.0, 1.0);
    return std::acos(c) * 180.0 / std::numbers::pi;
}

std::string Measurement::text() const {
    char buffer[64];
    if (kind == Kind::Distance) std::snprintf(buffer, sizeof buffer, "%.2f mm", value());
    else std::snprintf(buffer, sizeof buffer, "%.1f\xC2\xB0", value());
    return buffer;
}

const char* viewLayoutName(ViewLayout layout) {
    switch (layout) {
    case ViewLayout::Grid2x2: return "2x2";
    case ViewLayout::Single: return "1x1";
    case ViewLayout::OneByThree: return "1x3";
    }
    return "2x2";
}

std::optional<ViewLayout> viewLayoutFromName(const std::string& name) {
    for (auto layout : {ViewLayout::Grid2x2, ViewLayout::Single, ViewLayout::OneByThree})
        if (name == viewLayoutName(layout)) return layout;
    return std::nullopt;
}

MeshReport meshReport(const geom::TriangleMesh& mesh) {
    MeshReport r;
    r.triangles = mesh.triangles.size();
    r.vertices = mesh.positions.size();
    r.topology = geom::analyseTopology(mesh);
    r.areaMm2 = geom::surfaceAreaMm2(mesh);
    r.volumeMm3 = geom::enclosedVolumeMm3(mesh);
    return r;
}

}  // namespace isolab::app
