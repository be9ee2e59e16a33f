#pragma once
/// @file FormFactors.h
/// @brief Form factors (course notes 9.2; Cohen and Wallace 1993, ch. 4): the fraction of the
/// energy leaving a differential area (a point with a normal) or a patch that arrives at another
/// patch. Three ways, each usable wherever a form factor is needed:
/// - analytic point-to-polygon (Lambert 1760; the contour integral as in Baum, Rushmeier and
///   Winget 1989; the polygon clipped to the receiver's hemisphere as Nishita and Nakamae 1985),
///   unoccluded;
/// - ray-cast point-to-area (Wallace, Elmquist and Haines 1989): the source sampled at k points,
///   each a disc of area A/k, dF = (A/k) cos_i cos_j / (pi r^2 + A/k), times the visibility of
///   each sample;
/// - the hemicube (Cohen and Greenberg 1985): every element projected onto the five faces of a
///   unit half-cube about the receiver point and z-buffered; each cell contributes its delta form
///   factor, so occlusion is resolved by the raster.
/// Area-to-area F_ij integrates a point-to-area method over patch i (F_ij = (1/A_i) ∫_Ai F_dAi,Aj).

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "RadiosityModel.h"
#include "Visibility.h"

namespace isolab::radiosity {

/// Analytic, unoccluded form factor from the differential area at @p p with unit normal @p n to a
/// planar polygon (corners in order, counter-clockwise seen from its front; any number >= 3,
/// convex or not). Only the polygon's front side emits: a polygon seen from behind gives 0; the
/// part of it behind the receiver's tangent plane is clipped away first.
/// Lambert's contour integral F = (1/2 pi) sum_k gamma_k n . (R_{k+1} x R_k) / |R_{k+1} x R_k|,
/// R_k = v_k - p, gamma_k the angle between R_k and R_{k+1}: with the corners counter-clockwise
/// seen from p, this order of the cross product makes the sum >= 0 (rounding below 0 is clamped).
/// The front is the side the Newell normal points to; p on the polygon's plane gives 0.
/// Degenerate input (fewer than 3 corners, no area) gives 0.
double pointToPolygon(const Point3& p, const Vector3& n, std::span<const Point3> polygon);

/// Ray-cast form factor from the point to triangle @p source: @p samples stratified points on the
/// triangle (jittered by @p seed; the same seed gives the same points), each a disc of area A/k
/// (Wallace et al.); each sample counts only when @p visibility (may be null: unoccluded) sees it
/// from @p p. Only the source's front side emits, only the receiver's front hemisphere receives.
/// The k strata are equal areas of the unit square (floor(sqrt k) rows of k / rows or one more
/// cells each) carried onto the triangle by the area-preserving map (1 - sqrt s, sqrt s (1 - t),
/// sqrt s t), so k need not be a square. @p samples must be >= 1.
double pointToTriangleRayCast(const Point3& p, const Vector3& n, const Triangle& source, int samples,
                              const Visibility* visibility, std::uint64_t seed = 0);

/// The hemicube of one resolution (cells per side of the top face; the side faces are half as
/// high). Its delta form factors are computed once per resolution, at the cell centres: top face
/// (z = 1) dF = dA / (pi (x^2 + y^2 + 1)^2), side faces (unit distance, height z) dF = z dA /
/// (pi (y^2 + z^2 + 1)^2), dA = (2 / resolution)^2; their sum is 1 to O(resolution^-2).
/// Triangles are clipped to each face's pyramid (its four planes through the eye and a near plane
/// just in front of it), snapped to 1/256 cell and rasterised with integer edge functions and the
/// top-left rule, so triangles that share an edge leave neither gaps nor overlaps. The depth
/// buffer holds 1/depth as floats. Thread-safe: the buffers are per thread.
class Hemicube {
public:
    /// @p resolution: even, in [2, 16384] (checked: a contract).
    explicit Hemicube(int resolution = 128);
    int resolution() const { return m_resolution; }
    /// Form factors from the point @p p with unit normal @p n to every triangle of @p triangles
    /// (front sides only), occlusion resolved per cell: @p out[j] = sum of the delta form factors
    /// of the cells where triangle j is nearest. A triangle seen from behind gets 0 but still
    /// occludes (opaque on both sides, as Visibility has it). Triangle @p skip (the receiver
    /// itself; -1: none) is left out. @p out is resized to triangles.size(). The cube is rotated about n by a
    /// pseudo-random angle from @p seed (aliasing breaks up instead of lining up).
    void formFactors(const Point3& p, const Vector3& n, std::span<const Triangle> triangles, std::vector<double>& out,
                     std::int64_t skip = -1, std::uint64_t seed = 0) const;

private:
    int m_resolution;
    std::vector<double> m_topDelta;   ///< resolution^2 delta form factors of the top face
    std::vector<double> m_sideDelta;  ///< resolution x resolution/2 of one side face
};

enum class FormFactorMethod { Analytic, RayCast, Hemicube };
/// "analytic", "ray-cast", "hemicube".
const char* formFactorMethodName(FormFactorMethod method);

struct AreaFormFactorOptions {
    FormFactorMethod method = FormFactorMethod::Analytic;
    /// About this many points on patch i (at least 4; more where its boundary cuts cells), for
    /// every method: a grid of cells of area 4 A_i / samples in the patch's plane; a cell inside
    /// the patch gets the 2 x 2 Gauss-Legendre points, a cell the boundary cuts is split into
    /// quarters, each clipped to the patch and standing at its part's centroid with that part's
    /// area (the weights sum to A_i).
    int receiverSamples = 16;
    /// Ray cast: points on patch j per receiver point, shared among its fan triangles by area
    /// (at least one each). Wallace's discs (A_j / k each) must be small beside the receiver
    /// points' distance to an edge patch j shares with patch i, or F comes out low (unit squares
    /// meeting at 90 degrees: down to -8 % with the defaults, 16 and 64; -0.3 % at 36 and 4096).
    int sourceSamples = 64;
    int hemicubeResolution = 256;
    const Visibility* visibility = nullptr;  ///< ray cast: occluders (null: none)
    std::uint64_t seed = 1;
};

/// F_ij from polygon @p from (patch i) to polygon @p to (patch j), both planar polygons given by
/// corners (counter-clockwise seen from the front; @p to triangulated as a fan from its first
/// corner for the ray cast and the hemicube, so it must be convex for those), by the chosen
/// method, at the receiver points of AreaFormFactorOptions::receiverSamples: analytic
/// pointToPolygon; pointToTriangleRayCast over the fan triangles (seeds derived from
/// options.seed, the point and the triangle); one Hemicube per point over the fan triangles
/// (only @p to: options.visibility is not used). A degenerate polygon gives 0.
double areaToArea(std::span<const Point3> from, std::span<const Point3> to, const AreaFormFactorOptions& options);

namespace detail {

/// SplitMix64 (Steele, Lea and Flood 2014): advances @p state and returns the next value.
inline std::uint64_t splitMix64(std::uint64_t& state) {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}
/// Uniform in [0, 1) from the top 53 bits of the next value.
inline double uniform01(std::uint64_t& state) { return static_cast<double>(splitMix64(state) >> 11) * 0x1.0p-53; }
/// A seed for the stream of item @p index of the family @p seed (decorrelated by two rounds).
inline std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t index) {
    std::uint64_t s = seed;
    s = splitMix64(s) ^ index;
    return splitMix64(s);
}

/// One Sutherland-Hodgman step (Sutherland and Hodgman 1974): appends to @p out the part of the
/// closed polygon @p in where @p distance(vertex) >= 0. A crossing point is interpolated from the
/// edge's inside end, so two polygons sharing an edge get bitwise the same point. Convex in,
/// convex out; a concave polygon may come out with zero-width bridges along the plane (harmless
/// for areas and contour integrals, whose contributions cancel there).
template <class Out, class Distance>
void clipToHalfSpace(std::span<const Point3> in, Out& out, Distance&& distance) {
    if (in.empty()) return;
    Point3 previous = in.back();
    double dPrevious = distance(previous);
    for (const Point3& current : in) {
        const double dCurrent = distance(current);
        if ((dPrevious >= 0) != (dCurrent >= 0)) {
            if (dPrevious >= 0) out.push_back(lerp(previous, current, dPrevious / (dPrevious - dCurrent)));
            else out.push_back(lerp(current, previous, dCurrent / (dCurrent - dPrevious)));
        }
        if (dCurrent >= 0) out.push_back(current);
        previous = current;
        dPrevious = dCurrent;
    }
}

}  // namespace detail

}  // namespace isolab::radiosity
