#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "ConvergenceChecks.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/geom/Primitives.h"

using namespace isolab::geom;

namespace {

Vec3d position(const TriangleMesh& m, std::size_t i) {
    return {m.positions[i][0], m.positions[i][1], m.positions[i][2]};
}
Vec3d normalAt(const TriangleMesh& m, std::size_t i) { return {m.normals[i][0], m.normals[i][1], m.normals[i][2]}; }

std::size_t duplicatePositions(const TriangleMesh& m) {
    std::map<std::tuple<float, float, float>, int> seen;
    std::size_t duplicates = 0;
    for (const auto& p : m.positions) duplicates += seen[{p[0], p[1], p[2]}]++ > 0 ? 1 : 0;
    return duplicates;
}

/// Watertight, no duplicate vertices, every vertex used, unit normals.
void checkClosedPrimitive(const TriangleMesh& m) {
    const MeshTopology topo = analyseTopology(m);
    CHECK(topo.watertight());
    CHECK(topo.manifold());
    CHECK(topo.components == 1);
    CHECK(topo.isolatedVertices == 0);
    CHECK(duplicatePositions(m) == 0);
    REQUIRE(m.hasNormals());
    for (std::size_t i = 0; i < m.normals.size(); ++i) CHECK(norm(normalAt(m, i)) == Approx(1).epsilon(1e-6));
    CHECK(enclosedVolumeMm3(m) > 0);  // outward winding
}

double ngonArea(double r, int n) { return 0.5 * n * r * r * std::sin(2 * kPi / n); }

}  // namespace

TEST_CASE("disc: the three splits of Figure 16 cover the same n-gon", "[libgeom][primitives]") {
    const auto split = GENERATE(PolygonSplit::CentreVertex, PolygonSplit::Fan, PolygonSplit::Strip);
    const int n = GENERATE(3, 4, 7, 32);
    CAPTURE(static_cast<int>(split), n);
    const TriangleMesh d = disc({.radius = 2, .segments = n, .split = split});
    CHECK(d.triangleCount() == static_cast<std::size_t>(split == PolygonSplit::CentreVertex ? n : n - 2));
    CHECK(surfaceAreaMm2(d) == Approx(ngonArea(2, n)).epsilon(1e-6));
    const MeshTopology topo = analyseTopology(d);
    CHECK(topo.boundaryEdges == static_cast<std::size_t>(n));
    CHECK(topo.misorientedEdges == 0);
    CHECK(topo.eulerCharacteristic == 1);
    for (const auto& t : d.triangles) {  // all facing +z, like the normals
        const Vec3d a = position(d, t[0]), b = position(d, t[1]), c = position(d, t[2]);
        CHECK(cross(b - a, c - a).z > 0);
    }
    for (std::size_t i = 0; i < d.normals.size(); ++i) CHECK(normalAt(d, i) == Vec3d{0, 0, 1});
}

TEST_CASE("uvSphere and icosphere: watertight, vertices on the sphere, exact radial normals", "[libgeom][primitives]") {
    const double r = 3;
    for (const TriangleMesh& s : {uvSphere({.radius = r, .rings = 9, .segments = 17}), icosphere({.radius = r, .level = 3})}) {
        checkClosedPrimitive(s);
        CHECK(analyseTopology(s).eulerCharacteristic == 2);
        for (std::size_t i = 0; i < s.positions.size(); ++i) {
            const Vec3d p = position(s, i);
            CHECK(norm(p) == Approx(r).epsilon(1e-6));
            CHECK(dot(normalAt(s, i), p / r) == Approx(1).epsilon(1e-6));
        }
    }
    const TriangleMesh ico = icosphere({.radius = 1, .level = 2});
    CHECK(ico.triangleCount() == 20 * 16);
    CHECK(ico.vertexCount() == 10 * 16 + 2);
    // Even: the edge lengths of the icosphere vary far less than the UV sphere's.
    const auto edgeRatio = [](const TriangleMesh& m) {
        double lo = 1e9, hi = 0;
        for (const auto& t : m.triangles)
            for (int k = 0; k < 3; ++k) {
                const double e = norm(position(m, t[k]) - position(m, t[(k + 1) % 3]));
                lo = std::min(lo, e);
                hi = std::max(hi, e);
            }
        return hi / lo;
    };
    CHECK(edgeRatio(icosphere({.radius = 1, .level = 4})) < 1.5);
    CHECK(edgeRatio(uvSphere({.radius = 1, .rings = 32, .segments = 64})) > 5);
}

