#pragma once
// The splines every exchange test writes and reads back, and the comparisons of two splines: by
// their data (degree, knots, points, weights) and by their values through the OCCT peer.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "isolab/splines/Exchange.h"
#include "isolab/splines/OcctPeer.h"

namespace isolab::test {

using geom::NurbsCurve;
using geom::NurbsSurface;
using geom::Point3;
using splines::SplineShape;

/// The exact NURBS circle of radius 10 about (5, -3, 2) in a plane z = 2: 9 points, degree 2,
/// weights 1 and sqrt(2)/2 (The NURBS Book, example 7.1).
inline NurbsCurve nurbsCircle() {
    const double w = std::sqrt(0.5), r = 10;
    const double xs[] = {1, 1, 0, -1, -1, -1, 0, 1, 1}, ys[] = {0, 1, 1, 1, 0, -1, -1, -1, 0};
    NurbsCurve c;
    c.degree = 2;
    c.knots = {0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1, 1};
    for (int i = 0; i < 9; ++i) {
        c.points.push_back({5 + r * xs[i], -3 + r * ys[i], 2});
        c.weights.push_back(i % 2 ? w : 1.0);
    }
    return c;
}

/// A cubic B-spline with non-uniform knots and a double interior knot (C1 at u = 0.5).
inline NurbsCurve cubicDoubleKnot() {
    std::vector<Point3> points;
    for (int i = 0; i < 8; ++i) points.push_back({i * 7.0, std::sin(i * 1.3) * 12.0, std::cos(i * 0.7) * 5.0 + i});
    return geom::bsplineCurve(3, std::move(points), {0, 0, 0, 0, 0.2, 0.5, 0.5, 0.65, 1, 1, 1, 1});
}

/// A bicubic B-spline surface of 6 x 5 points, non-uniform knots in both directions.
inline NurbsSurface bicubicSurface() {
    NurbsSurface s;
    s.degreeU = s.degreeV = 3;
    s.countU = 6;
    s.countV = 5;
    s.knotsU = {0, 0, 0, 0, 0.3, 0.45, 1, 1, 1, 1};
    s.knotsV = {0, 0, 0, 0, 0.6, 1, 1, 1, 1};
    for (int i = 0; i < s.countU; ++i)
        for (int j = 0; j < s.countV; ++j) {
            s.points.push_back({i * 10.0, j * 8.0 + 0.5 * i, 3.0 * std::sin(i) * std::cos(j)});
            s.weights.push_back(1.0);
        }
    return s;
}

/// A rational quarter cylinder, radius 20 about the z axis, height 30: a quarter circle of degree 2
/// along u (weights 1, sqrt(2)/2, 1), a line along v.
inline NurbsSurface quarterCylinder() {
    const double r = 20, h = 30, w = std::sqrt(0.5);
    NurbsSurface s;
    s.degreeU = 2;
    s.degreeV = 1;
    s.countU = 3;
    s.countV = 2;
    s.knotsU = {0, 0, 0, 1, 1, 1};
    s.knotsV = {0, 0, 1, 1};
    const Point3 arc[] = {{r, 0, 0}, {r, r, 0}, {0, r, 0}};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 2; ++j) {
            s.points.push_back({arc[i].x, arc[i].y, j * h});
            s.weights.push_back(i == 1 ? w : 1.0);
        }
    return s;
}

