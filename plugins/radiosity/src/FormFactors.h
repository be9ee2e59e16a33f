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
double pointToPolygon(const Point3& p, const Vector3& n, std::span<const Point3> polygon);

/// Ray-cast form factor from the point to triangle @p source: @p samples stratified points on the
/// triangle (jittered by @p seed; the same seed gives the same points), each a disc of area A/k
/// (Wallace et al.); each sample counts only when @p visibility (may be null: unoccluded) sees it
/// from @p p. Only the source's front side emits.
double pointToTriangleRayCast(const Point3& p, const Vector3& n, const Triangle& source, int samples,
                              const Visibility* visibility, std::uint64_t seed = 0);

/// The hemicube of one resolution (cells per side of the top face; the side faces are half as
/// high). Its delta form factors are computed once per resolution.
class Hemicube {
public:
    explicit Hemicube(int resolution = 128);
    int resolution() const { return m_resolution; }
    /// Form factors from the point @p p with unit normal @p n to every triangle of @p triangles
    /// (front sides only), occlusion resolved per cell: @p out[j] = sum of the delta form factors
    /// of the cells where triangle j is nearest. Triangle @p skip (the receiver itself; -1: none)
    /// is left out. @p out is resized to triangles.size(). The cube is rotated about n by a
    /// pseudo-random angle from @p seed (aliasing breaks up instead of lining up).
    void formFactors(const Point3& p, const Vector3& n, std::span<const Triangle> triangles, std::vector<double>& out,
                     std::int64_t skip = -1, std::uint64_t seed = 0) const;

private:
    int m_resolution;
    std::vector<double> m_topDelta;   ///< resolution^2 delta form factors of the top face
    std::vector<double> m_sideDelta;  ///< resolution x resolution/2 of one side face
};

enum class FormFactorMethod { Analytic, RayCast, Hemicube };
const char* formFactorMethodName(FormFactorMethod method);

struct AreaFormFactorOptions {
    FormFactorMethod method = FormFactorMethod::Analytic;
    int receiverSamples = 16;  ///< points on patch i (stratified over the triangle; Gauss-like for analytic)
    int sourceSamples = 64;    ///< ray cast: points on patch j per receiver point
    int hemicubeResolution = 256;
    const Visibility* visibility = nullptr;  ///< ray cast: occluders (null: none)
    std::uint64_t seed = 1;
};

/// F_ij from polygon @p from (patch i) to polygon @p to (patch j), both planar polygons given by
/// corners (triangulated as a fan for sampling and for the hemicube), by the chosen method.
double areaToArea(std::span<const Point3> from, std::span<const Point3> to, const AreaFormFactorOptions& options);

}  // namespace isolab::radiosity