TEST_CASE("sphere tessellations converge to 4/3 pi r^3 from below", "[libgeom][primitives]") {
    const double r = 2, truth = 4.0 / 3 * kPi * r * r * r;
    double previous = 1e9;
    for (int level = 1; level <= 5; ++level) {
        const double v = enclosedVolumeMm3(icosphere({.radius = r, .level = level}));
        CHECK(v < truth);
        CHECK(truth - v < previous);
        previous = truth - v;
    }
    CHECK(previous / truth < 2e-3);
}

TEST_CASE("cone and cylinder: open, closed and pointed, exact side normals", "[libgeom][primitives]") {
    const double rb = 2, rt = 1, h = 3;
    SECTION("closed cylinder is watertight, volume of the prism") {
        const TriangleMesh c = cylinder({.radius = rb, .height = h, .segments = 24, .stacks = 3});
        checkClosedPrimitive(c);
        CHECK(enclosedVolumeMm3(c) == Approx(ngonArea(rb, 24) * h).epsilon(1e-6));
        // Interior side rows: the exact cylinder normal (x, y, 0) / r.
        for (std::size_t i = 0; i < c.positions.size(); ++i) {
            const Vec3d p = position(c, i);
            if (p.z > 0.1 && p.z < h - 0.1) CHECK(dot(normalAt(c, i), Vec3d{p.x, p.y, 0} / rb) == Approx(1).epsilon(1e-6));
            // Rim vertices: unit, outward, between side and cap normal.
            if (std::abs(p.z) < 1e-6 && norm(Vec3d{p.x, p.y, 0}) > 1) {
                CHECK(normalAt(c, i).z < -0.5);
                CHECK(dot(normalAt(c, i), Vec3d{p.x, p.y, 0}) > 0);
            }
        }
    }
    SECTION("open cylinder has two boundary loops") {
        const TriangleMesh c = cylinder({.radius = rb, .height = h, .segments = 24, .capped = false});
        const MeshTopology topo = analyseTopology(c);
        CHECK(topo.boundaryEdges == 48);
        CHECK(topo.misorientedEdges == 0);
        CHECK(topo.eulerCharacteristic == 0);
    }
    SECTION("closed frustum: volume πh/3 (R² + Rr + r²) in the polygon limit") {
        const int n = 48;
        const TriangleMesh f = cone({.bottomRadius = rb, .topRadius = rt, .height = h, .segments = n, .stacks = 2});
        checkClosedPrimitive(f);
        // An n-gon frustum: h/3 (A₁ + √(A₁A₂) + A₂).
        const double a1 = ngonArea(rb, n), a2 = ngonArea(rt, n);
        CHECK(enclosedVolumeMm3(f) == Approx(h / 3 * (a1 + std::sqrt(a1 * a2) + a2)).epsilon(1e-6));
        const double s = rb - rt;
        for (std::size_t i = 0; i < f.positions.size(); ++i) {
            const Vec3d p = position(f, i);
            if (std::abs(p.z - h / 2) < 1e-6) {
                const double rr = norm(Vec3d{p.x, p.y, 0});
                const Vec3d exact = normalized(Vec3d{h * p.x / rr, h * p.y / rr, s});
                CHECK(dot(normalAt(f, i), exact) == Approx(1).epsilon(1e-6));
            }
        }
    }
    SECTION("pointed cone: one apex vertex, closed base") {
        const TriangleMesh c = cone({.bottomRadius = rb, .topRadius = 0, .height = h, .segments = 32});
        checkClosedPrimitive(c);
        CHECK(c.vertexCount() == 32 + 2);
        CHECK(enclosedVolumeMm3(c) == Approx(ngonArea(rb, 32) * h / 3).epsilon(1e-6));
        const TriangleMesh open = cone({.bottomRadius = rb, .topRadius = 0, .height = h, .segments = 32, .capped = false});
        CHECK(analyseTopology(open).boundaryEdges == 32);
        const TriangleMesh down = cone({.bottomRadius = 0, .topRadius = rb, .height = h, .segments = 32});
        checkClosedPrimitive(down);
    }
}

