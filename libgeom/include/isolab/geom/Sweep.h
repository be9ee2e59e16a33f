#pragma once
/// @file Sweep.h
/// @brief Generative models (course notes 8.1): the general sweep of a planar cross-section along a
/// path curve with twist and scale, and its two special cases, extrusion (a straight path) and the
/// surface of revolution (a circular path), converted to polygons as in 8.1.2: the section is placed
/// at every path sample and consecutive copies are joined by quads split into triangles.
///
/// Output: an indexed TriangleMesh, counter-clockwise seen from outside, vertex normals from the
/// faces (MeshNormals.h). Closed sections swept along open paths are capped at both ends (ear-clipped
/// section polygons sharing the rim vertices), so the result is watertight; closed paths give tubes
/// without caps (also watertight).
///
/// Bad input (degenerate sections, paths and profiles) is a failed Result whose diagnostic names
/// the offending index ("path vertex 3", "section edges 2 and 7").

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "isolab/geom/Curve.h"
#include "isolab/geom/Point2.h"
#include "isolab/geom/Result.h"
#include "isolab/geom/TriangleMesh.h"
#include "isolab/geom/Vector3.h"

namespace isolab::geom {

/// A planar cross-section in its (u, v) plane, mm: a polygon (closed, counter-clockwise; clockwise
/// input is reversed with a warning) or an open polyline (an open surface, no caps).
struct CrossSection {
    std::vector<Point2> points;
    bool closed = true;
};

/// A regular n-gon of @p radius about the origin of the (u, v) plane, counter-clockwise (the circle
/// for a sweep).
CrossSection circleSection(double radius, int segments);

/// How the section plane is oriented along the path (course notes 8.1, "Normal vector direction").
enum class SweepFrames {
    /// Rotation-minimising frames by double reflection (Wang, Jüttler, Zheng, Liu: "Computation of
    /// rotation minimizing frames", ACM TOG 27(1), 2008): the section plane stays perpendicular to the
    /// path and does not spin or flip about it.
    RotationMinimising,
    /// The first frame everywhere: the section is translated without turning (a translational sweep).
    Fixed,
};

struct SweepOptions {
    /// Minimum number of path samples (Curve::sampleParameters); 0: the curve's default, i.e. a
    /// polyline's vertices alone, or Curve::kDefaultSamples for smooth curves. Subdivide straight
    /// polylines to give twist and scale room to act.
    int pathSamples = 0;
    /// Rotation of the section about the path tangent at the end of the path, radians, applied
    /// linearly in arc length (twistAt overrides). For closed paths use multiples of 2π / symmetry.
    double twistRadians = 0;
    /// Section scale at the start and end of the path, linear in arc length (scaleAt overrides).
    double startScale = 1, endScale = 1;
    /// Optional twist (radians) and scale as functions of the arc-length fraction s in [0, 1].
    std::function<double(double)> twistAt{};
    std::function<double(double)> scaleAt{};
    SweepFrames frames = SweepFrames::RotationMinimising;
    /// The section's u axis at the start of the path; projected onto the plane normal to the
    /// tangent. Zero: a perpendicular chosen from the tangent (x for a path along z).
    Vector3 initialU{0, 0, 0};
    /// At polyline corners, stretch the section across the bend by 1/cos(half the turn), the mitre
    /// joint that keeps the tube's width constant.
    bool mitreCorners = true;
    /// Cap the ends when the section is closed and the path open.
    bool capped = true;
};

/// The general sweep: the section's (u, v) plane is carried along @p path with u, v on the frame
/// axes (the path tangent is the section normal u × v), rotated by the twist and scaled.
/// Fails for: fewer than 3 section points (2 when open), a zero-length section edge, a self-
/// intersecting or zero-area section, a path with a zero-length segment, a cusp (a turn of 179° or
/// more at a vertex), or a bend so tight for the section's size that consecutive copies of the
/// section would cross (then the tube would self-intersect).
Result<TriangleMesh> sweep(const CrossSection& section, const Curve& path, const SweepOptions& options = {});

/// Extrusion (course notes Figure 21): the section in the plane z = 0 (u = x, v = y) swept straight
/// along +z to z = height in @p segments steps, with optional twist and end scale.
struct ExtrusionSpec {
    double height = 1;  ///< mm, > 0
    int segments = 1;
    double twistRadians = 0;
    double endScale = 1;
    bool capped = true;
};
Result<TriangleMesh> extrude(const CrossSection& section, const ExtrusionSpec& spec);

/// Surface of revolution (course notes Figure 20): a profile in the (r, z) half-plane (Point2 x = r
/// ≥ 0, y = z), revolved about the z axis by @c angleRadians in @c segments steps.
///
/// Profile points on the axis (r = 0) become single pole vertices. A closed profile must not touch
/// the axis (a torus-like solid); it is oriented counter-clockwise in (r, z) (reversed with a warning).
/// An open profile faces to the right of its direction of travel in the (r, z) plane (upward at r >
/// 0 faces away from the axis); with both ends on the axis it is oriented like the closed polygon
/// it forms with the axis. Full revolutions of open profiles are capped at off-axis ends (discs
/// about the axis) when @c capped, so they are watertight. Fails for r < 0, zero-length or crossing
/// profile segments, and closed profiles touching the axis, naming the profile point.
struct RevolutionSpec {
    std::vector<Point2> profile;
    bool closedProfile = false;
    double angleRadians = 6.283185307179586;  ///< (0, 2π]; below 2π the surface is open
    int segments = 64;
    bool capped = true;
};
Result<TriangleMesh> revolve(const RevolutionSpec& spec);

/// One rotation-minimising frame: origin on the path, tangent t and normal axes u, v with
/// u × v = t (unit, right-handed).
struct PathFrame {
    Point3 origin;
    Vector3 tangent, u, v;
};
/// Rotation-minimising frames by double reflection (Wang et al. 2008) at the given points and unit
/// tangents, starting from @p initialU (projected; zero: any perpendicular). Samples flagged in
/// @p corners are polyline corners whose tangent is the bisector of the two segments: the frame is
/// turned there by the minimal rotation between the segment directions, so it stays constant along
/// each straight segment. For a @p closed path the rotation left after one loop (holonomy) is spread
/// evenly over the arc length so the frames close up.
std::vector<PathFrame> rotationMinimisingFrames(const std::vector<Point3>& points, const std::vector<Vector3>& tangents,
                                                Vector3 initialU, bool closed, const std::vector<bool>& corners = {});

/// Triangulates a simple polygon given counter-clockwise in its plane by ear clipping; indices into
/// @p polygon. Empty when the polygon has fewer than 3 points or no ear is found (not simple).
std::vector<std::array<std::uint32_t, 3>> triangulatePolygon(const std::vector<Point2>& polygon);

}  // namespace isolab::geom
