#include "SliceNavigation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace isolab::app {

double SliceRange::positionMm(int index) const {
    const int i = std::clamp(index, 0, count - 1);
    return std::min(maxMm, minMm + i * stepMm);
}

int SliceRange::indexOf(double position) const {
    if (!(stepMm > 0)) return 0;
    const auto i = static_cast<int>(std::lround((position - minMm) / stepMm));
    return std::clamp(i, 0, count - 1);
}

SliceRange sliceRange(const volume::Volume& volume, volume::SliceAxis axis) {
    SliceRange r;
    if (volume.empty()) return r;
    const auto normal = volume::sliceAxisNormal(axis);
    const auto extent = volume::patientExtentAlong(volume, normal);
    r.minMm = std::min(extent[0], extent[1]);
    r.maxMm = std::max(extent[0], extent[1]);

    // The voxel axis that moves most along the normal defines one step.
    const auto& dims = volume.dims();
    const auto jacobian = volume.geometry.jacobian(dims[2] / 2, dims[2]);
    double best = 0;
    for (int c = 0; c < 3; ++c) {
        if (dims[static_cast<std::size_t>(c)] < 2) continue;
        best = std::max(best, std::abs(geom::dot(jacobian.column(c), normal)));
    }
    if (best > 1e-9) r.stepMm = best;
    else r.stepMm = std::max(1e-3, r.maxMm - r.minMm);
    r.count = std::max(1, static_cast<int>(std::lround((r.maxMm - r.minMm) / r.stepMm)) + 1);
    return r;
}

const char* sliceAxisCoordinate(volume::SliceAxis axis) {
    switch (axis) {
    case volume::SliceAxis::Axial: return "z";
    case volume::SliceAxis::Coronal: return "y";
    case volume::SliceAxis::Sagittal: return "x";
    }
    return "?";
}

std::string sliceCaption(volume::SliceAxis axis, const SliceRange& range, int index) {
    char text[128];
    std::snprintf(text, sizeof text, "%s %d/%d  %s = %.1f mm", volume::sliceAxisName(axis), index + 1, range.count,
                  sliceAxisCoordinate(axis), range.positionMm(index));
    return text;
}

ObliquePlane obliquePlane(volume::SliceAxis base, double aboutVerticalDegrees, double aboutHorizontalDegrees) {
    const auto screen = volume::sliceAxisScreen(base);
    const Vec3d right0 = screen[0], down0 = screen[1], normal0 = volume::sliceAxisNormal(base);
    const double a = aboutVerticalDegrees * std::numbers::pi / 180, b = aboutHorizontalDegrees * std::numbers::pi / 180;
    // About the vertical (down0): right and normal turn, down stays.
    const Vec3d right1 = right0 * std::cos(a) + normal0 * std::sin(a);
    const Vec3d normal1 = normal0 * std::cos(a) - right0 * std::sin(a);
    // About the new horizontal (right1): down and normal turn, right stays.
    const Vec3d down2 = down0 * std::cos(b) + normal1 * std::sin(b);
    const Vec3d normal2 = normal1 * std::cos(b) - down0 * std::sin(b);
    return {right1, down2, normal2};
}

std::string obliqueCaption(double aboutVerticalDegrees, double aboutHorizontalDegrees, const Vec3d& c) {
    char text[160];
    std::snprintf(text, sizeof text, "oblique %.1f° / %.1f°  centre (%.1f, %.1f, %.1f) mm", aboutVerticalDegrees, aboutHorizontalDegrees, c.x,
                  c.y, c.z);
    return text;
}

}  // namespace isolab::app