TEST_CASE("torus: tessellation converges quadratically to 2 pi^2 R r^2 and 4 pi^2 R r", "[libgeom][primitives]") {
    const double R = 3, r = 1;
    const double volume = 2 * kPi * kPi * R * r * r, area = 4 * kPi * kPi * R * r;
    std::vector<double> volumeErrors, areaErrors;
    for (const int n : {12, 24, 48, 96}) {
        const TriangleMesh t = torus({.majorRadius = R, .minorRadius = r, .majorSegments = 2 * n, .minorSegments = n});
        checkClosedPrimitive(t);
        CHECK(analyseTopology(t).eulerCharacteristic == 0);
        volumeErrors.push_back(std::abs(enclosedVolumeMm3(t) - volume) / volume);
        areaErrors.push_back(std::abs(surfaceAreaMm2(t) - area) / area);
        for (std::size_t i = 0; i < t.positions.size(); ++i) {
            const Vec3d p = position(t, i);
            const Vec3d ring = normalized(Vec3d{p.x, p.y, 0}) * R;
            CHECK(norm(p - ring) == Approx(r).epsilon(1e-5));
            CHECK(dot(normalAt(t, i), normalized(p - ring)) == Approx(1).epsilon(1e-5));
        }
    }
    test::checkQuadraticConvergence(volumeErrors, areaErrors, 0.1);
}

TEST_CASE("box: shared edges between subdivided faces, exact volume and area", "[libgeom][primitives]") {
    const int n = GENERATE(1, 2, 5);
    CAPTURE(n);
    const TriangleMesh b = box({.halfX = 1, .halfY = 2, .halfZ = 3, .subdivisions = n});
    checkClosedPrimitive(b);
    CHECK(b.vertexCount() == static_cast<std::size_t>(6 * n * n + 2));  // (n+1)^3 − (n−1)^3
    CHECK(b.triangleCount() == static_cast<std::size_t>(12 * n * n));
    CHECK(enclosedVolumeMm3(b) == Approx(48));
    CHECK(surfaceAreaMm2(b) == Approx(2 * (2 * 4 + 2 * 6 + 4 * 6)));
    for (std::size_t i = 0; i < b.positions.size(); ++i) {
        const Vec3d p = position(b, i), nn = normalAt(b, i);
        CHECK(dot(nn, p) > 0);
        // Face-interior vertices carry the exact face normal.
        int onFaces = (std::abs(p.x) == 1) + (std::abs(p.y) == 2) + (std::abs(p.z) == 3);
        if (onFaces == 1) CHECK(std::abs(nn.x) + std::abs(nn.y) + std::abs(nn.z) == Approx(1));
    }
}

TEST_CASE("superquadric: the ellipsoid exponents give the ellipsoid with gradient normals", "[libgeom][primitives]") {
    const double a = 1, b = 2, c = 3;
    const TriangleMesh e = superquadric({.radiusX = a, .radiusY = b, .radiusZ = c, .rings = 64, .segments = 128});
    checkClosedPrimitive(e);
    CHECK(enclosedVolumeMm3(e) == Approx(4.0 / 3 * kPi * a * b * c).epsilon(2e-3));
    for (std::size_t i = 0; i < e.positions.size(); ++i) {
        const Vec3d p = position(e, i);
        CHECK(p.x * p.x / (a * a) + p.y * p.y / (b * b) + p.z * p.z / (c * c) == Approx(1).epsilon(1e-5));
        const Vec3d gradient = normalized(Vec3d{p.x / (a * a), p.y / (b * b), p.z / (c * c)});
        CHECK(dot(normalAt(e, i), gradient) == Approx(1).epsilon(1e-5));
    }
}

TEST_CASE("superquadric: exponents towards 0 approach the box, 2 the octahedron (course 3.6.3)", "[libgeom][primitives]") {
    const TriangleMesh nearBox = superquadric({.northSouthExponent = 0.1, .eastWestExponent = 0.1, .rings = 64, .segments = 128});
    checkClosedPrimitive(nearBox);
    CHECK(enclosedVolumeMm3(nearBox) > 0.9 * 8);
    CHECK(enclosedVolumeMm3(nearBox) < 8);
    const TriangleMesh diamond = superquadric({.northSouthExponent = 2, .eastWestExponent = 2, .rings = 16, .segments = 32});
    checkClosedPrimitive(diamond);
    // n = e = 2: |x| + |y| + |z| = 1, the octahedron of volume 4/3; vertices lie on it.
    for (const auto& p : diamond.positions) CHECK(std::abs(p[0]) + std::abs(p[1]) + std::abs(p[2]) == Approx(1).epsilon(1e-5));
    CHECK(enclosedVolumeMm3(diamond) == Approx(4.0 / 3).epsilon(1e-4));
    // Implicit-gradient normals: on the face x, y, z > 0 the normal is (1, 1, 1)/√3.
    for (std::size_t i = 0; i < diamond.positions.size(); ++i) {
        const Vec3d p = position(diamond, i);
        if (p.x > 1e-3 && p.y > 1e-3 && p.z > 1e-3)
            CHECK(dot(normalAt(diamond, i), normalized(Vec3d{1, 1, 1})) == Approx(1).epsilon(1e-5));
    }
}

