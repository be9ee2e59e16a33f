#pragma once
/// @file Curve.h
/// @brief Parametric space curves P(t), t in [tMin, tMax]: the paths of sweeps (course notes 8.1).
/// Polylines now; the spline plugin's Bezier, B-spline and NURBS curves implement the same interface.

#include <cstddef>
#include <vector>

#include "isolab/geom/Point3.h"
#include "isolab/geom/Vector3.h"

namespace isolab::geom {

class Curve {
public:
    virtual ~Curve() = default;
    virtual double tMin() const = 0;
    virtual double tMax() const = 0;
    /// The point P(t), mm; t is clamped to [tMin, tMax].
    virtual Point3 evaluate(double t) const = 0;
    /// The derivative dP/dt (mm per unit t, not normalised). At a corner (smoothAt false) the
    /// one-sided derivative after t (before it at tMax).
    virtual Vector3 tangent(double t) const = 0;
    /// Whether P(tMax) joins P(tMin) (a loop: a closed sweep has no caps).
    virtual bool closed() const { return false; }
    /// Whether the tangent is continuous at t (false at polyline vertices).
    virtual bool smoothAt(double /*t*/) const { return true; }
    /// Parameters to tessellate at, increasing, including tMin and (unless closed) tMax and every
    /// corner; at least @p minimumSamples of them, or the curve's own default number when it is 0
    /// (kDefaultSamples, uniform in t, for smooth curves). A closed curve omits tMax (it is tMin
    /// again).
    virtual std::vector<double> sampleParameters(int minimumSamples = 0) const;
    static constexpr int kDefaultSamples = 64;
};

/// Polyline through points P₀ … P_{n−1}, t in [0, n − 1] (segment i for t in [i, i + 1]), or, when
/// closed, t in [0, n] with segment n − 1 joining P_{n−1} back to P₀.
class PolylineCurve final : public Curve {
public:
    explicit PolylineCurve(std::vector<Point3> points, bool closed = false)
        : m_points(std::move(points)), m_closed(closed) {}

    double tMin() const override { return 0; }
    double tMax() const override;
    Point3 evaluate(double t) const override;
    Vector3 tangent(double t) const override;
    bool closed() const override { return m_closed; }
    bool smoothAt(double t) const override;
    /// The vertex parameters 0, 1, …; each segment is split into equal parts only when there are
    /// fewer vertices than @p minimumSamples (0: the vertices alone).
    std::vector<double> sampleParameters(int minimumSamples = 0) const override;

    const std::vector<Point3>& points() const { return m_points; }
    std::size_t segmentCount() const;

private:
    std::vector<Point3> m_points;
    bool m_closed = false;
};

}  // namespace isolab::geom
