#pragma once
/// @file NurbsEval.h
/// @brief Evaluation of NURBS curves and surfaces (course notes 6.5, equations 99-107) through
/// homogeneous coordinates: the B-spline of the weighted points (x w, y w, z w, w) is evaluated
/// with its derivatives (The NURBS Book A3.2, A3.6) and projected, the derivatives by the
/// quotient rule (A4.2 for curves, A4.4 for surfaces).
///
/// An evaluator checks its curve or surface once (checkNurbsCurve / checkNurbsSurface) and keeps
/// the weighted control points, so that evaluation needs no check and, for degrees up to 15,
/// allocates nothing (stack buffers; higher degrees fall back to the heap). Parameters outside
/// the domain are clamped to it. Units: points in mm, derivatives in mm per unit parameter.
/// An evaluator is immutable once made: use one from any number of threads.

#include <array>
#include <span>
#include <string>
#include <vector>

#include "isolab/geom/HomogeneousPoint.h"
#include "isolab/geom/Nurbs.h"
#include "isolab/geom/Result.h"

namespace isolab::geom {

/// A curve point with its first and second derivatives.
struct CurvePoint {
    Point3 point;
    Vector3 first, second;
};

class CurveEvaluator {
public:
    /// Checks @p curve (failure names the field, prefixed by @p location).
    static Result<CurveEvaluator> create(const NurbsCurve& curve, const std::string& location = {});

    int degree() const { return m_degree; }
    const std::vector<double>& knots() const { return m_knots; }
    const std::vector<HomogeneousPoint>& weightedPoints() const { return m_points; }
    double uMin() const { return m_knots[static_cast<std::size_t>(m_degree)]; }
    double uMax() const { return m_knots[m_knots.size() - static_cast<std::size_t>(m_degree) - 1]; }
    bool rational() const { return m_rational; }

    /// C(u) (equation 107).
    Point3 point(double u) const;
    /// C(u), C'(u), C''(u).
    CurvePoint derivatives(double u) const;
    /// The derivatives up to @p order: out[0] = C(u) − O, out[k] = C^(k)(u); out.size() == order + 1.
    void derivatives(double u, int order, std::span<Vector3> out) const;
    /// The homogeneous point C^w(u) (equation 99), before the division.
    HomogeneousPoint homogeneousPoint(double u) const;

private:
    CurveEvaluator() = default;
    int m_degree = 0;
    std::vector<double> m_knots;
    std::vector<HomogeneousPoint> m_points;
    bool m_rational = false;
};

/// A surface point with its first partial derivatives.
struct SurfacePoint {
    Point3 point;
    Vector3 du, dv;
};

/// One parameter pair (u, v).
using SurfaceParameter = std::array<double, 2>;

class SurfaceEvaluator {
public:
    static Result<SurfaceEvaluator> create(const NurbsSurface& surface, const std::string& location = {});

    int degreeU() const { return m_degreeU; }
    int degreeV() const { return m_degreeV; }
    int countU() const { return m_countU; }
    int countV() const { return m_countV; }
    const std::vector<double>& knotsU() const { return m_knotsU; }
    const std::vector<double>& knotsV() const { return m_knotsV; }
    const std::vector<HomogeneousPoint>& weightedPoints() const { return m_points; }
    double uMin() const { return m_knotsU[static_cast<std::size_t>(m_degreeU)]; }
    double uMax() const { return m_knotsU[m_knotsU.size() - static_cast<std::size_t>(m_degreeU) - 1]; }
    double vMin() const { return m_knotsV[static_cast<std::size_t>(m_degreeV)]; }
    double vMax() const { return m_knotsV[m_knotsV.size() - static_cast<std::size_t>(m_degreeV) - 1]; }

    Point3 point(double u, double v) const;
    /// S, ∂S/∂u and ∂S/∂v: the fast path of the benchmark (no allocation for degrees <= 15).
    SurfacePoint pointAndPartials(double u, double v) const;
    /// All partial derivatives with k + l <= order: out[k * (order + 1) + l] = ∂^{k+l}S / ∂u^k ∂v^l,
    /// out[0] = S − O, entries with k + l > order zero; out.size() == (order + 1)^2.
    void derivatives(double u, double v, int order, std::span<Vector3> out) const;
    /// The unit normal Su × Sv / |Su × Sv|. Where the surface is singular (a pole of a surface of
    /// revolution, where a row of control points collapses) the normal just inside the domain,
    /// 1e-7 of its size away in u and v: the limit, to about that relative accuracy.
    Vector3 normal(double u, double v) const;

    /// pointAndPartials for every pair of @p uv into @p out (same size) on up to @p threads
    /// workers (Parallel.h; 1: the calling thread, <= 0 every core).
    void evaluate(std::span<const SurfaceParameter> uv, std::span<SurfacePoint> out, int threads = 1) const;

private:
    SurfaceEvaluator() = default;
    int m_degreeU = 0, m_degreeV = 0, m_countU = 0, m_countV = 0;
    std::vector<double> m_knotsU, m_knotsV;
    std::vector<HomogeneousPoint> m_points;  ///< countU x countV, (i, j) at i * countV + j
};

/// Checked one-off evaluation of user data (creates an evaluator: for many points keep one).
Result<Point3> curvePoint(const NurbsCurve& curve, double u);
Result<CurvePoint> curveDerivatives(const NurbsCurve& curve, double u);
Result<Point3> surfacePoint(const NurbsSurface& surface, double u, double v);
Result<SurfacePoint> surfacePartials(const NurbsSurface& surface, double u, double v);
Result<Vector3> surfaceNormal(const NurbsSurface& surface, double u, double v);

}  // namespace isolab::geom
