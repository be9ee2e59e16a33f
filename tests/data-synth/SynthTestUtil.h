#pragma once
// Helpers shared by the data-synth tests.

#include <cmath>
#include <string>
#include <vector>

#include "isolab/synth/Phantom.h"
#include "isolab/synth/Shapes.h"

namespace synthtest {

using isolab::synth::Shape;
using isolab::synth::StructureTruth;
using isolab::synth::Vec3d;

inline std::vector<double> parameter(const StructureTruth& s, const std::string& name) {
    for (const auto& [key, values] : s.parameters)
        if (key == name) return values;
    return {};
}

inline Vec3d vec(const std::vector<double>& v) { return {v.at(0), v.at(1), v.at(2)}; }

/// Rebuilds the analytic solid of a structure from its truth parameters alone.
inline Shape shapeFromTruth(const StructureTruth& s) {
    const Vec3d c = vec(parameter(s, "centre_lps_mm"));
    if (s.shape == "sphere") return Shape::sphere(c, parameter(s, "radius_mm").at(0));
    const auto rotation = isolab::geom::Mat3d::fromColumns(vec(parameter(s, "axis_x_lps")), vec(parameter(s, "axis_y_lps")),
                                                           vec(parameter(s, "axis_z_lps")));
    if (s.shape == "ellipsoid") return Shape::ellipsoid(c, vec(parameter(s, "radii_mm")), rotation);
    if (s.shape == "torus")
        return Shape::torus(c, parameter(s, "major_radius_mm").at(0), parameter(s, "minor_radius_mm").at(0), rotation);
    if (s.shape == "capped_torus")
        return Shape::cappedTorus(c, parameter(s, "major_radius_mm").at(0), parameter(s, "minor_radius_mm").at(0),
                                  parameter(s, "arc_half_angle_rad").at(0), rotation);
    const auto axes = parameter(s, "semi_axes_mm");
    return Shape::ellipticCylinder(c, axes.at(0), axes.at(1), parameter(s, "half_length_mm").at(0), rotation);
}

/// The value the layered phantom should hold at a patient position (no noise, before rounding).
inline double expectedValue(const isolab::synth::Truth& truth, const Vec3d& p) {
    double v = truth.backgroundValue;
    for (const auto& s : truth.structures)
        v += (s.value - v) * isolab::synth::edgeCoverage(shapeFromTruth(s).signedDistanceMm(p), truth.edgeHalfWidthMm);
    return v;
}

}  // namespace synthtest