namespace {
Vec3d cornerAt(const TriangleMesh& m, std::size_t t, int c) {
    const auto& n = m.normalAt(t, c);
    return {n[0], n[1], n[2]};
}
Vec3d faceNormal(const TriangleMesh& m, std::size_t t) {
    const auto& f = m.triangles[t];
    return normalized(cross(position(m, f[1]) - position(m, f[0]), position(m, f[2]) - position(m, f[0])));
}
}  // namespace

TEST_CASE("creased primitives: each triangle's corners carry the exact normal of its own piece", "[libgeom][primitives]") {
    const double r = 2, h = 3;
    SECTION("closed cylinder: caps +-z at the rim, the side radial at the same shared vertices") {
        const TriangleMesh c = cylinder({.radius = r, .height = h, .segments = 24, .stacks = 2});
        checkClosedPrimitive(c);  // still watertight: the rim vertices stay shared
        REQUIRE(c.hasCornerNormals());
        std::size_t capCorners = 0, sideCorners = 0;
        for (std::size_t t = 0; t < c.triangleCount(); ++t) {
            const Vec3d fn = faceNormal(c, t);
            for (int k = 0; k < 3; ++k) {
                const Vec3d p = position(c, c.triangles[t][static_cast<std::size_t>(k)]);
                const Vec3d n = cornerAt(c, t, k);
                CHECK(norm(n) == Approx(1).epsilon(1e-6));
                if (std::abs(fn.z) > 0.99) {  // a cap triangle
                    CHECK(n.z == Approx(fn.z > 0 ? 1.0 : -1.0).margin(1e-6));
                    ++capCorners;
                } else {  // the side: (x, y, 0) / r, also at the rim
                    CHECK(dot(n, Vec3d{p.x, p.y, 0} / r) == Approx(1).epsilon(1e-6));
                    ++sideCorners;
                }
            }
        }
        CHECK(capCorners == 2 * 24 * 3);
        CHECK(sideCorners == 2 * 2 * 24 * 3);
    }
    SECTION("box: every corner has its face's normal, also at edges and corners") {
        const TriangleMesh b = box({.halfX = 1, .halfY = 2, .halfZ = 3, .subdivisions = 2});
        checkClosedPrimitive(b);
        REQUIRE(b.hasCornerNormals());
        for (std::size_t t = 0; t < b.triangleCount(); ++t)
            for (int k = 0; k < 3; ++k) CHECK(dot(cornerAt(b, t, k), faceNormal(b, t)) == Approx(1).epsilon(1e-6));
    }
    SECTION("pointed cone: the apex corner of each side triangle has the side normal of its azimuth") {
        const int n = 32;
        const TriangleMesh c = cone({.bottomRadius = r, .topRadius = 0, .height = h, .segments = n});
        checkClosedPrimitive(c);
        REQUIRE(c.hasCornerNormals());
        for (std::size_t t = 0; t < c.triangleCount(); ++t)
            for (int k = 0; k < 3; ++k) {
                const Vec3d p = position(c, c.triangles[t][static_cast<std::size_t>(k)]);
                if (std::abs(p.z - h) > 1e-6) continue;  // the apex
                const Vec3d a = position(c, c.triangles[t][static_cast<std::size_t>((k + 1) % 3)]);
                const Vec3d b = position(c, c.triangles[t][static_cast<std::size_t>((k + 2) % 3)]);
                const double azimuth = std::atan2(a.y + b.y, a.x + b.x);
                const Vec3d exact = normalized(Vec3d{h * std::cos(azimuth), h * std::sin(azimuth), r});
                CHECK(dot(cornerAt(c, t, k), exact) == Approx(1).epsilon(1e-6));
                // Within a facet's half-angle of the facet normal.
                CHECK(dot(cornerAt(c, t, k), faceNormal(c, t)) > std::cos(kPi / n) - 1e-6);
            }
    }
    SECTION("smooth primitives need none") {
        CHECK_FALSE(uvSphere({.radius = 1}).hasCornerNormals());
        CHECK_FALSE(torus({.majorRadius = 2, .minorRadius = 0.5}).hasCornerNormals());
        CHECK_FALSE(disc({.radius = 1}).hasCornerNormals());
    }
}
