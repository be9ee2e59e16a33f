// The one check of a spline's degree, knots, control points and weights (Nurbs.h).
#include "isolab/geom/Nurbs.h"

#include <algorithm>
#include <cmath>

namespace isolab::geom {

namespace {

bool allOnes(const std::vector<double>& weights) {
    return std::all_of(weights.begin(), weights.end(), [](double w) { return w == 1.0; });
}

bool finite(const Point3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

std::string indexed(const std::string& field, std::size_t i) { return field + "[" + std::to_string(i) + "]"; }

/// One direction's rules: degree, count, knots. @p suffix is "", "_u" or "_v".
Status checkDirection(int degree, std::size_t count, const std::vector<double>& knots, const std::string& suffix,
                      const std::string& location) {
    const auto fail = [&](const std::string& field, const std::string& why) {
        return Status::failure(field + ": " + why, location);
    };
    if (degree < 1) return fail("degree" + suffix, "must be at least 1 (it is " + std::to_string(degree) + ")");
    if (count < static_cast<std::size_t>(degree) + 1)
        return fail("points", "a degree-" + std::to_string(degree) + " spline needs at least " + std::to_string(degree + 1) +
                                  " control points" + (suffix.empty() ? "" : " along " + suffix.substr(1)) + " (it has " +
                                  std::to_string(count) + ")");
    const std::string field = "knots" + suffix;
    const std::size_t expected = count + static_cast<std::size_t>(degree) + 1;
    if (knots.size() != expected)
        return fail(field, "needs " + std::to_string(expected) + " knots (control points + degree + 1), not " +
                               std::to_string(knots.size()));
    std::size_t run = 1;
    for (std::size_t k = 0; k < knots.size(); ++k) {
        if (!std::isfinite(knots[k])) return fail(indexed(field, k), "is not a finite number");
        if (k == 0) continue;
        if (knots[k] < knots[k - 1])
            return fail(indexed(field, k), "decreases (" + std::to_string(knots[k]) + " after " + std::to_string(knots[k - 1]) + ")");
        run = knots[k] == knots[k - 1] ? run + 1 : 1;
        if (run > static_cast<std::size_t>(degree) + 1)
            return fail(indexed(field, k), "knot " + std::to_string(knots[k]) + " repeats more than degree + 1 = " +
                                               std::to_string(degree + 1) + " times");
    }
    if (!(knots[degree] < knots[count])) return fail(field, "the domain [knots[p], knots[n+1]] is empty");
    return Ok{};
}

Status checkPointsAndWeights(const std::vector<Point3>& points, const std::vector<double>& weights, const std::string& location) {
    for (std::size_t i = 0; i < points.size(); ++i)
        if (!finite(points[i])) return Status::failure(indexed("points", i) + ": is not a finite point", location);
    if (weights.size() != points.size())
        return Status::failure("weights: needs one weight per control point (" + std::to_string(points.size()) + "), not " +
                                   std::to_string(weights.size()),
                               location);
    for (std::size_t i = 0; i < weights.size(); ++i)
        if (!std::isfinite(weights[i]) || weights[i] <= 0)
            return Status::failure(indexed("weights", i) + ": must be a finite number above 0 (it is " + std::to_string(weights[i]) + ")",
                                   location);
    return Ok{};
}

}  // namespace

bool NurbsCurve::rational() const { return !allOnes(weights); }
bool NurbsSurface::rational() const { return !allOnes(weights); }

Status checkNurbsCurve(const NurbsCurve& curve, const std::string& location) {
    if (auto ok = checkDirection(curve.degree, curve.points.size(), curve.knots, "", location); !ok) return ok;
    return checkPointsAndWeights(curve.points, curve.weights, location);
}

Status checkNurbsSurface(const NurbsSurface& surface, const std::string& location) {
    if (surface.countU < 0 || surface.countV < 0 ||
        surface.points.size() != static_cast<std::size_t>(surface.countU) * static_cast<std::size_t>(surface.countV))
        return Status::failure("points: needs count_u x count_v = " + std::to_string(surface.countU) + " x " +
                                   std::to_string(surface.countV) + " control points, not " + std::to_string(surface.points.size()),
                               location);
    if (auto ok = checkDirection(surface.degreeU, static_cast<std::size_t>(surface.countU), surface.knotsU, "_u", location); !ok) return ok;
    if (auto ok = checkDirection(surface.degreeV, static_cast<std::size_t>(surface.countV), surface.knotsV, "_v", location); !ok) return ok;
    return checkPointsAndWeights(surface.points, surface.weights, location);
}

Status checkKnotVector(const std::vector<double>& knots, int degree, const std::string& location) {
    if (degree >= 1 && knots.size() < 2 * static_cast<std::size_t>(degree) + 2)
        return Status::failure("knots: a degree-" + std::to_string(degree) + " knot vector needs at least " +
                                   std::to_string(2 * degree + 2) + " knots (it has " + std::to_string(knots.size()) + ")",
                               location);
    const std::size_t count = degree >= 1 ? knots.size() - static_cast<std::size_t>(degree) - 1 : 0;
    return checkDirection(degree, count, knots, "", location);
}

std::vector<double> clampedUniformKnots(int count, int degree) {
    ISOLAB_CHECK(degree >= 1 && count > degree);
    std::vector<double> knots(static_cast<std::size_t>(count + degree + 1));
    const int interior = count - degree - 1;
    for (int k = 0; k <= degree; ++k) {
        knots[static_cast<std::size_t>(k)] = 0;
        knots[knots.size() - 1 - static_cast<std::size_t>(k)] = 1;
    }
    for (int k = 1; k <= interior; ++k) knots[static_cast<std::size_t>(degree + k)] = double(k) / (interior + 1);
    return knots;
}

std::vector<double> uniformKnots(int count, int degree) {
    ISOLAB_CHECK(degree >= 1 && count > degree);
    std::vector<double> knots(static_cast<std::size_t>(count + degree + 1));
    for (std::size_t k = 0; k < knots.size(); ++k) knots[k] = double(k);
    return knots;
}

std::vector<double> piecewiseBezierKnots(int segments, int degree) {
    ISOLAB_CHECK(degree >= 1 && segments >= 1);
    std::vector<double> knots(static_cast<std::size_t>(degree + 1), 0.0);
    for (int s = 1; s < segments; ++s) knots.insert(knots.end(), static_cast<std::size_t>(degree), double(s));
    knots.insert(knots.end(), static_cast<std::size_t>(degree + 1), double(segments));
    return knots;
}

NurbsCurve bsplineCurve(int degree, std::vector<Point3> points, std::vector<double> knots) {
    NurbsCurve c;
    c.degree = degree;
    c.weights.assign(points.size(), 1.0);
    c.points = std::move(points);
    c.knots = std::move(knots);
    return c;
}

}  // namespace isolab::geom