/// The whole file as text ("" when it cannot be read).
inline std::string fileText(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

/// One of the two formats, for tests run over both.
struct Format {
    const char* name;
    const char* extension;
    Status (*write)(const std::vector<SplineShape>&, const std::filesystem::path&);
    Result<std::vector<SplineShape>> (*read)(const std::filesystem::path&, const splines::ReadOptions&);
};
inline const Format kStep{"STEP", ".step", splines::writeStep, splines::readStep};
inline const Format kIges{"IGES", ".igs", splines::writeIges, splines::readIges};

inline std::vector<SplineShape> referenceShapes() {
    return {{"circle", nurbsCircle()}, {"cubic double knot", cubicDoubleKnot()}, {"bicubic", bicubicSurface()},
            {"quarter cylinder", quarterCylinder()}};
}

inline const SplineShape* findShape(const std::vector<SplineShape>& shapes, const std::string& name) {
    for (const auto& s : shapes)
        if (s.name == name) return &s;
    return nullptr;
}

/// The largest difference of two knot vectors after mapping @p got affinely onto @p want's
/// [first, last] (a reparameterisation); @p scale is the map's slope (1 when the file kept them).
inline double knotError(const std::vector<double>& want, const std::vector<double>& got, double* scale = nullptr) {
    REQUIRE(want.size() == got.size());
    const double a = (want.back() - want.front()) / (got.back() - got.front());
    if (scale) *scale = a;
    double e = 0;
    for (std::size_t i = 0; i < want.size(); ++i) e = std::max(e, std::abs(want[i] - (want.front() + a * (got[i] - got.front()))));
    return e;
}

inline double pointError(const std::vector<Point3>& want, const std::vector<Point3>& got) {
    REQUIRE(want.size() == got.size());
    double e = 0;
    for (std::size_t i = 0; i < want.size(); ++i) e = std::max(e, geom::distance(want[i], got[i]));
    return e;
}

/// Weights compared after dividing each set by its first weight (a NURBS is unchanged by a common
/// factor, which a writer may apply).
inline double weightError(const std::vector<double>& want, const std::vector<double>& got) {
    REQUIRE(want.size() == got.size());
    double e = 0;
    for (std::size_t i = 0; i < want.size(); ++i) e = std::max(e, std::abs(want[i] / want[0] - got[i] / got[0]));
    return e;
}

/// n + 1 parameters evenly spaced over [a, b].
inline std::vector<double> samples(double a, double b, int n) {
    std::vector<double> t;
    for (int i = 0; i <= n; ++i) t.push_back(a + (b - a) * i / n);
    return t;
}

/// The parameters @p t of @p from's domain mapped affinely onto @p to's.
inline std::vector<double> mapped(const std::vector<double>& t, double fromA, double fromB, double toA, double toB) {
    std::vector<double> out;
    for (double x : t) out.push_back(toA + (x - fromA) * (toB - toA) / (fromB - fromA));
    return out;
}

/// The largest distance between the two curves at 201 parameters (the second one's domain mapped
/// onto the first's), evaluated by OCCT.
inline double curveValueError(const NurbsCurve& want, const NurbsCurve& got) {
    const auto u = samples(want.uMin(), want.uMax(), 200);
    return pointError(splines::occtCurvePoints(want, u), splines::occtCurvePoints(got, mapped(u, want.uMin(), want.uMax(), got.uMin(), got.uMax())));
}

/// The same for surfaces on a 41 x 41 grid.
inline double surfaceValueError(const NurbsSurface& want, const NurbsSurface& got) {
    const auto a = [](const std::vector<double>& k, int p) { return k[static_cast<std::size_t>(p)]; };
    const auto b = [](const std::vector<double>& k, int p) { return k[k.size() - static_cast<std::size_t>(p) - 1]; };
    std::vector<double> u, v;
    for (double x : samples(a(want.knotsU, want.degreeU), b(want.knotsU, want.degreeU), 40))
        for (double y : samples(a(want.knotsV, want.degreeV), b(want.knotsV, want.degreeV), 40)) {
            u.push_back(x);
            v.push_back(y);
        }
    const auto gu = mapped(u, a(want.knotsU, want.degreeU), b(want.knotsU, want.degreeU), a(got.knotsU, got.degreeU), b(got.knotsU, got.degreeU));
    const auto gv = mapped(v, a(want.knotsV, want.degreeV), b(want.knotsV, want.degreeV), a(got.knotsV, got.degreeV), b(got.knotsV, got.degreeV));
    return pointError(splines::occtSurfacePoints(want, u, v), splines::occtSurfacePoints(got, gu, gv));
}

}  // namespace isolab::test
