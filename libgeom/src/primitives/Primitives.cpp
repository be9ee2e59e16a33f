#include "isolab/geom/Primitives.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "isolab/geom/Math.h"
#include "isolab/geom/Result.h"
#include "primitives/MeshBuilder.h"

namespace isolab::geom {

using detail::MeshBuilder;
using detail::Row;

namespace {

/// cos and sin of 2π i / n, with the exact zeros and ones snapped (so the seams close bit-exactly
/// and quarter angles give exact axis normals).
void unitCircle(int i, int n, double& c, double& s) {
    const double a = 2 * kPi * i / n;
    c = std::cos(a);
    s = std::sin(a);
    if (std::abs(c) < 1e-15) c = 0;
    if (std::abs(s) < 1e-15) s = 0;
}

/// sign(v)·|v|^p, with 0 for v = 0 (Barr's signed power).
double signedPower(double v, double p) {
    if (v == 0) return 0;
    return std::copysign(std::pow(std::abs(v), p), v);
}

/// A closed surface of latitude rows, from the pole at (0, 0, −poleZ) up to the one at (0, 0, +poleZ)
/// (so rows run in the +z direction as stitchRows expects): ring(b, η) appends the @p n vertices
/// of the ring at latitude η = π k / rings − π / 2, 0 < k < rings.
template <class Ring>
TriangleMesh latitudeRows(int rings, int n, double poleZ, const Ring& ring) {
    MeshBuilder b;
    std::vector<Row> rows;
    for (int k = 0; k <= rings; ++k) {
        if (k == 0 || k == rings) {
            const double z = k == 0 ? -1.0 : 1.0;
            rows.push_back({b.vertex({0, 0, poleZ * z}, {0, 0, z}), true});
            continue;
        }
        Row row{static_cast<std::uint32_t>(b.mesh().positions.size()), false};
        ring(b, kPi * k / rings - kPi / 2);
        rows.push_back(row);
    }
    detail::stitchRows(b, rows, n);
    return b.take();
}

}  // namespace

TriangleMesh disc(const DiscSpec& spec) {
    ISOLAB_CHECK(spec.radius > 0);
    const int n = std::max(3, spec.segments);
    MeshBuilder b;
    const Normal3 up{0, 0, 1};
    std::uint32_t centre = 0;
    if (spec.split == PolygonSplit::CentreVertex) centre = b.vertex({0, 0, 0}, up);
    std::vector<std::uint32_t> loop;
    for (int i = 0; i < n; ++i) {
        double c, s;
        unitCircle(i, n, c, s);
        loop.push_back(b.vertex({spec.radius * c, spec.radius * s, 0}, up));
    }
    b.polygon(loop, spec.split, centre);
    return b.take();
}

TriangleMesh cone(const ConeSpec& spec) {
    ISOLAB_CHECK(spec.bottomRadius >= 0 && spec.topRadius >= 0 && spec.height > 0);
    ISOLAB_CHECK(spec.bottomRadius > 0 || spec.topRadius > 0);
    const int n = std::max(3, spec.segments);
    const int stacks = std::max(1, spec.stacks);
    MeshBuilder b;
    // The side's exact normal at angle θ: (h cos θ, h sin θ, r_bottom − r_top), normalised.
    const double slope = spec.bottomRadius - spec.topRadius;
    std::vector<Row> rows;
    for (int k = 0; k <= stacks; ++k) {
        const double t = static_cast<double>(k) / stacks;
        const double r = k == stacks ? spec.topRadius : spec.bottomRadius + (spec.topRadius - spec.bottomRadius) * t;
        const double z = spec.height * t;
        if (r == 0) {
            // Apex: the normalised sum of the side normals around it is ±z.
            rows.push_back({b.vertex({0, 0, z}, {0, 0, k == 0 ? -1.0 : 1.0}), true});
            continue;
        }
        Row row{static_cast<std::uint32_t>(b.mesh().positions.size()), false};
        for (int i = 0; i < n; ++i) {
            double c, s;
            unitCircle(i, n, c, s);
            b.vertex({r * c, r * s, z}, {spec.height * c, spec.height * s, slope});
        }
        rows.push_back(row);
    }
    detail::stitchRows(b, rows, n);
    // At an apex the side's exact normal depends on the direction it is approached from: each
    // side triangle gets the normal at the azimuth halfway between its two other corners.
    for (const Row& row : rows) {
        if (!row.pole) continue;
        const auto& triangles = b.mesh().triangles;
        for (std::size_t t = 0; t < triangles.size(); ++t)
            for (int c = 0; c < 3; ++c) {
                if (triangles[t][static_cast<std::size_t>(c)] != row.first) continue;
                const auto& p = b.mesh().positions[triangles[t][static_cast<std::size_t>((c + 1) % 3)]];
                const auto& q = b.mesh().positions[triangles[t][static_cast<std::size_t>((c + 2) % 3)]];
                const double mx = static_cast<double>(p[0]) + q[0], my = static_cast<double>(p[1]) + q[1];
                const double len = std::hypot(mx, my);
                if (len == 0) continue;
                const Normal3 side = normalized(Normal3{spec.height * mx / len, spec.height * my / len, slope});
                b.cornerNormal(t, c) = {static_cast<float>(side.x), static_cast<float>(side.y), static_cast<float>(side.z)};
            }
    }
    if (spec.capped) {
        for (const bool top : {false, true}) {
            const Row& rim = top ? rows.back() : rows.front();
            if (rim.pole) continue;
            const Normal3 capNormal{0, 0, top ? 1.0 : -1.0};
            const std::uint32_t centre = b.vertex({0, 0, top ? spec.height : 0.0}, capNormal);
            std::vector<std::uint32_t> loop;
            for (int i = 0; i < n; ++i) {
                // Seen from outside the bottom cap runs clockwise in xy.
                const std::uint32_t v = rim.first + static_cast<std::uint32_t>(top ? i : (n - i) % n);
                b.addNormal(v, capNormal);
                loop.push_back(v);
            }
            b.polygon(loop, PolygonSplit::CentreVertex, centre);
        }
    }
    return b.take();
}

TriangleMesh cylinder(const CylinderSpec& spec) {
    ISOLAB_CHECK(spec.radius > 0);
    return cone({.bottomRadius = spec.radius, .topRadius = spec.radius, .height = spec.height,
                 .segments = spec.segments, .stacks = spec.stacks, .capped = spec.capped});
}

TriangleMesh uvSphere(const UvSphereSpec& spec) {
    ISOLAB_CHECK(spec.radius > 0);
    const int rings = std::max(2, spec.rings);
    const int n = std::max(3, spec.segments);
    return latitudeRows(rings, n, spec.radius, [&](MeshBuilder& b, double theta) {
        const double cz = std::cos(theta), sz = std::sin(theta);
        for (int i = 0; i < n; ++i) {
            double c, s;
            unitCircle(i, n, c, s);
            const Vector3 u{cz * c, cz * s, sz};
            b.vertex(Point3::origin() + u * spec.radius, Normal3(u));
        }
    });
}

TriangleMesh icosphere(const IcosphereSpec& spec) {
    ISOLAB_CHECK(spec.radius > 0);
    const int level = std::max(0, spec.level);
    const double phi = (1 + std::sqrt(5.0)) / 2;
    std::vector<Vector3> unit;
    for (const double a : {-1.0, 1.0})
        for (const double c : {-phi, phi}) {
            unit.push_back(normalized(Vector3{0, a, c}));
            unit.push_back(normalized(Vector3{a, c, 0}));
            unit.push_back(normalized(Vector3{c, 0, a}));
        }
    // The 20 faces: every triple of mutually adjacent vertices (edge length 2 before normalising),
    // wound outward.
    const double edge2 = lengthSquared(normalized(Vector3{0, 1, phi}) - normalized(Vector3{0, -1, phi}));
    const auto adjacent = [&](std::size_t i, std::size_t j) {
        return std::abs(lengthSquared(unit[i] - unit[j]) - edge2) < 1e-9;
    };
    std::vector<std::array<std::uint32_t, 3>> faces;
    for (std::uint32_t i = 0; i < 12; ++i)
        for (std::uint32_t j = i + 1; j < 12; ++j)
            for (std::uint32_t k = j + 1; k < 12; ++k)
                if (adjacent(i, j) && adjacent(j, k) && adjacent(i, k)) {
                    const Vector3 nrm = cross(unit[j] - unit[i], unit[k] - unit[i]);
                    if (dot(nrm, unit[i] + unit[j] + unit[k]) > 0) faces.push_back({i, j, k});
                    else faces.push_back({i, k, j});
                }
    ISOLAB_CHECK(faces.size() == 20);
    for (int l = 0; l < level; ++l) {
        std::unordered_map<std::uint64_t, std::uint32_t> midpoints;
        const auto midpoint = [&](std::uint32_t a, std::uint32_t c) {
            const std::uint64_t key = (std::uint64_t{std::min(a, c)} << 32) | std::max(a, c);
            const auto [it, inserted] = midpoints.try_emplace(key, static_cast<std::uint32_t>(unit.size()));
            if (inserted) unit.push_back(normalized(unit[a] + unit[c]));
            return it->second;
        };
        std::vector<std::array<std::uint32_t, 3>> next;
        next.reserve(faces.size() * 4);
        for (const auto& f : faces) {
            const std::uint32_t ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
            next.push_back({f[0], ab, ca});
            next.push_back({f[1], bc, ab});
            next.push_back({f[2], ca, bc});
            next.push_back({ab, bc, ca});
        }
        faces = std::move(next);
    }
    MeshBuilder b;
    for (const Vector3& u : unit) b.vertex(Point3::origin() + u * spec.radius, Normal3(u));
    for (const auto& f : faces) b.triangle(f[0], f[1], f[2]);
    return b.take();
}

TriangleMesh torus(const TorusSpec& spec) {
    ISOLAB_CHECK(spec.minorRadius > 0 && spec.majorRadius > spec.minorRadius);
    const int m = std::max(3, spec.majorSegments);
    const int n = std::max(3, spec.minorSegments);
    MeshBuilder b;
    for (int i = 0; i < m; ++i) {
        double ct, st;
        unitCircle(i, m, ct, st);
        for (int j = 0; j < n; ++j) {
            double cp, sp;
            unitCircle(j, n, cp, sp);
            const Vector3 u{cp * ct, cp * st, sp};
            const Point3 centre{spec.majorRadius * ct, spec.majorRadius * st, 0};
            b.vertex(centre + u * spec.minorRadius, Normal3(u));
        }
    }
    const auto index = [&](int i, int j) { return static_cast<std::uint32_t>((i % m) * n + (j % n)); };
    // ∂P/∂θ × ∂P/∂φ points out of the tube.
    for (int i = 0; i < m; ++i)
        for (int j = 0; j < n; ++j) {
            b.triangle(index(i, j), index(i + 1, j), index(i + 1, j + 1));
            b.triangle(index(i, j), index(i + 1, j + 1), index(i, j + 1));
        }
    return b.take();
}

TriangleMesh box(const BoxSpec& spec) {
    ISOLAB_CHECK(spec.halfX > 0 && spec.halfY > 0 && spec.halfZ > 0);
    const int n = std::max(1, spec.subdivisions);
    const auto side = static_cast<std::size_t>(n + 1);
    std::vector<std::int64_t> lattice(side * side * side, -1);
    const double half[3] = {spec.halfX, spec.halfY, spec.halfZ};
    MeshBuilder b;
    const auto vertexAt = [&](int ijk[3]) {
        auto& slot = lattice[(static_cast<std::size_t>(ijk[2]) * side + static_cast<std::size_t>(ijk[1])) * side +
                             static_cast<std::size_t>(ijk[0])];
        if (slot < 0) {
            Point3 p;
            Normal3 normal;
            for (int a = 0; a < 3; ++a) {
                p[a] = -half[a] + 2 * half[a] * ijk[a] / n;
                // Sum of the normals of the faces this vertex lies on (one, two or three).
                double na = 0;
                if (ijk[a] == 0) na = -1;
                if (ijk[a] == n) na = 1;
                normal = normal + Normal3{a == 0 ? na : 0, a == 1 ? na : 0, a == 2 ? na : 0};
            }
            slot = b.vertex(p, normal);
        }
        return static_cast<std::uint32_t>(slot);
    };
    for (int a = 0; a < 3; ++a)
        for (const int sign : {-1, 1}) {
            // Axes (u, v) with e_u × e_v = sign · e_a, so quads (u, v)-counter-clockwise face out.
            int u = (a + 1) % 3, v = (a + 2) % 3;
            if (sign < 0) std::swap(u, v);
            for (int p = 0; p < n; ++p)
                for (int q = 0; q < n; ++q) {
                    std::uint32_t corner[4];
                    const int du[4] = {0, 1, 1, 0}, dv[4] = {0, 0, 1, 1};
                    for (int c = 0; c < 4; ++c) {
                        int ijk[3];
                        ijk[a] = sign < 0 ? 0 : n;
                        ijk[u] = p + du[c];
                        ijk[v] = q + dv[c];
                        corner[c] = vertexAt(ijk);
                    }
                    // The face's own normal at its corners (edge and corner vertices are shared).
                    const Normal3 faceNormal{a == 0 ? sign : 0.0, a == 1 ? sign : 0.0, a == 2 ? sign : 0.0};
                    for (const std::uint32_t c : corner) b.setPieceNormal(c, faceNormal);
                    b.triangle(corner[0], corner[1], corner[2]);
                    b.triangle(corner[0], corner[2], corner[3]);
                }
        }
    return b.take();
}

TriangleMesh superquadric(const SuperquadricSpec& spec) {
    ISOLAB_CHECK(spec.radiusX > 0 && spec.radiusY > 0 && spec.radiusZ > 0);
    const double ns = spec.northSouthExponent, ew = spec.eastWestExponent;
    ISOLAB_CHECK(ns > 0 && ns <= 2 && ew > 0 && ew <= 2);
    const int rings = std::max(2, spec.rings);
    const int n = std::max(3, spec.segments);
    return latitudeRows(rings, n, spec.radiusZ, [&](MeshBuilder& b, double eta) {
        // With half the rings on each side the equator η = 0 is exact when even.
        double ce = std::cos(eta), se = std::sin(eta);
        if (std::abs(se) < 1e-15) se = 0;
        for (int i = 0; i < n; ++i) {
            double cw, sw;
            unitCircle(i, n, cw, sw);
            // Barr's parametric surface and its normal (the implicit function's gradient direction).
            const Point3 p{spec.radiusX * signedPower(ce, ns) * signedPower(cw, ew),
                           spec.radiusY * signedPower(ce, ns) * signedPower(sw, ew), spec.radiusZ * signedPower(se, ns)};
            const Normal3 normal{signedPower(ce, 2 - ns) * signedPower(cw, 2 - ew) / spec.radiusX,
                                 signedPower(ce, 2 - ns) * signedPower(sw, 2 - ew) / spec.radiusY,
                                 signedPower(se, 2 - ns) / spec.radiusZ};
            b.vertex(p, normal);
        }
    });
}

}  // namespace isolab::geom
