// Cloth: collisions. Obstacles (spheres, planes, static meshes) push particles out to their thickness
// and take away the inward normal velocity with Coulomb friction on the tangential part (Bridson,
// Fedkiw & Anderson 2002, section 7.2, in its simplest form); self-collision keeps non-neighbour
// particles (and particles and triangles) a thickness apart, found with a uniform hash grid
// (Teschner et al. 2003, "Optimized spatial hashing for collision detection of deformable objects").
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "ClothInternal.h"

namespace isolab::animation {

using geom::Point3;
using geom::Vector3;

namespace detail {

Point3 closestPointOnTriangle(const Point3& p, const Point3& a, const Point3& b, const Point3& c, double& wa, double& wb,
                              double& wc) {
    // Region tests on the barycentric coordinates (vertex, edge, then face regions).
    const Vector3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = geom::dot(ab, ap), d2 = geom::dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) { wa = 1; wb = 0; wc = 0; return a; }
    const Vector3 bp = p - b;
    const double d3 = geom::dot(ab, bp), d4 = geom::dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) { wa = 0; wb = 1; wc = 0; return b; }
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        const double t = d1 / (d1 - d3);
        wa = 1 - t; wb = t; wc = 0;
        return a + ab * t;
    }
    const Vector3 cp = p - c;
    const double d5 = geom::dot(ab, cp), d6 = geom::dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) { wa = 0; wb = 0; wc = 1; return c; }
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
        const double t = d2 / (d2 - d6);
        wa = 1 - t; wb = 0; wc = t;
        return a + ac * t;
    }
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
        const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        wa = 0; wb = 1 - t; wc = t;
        return b + (c - b) * t;
    }
    const double denom = 1.0 / (va + vb + vc);
    wb = vb * denom;
    wc = vc * denom;
    wa = 1 - wb - wc;
    return a + ab * wb + ac * wc;
}

}  // namespace detail

// ---------------------------------------------------------------------------------------------
// MeshCollider

Result<MeshCollider> MeshCollider::create(const geom::TriangleMesh& mesh, double metresPerMeshUnit, double thickness,
                                          double friction) {
    using R = Result<MeshCollider>;
    if (mesh.triangles.empty()) return R::failure("the collider mesh has no triangles");
    if (!std::isfinite(metresPerMeshUnit) || metresPerMeshUnit <= 0) return R::failure("metresPerMeshUnit must be finite and > 0");
    if (!std::isfinite(thickness) || thickness < 0) return R::failure("the collider thickness must be finite and >= 0 m");
    if (!std::isfinite(friction) || friction < 0) return R::failure("the collider friction must be finite and >= 0");
    MeshCollider m;
    m.m_thickness = thickness;
    m.m_friction = friction;
    std::size_t degenerate = 0;
    double extentSum = 0;
    Point3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
    Point3 hi{-lo.x, -lo.y, -lo.z};
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        Point3 corner[3];
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t v = mesh.triangles[t][static_cast<std::size_t>(k)];
            if (v >= mesh.positions.size())
                return R::failure("vertex index " + std::to_string(v) + " is out of range", "collider triangle " + std::to_string(t));
            const auto& p = mesh.positions[v];
            corner[k] = {p[0] * metresPerMeshUnit, p[1] * metresPerMeshUnit, p[2] * metresPerMeshUnit};
            if (!std::isfinite(corner[k].x) || !std::isfinite(corner[k].y) || !std::isfinite(corner[k].z))
                return R::failure("the position is not finite", "collider vertex " + std::to_string(v));
        }
        const Vector3 n = geom::cross(corner[1] - corner[0], corner[2] - corner[0]);
        const double area2 = geom::length(n);
        if (!(area2 > 0)) {
            ++degenerate;
            continue;
        }
        m.m_triangles.push_back({corner[0], corner[1], corner[2], n / area2});
        double extent = 0;
        for (int axis = 0; axis < 3; ++axis) {
            const double a = corner[0][axis], b = corner[1][axis], c = corner[2][axis];
            extent = std::max(extent, std::max({a, b, c}) - std::min({a, b, c}));
            lo[axis] = std::min({lo[axis], a, b, c});
            hi[axis] = std::max({hi[axis], a, b, c});
        }
        extentSum += extent;
    }
    if (m.m_triangles.empty()) return R::failure("the collider mesh has only degenerate triangles");

    // A uniform grid with cells about one triangle across (at most 128 per axis).
    const double pad = thickness + 1e-9;
    for (int axis = 0; axis < 3; ++axis) {
        lo[axis] -= pad;
        hi[axis] += pad;
    }
    double cell = std::max(extentSum / static_cast<double>(m.m_triangles.size()), 1e-6);
    for (int axis = 0; axis < 3; ++axis) cell = std::max(cell, (hi[axis] - lo[axis]) / 128);
    m.m_cellSize = cell;
    m.m_gridOrigin = lo;
    for (int axis = 0; axis < 3; ++axis)
        m.m_gridDims[static_cast<std::size_t>(axis)] = std::max(1, static_cast<int>(std::ceil((hi[axis] - lo[axis]) / cell)));
    const auto [gx, gy, gz] = m.m_gridDims;
    const std::size_t cells = static_cast<std::size_t>(gx) * static_cast<std::size_t>(gy) * static_cast<std::size_t>(gz);
    std::vector<std::vector<std::uint32_t>> buckets(cells);
    const auto clampCell = [&](double v, int axis) {
        return std::clamp(static_cast<int>(std::floor((v - lo[axis]) / cell)), 0, m.m_gridDims[static_cast<std::size_t>(axis)] - 1);
    };
    for (std::size_t t = 0; t < m.m_triangles.size(); ++t) {
        const Triangle& tri = m.m_triangles[t];
        int c0[3], c1[3];
        for (int axis = 0; axis < 3; ++axis) {
            c0[axis] = clampCell(std::min({tri.a[axis], tri.b[axis], tri.c[axis]}), axis);
            c1[axis] = clampCell(std::max({tri.a[axis], tri.b[axis], tri.c[axis]}), axis);
        }
        for (int z = c0[2]; z <= c1[2]; ++z)
            for (int y = c0[1]; y <= c1[1]; ++y)
                for (int x = c0[0]; x <= c1[0]; ++x)
                    buckets[(static_cast<std::size_t>(z) * gy + y) * gx + x].push_back(static_cast<std::uint32_t>(t));
    }
    m.m_cellStart.assign(cells + 1, 0);
    for (std::size_t k = 0; k < cells; ++k) {
        m.m_cellTriangles.insert(m.m_cellTriangles.end(), buckets[k].begin(), buckets[k].end());
        m.m_cellStart[k + 1] = static_cast<std::uint32_t>(m.m_cellTriangles.size());
    }
    R result(std::move(m));
    if (degenerate > 0) result.addWarning(std::to_string(degenerate) + " degenerate collider triangles skipped");
    return result;
}

template <class F>
void MeshCollider::forEachTriangleNear(const Point3& lo, const Point3& hi, F&& f) const {
    int c0[3], c1[3];
    for (int axis = 0; axis < 3; ++axis) {
        const int dim = m_gridDims[static_cast<std::size_t>(axis)];
        const double a = (lo[axis] - m_gridOrigin[axis]) / m_cellSize, b = (hi[axis] - m_gridOrigin[axis]) / m_cellSize;
        if (b < 0 || a >= dim || !std::isfinite(a) || !std::isfinite(b)) return;
        c0[axis] = std::max(0, static_cast<int>(std::floor(a)));
        c1[axis] = std::min(dim - 1, static_cast<int>(std::floor(b)));
    }
    const auto [gx, gy, gz] = m_gridDims;
    for (int z = c0[2]; z <= c1[2]; ++z)
        for (int y = c0[1]; y <= c1[1]; ++y)
            for (int x = c0[0]; x <= c1[0]; ++x) {
                const std::size_t cellIndex = (static_cast<std::size_t>(z) * gy + y) * gx + x;
                for (std::uint32_t k = m_cellStart[cellIndex]; k < m_cellStart[cellIndex + 1]; ++k) f(m_triangles[m_cellTriangles[k]]);
            }
    (void)gz;
}

bool MeshCollider::closestPoint(const Point3& p, double radius, Point3& closest, Vector3& normal) const {
    double best = radius;
    bool found = false;
    forEachTriangleNear(p - Vector3{radius, radius, radius}, p + Vector3{radius, radius, radius}, [&](const Triangle& t) {
        double wa, wb, wc;
        const Point3 q = detail::closestPointOnTriangle(p, t.a, t.b, t.c, wa, wb, wc);
        const double d = geom::distance(p, q);
        if (d < best || (!found && d <= best)) {
            best = d;
            closest = q;
            normal = t.normal;
            found = true;
        }
    });
    return found;
}

bool MeshCollider::firstCrossing(const Point3& a, const Point3& b, double& tOut, Vector3& normal) const {
    Point3 lo, hi;
    for (int axis = 0; axis < 3; ++axis) {
        lo[axis] = std::min(a[axis], b[axis]);
        hi[axis] = std::max(a[axis], b[axis]);
    }
    bool found = false;
    double best = 2;
    const Vector3 d = b - a;
    forEachTriangleNear(lo, hi, [&](const Triangle& t) {
        // Möller–Trumbore ray/triangle test on the segment's parameter.
        const Vector3 e1 = t.b - t.a, e2 = t.c - t.a;
        const Vector3 pv = geom::cross(d, e2);
        const double det = geom::dot(e1, pv);
        if (std::abs(det) < 1e-300) return;
        const double inv = 1.0 / det;
        const Vector3 tv = a - t.a;
        const double u = geom::dot(tv, pv) * inv;
        if (u < 0 || u > 1) return;
        const Vector3 qv = geom::cross(tv, e1);
        const double v = geom::dot(d, qv) * inv;
        if (v < 0 || u + v > 1) return;
        const double s = geom::dot(e2, qv) * inv;
        if (s >= 0 && s <= 1 && s < best) {
            best = s;
            normal = t.normal;
            found = true;
        }
    });
    if (found) tOut = best;
    return found;
}

// ---------------------------------------------------------------------------------------------
// Obstacles

void ClothSimulation::resolveObstacles() {
    ParticleSystem& s = m_system;
    Workspace& w = *m_work;
    const bool positionFriction = m_options.integrator == Integrator::PositionBased;
    const auto record = [&](std::size_t i, const Vector3& n, double push, double friction) {
        if (positionFriction) {
            // Position-level Coulomb friction (Macklin et al. 2014, "Unified particle physics", 6.1):
            // the tangential displacement of the step shrinks by up to μ times the push-out.
            const Vector3 moved = s.positions[i] - w.startPositions[i];
            const Vector3 tangential = moved - n * geom::dot(moved, n);
            const double t = geom::length(tangential);
            if (t > 0) s.positions[i] -= tangential * (std::min(t, friction * push) / t);
        }
        w.inContact[i] = 1;
        w.contactNormal[i] = n;
        w.contactPush[i] += push;
        w.contactFriction[i] = friction;
    };
    // Each particle on its own (the obstacles are static): a parallel loop.
    detail::parallelEach(s.size(), m_options.threads, detail::kParticleGrain, [&](std::size_t i) {
        if (s.isPinned(i)) return;
        Point3& x = s.positions[i];
        for (const PlaneCollider& plane : m_colliders.planes) {
            const Vector3 n = geom::normalized(plane.normal);
            const double gap = geom::dot(x - plane.point, n) - plane.thickness;
            if (gap < 0) {
                x -= n * gap;
                record(i, n, -gap, plane.friction);
            }
        }
        for (const SphereCollider& sphere : m_colliders.spheres) {
            const Vector3 d = x - sphere.centre;
            const double l = geom::length(d), target = sphere.radius + sphere.thickness;
            if (l < target) {
                Vector3 n = l > 0 ? d / l : geom::normalized(w.startPositions[i] - sphere.centre);
                if (!(geom::length(n) > 0)) n = {0, 0, 1};
                x = sphere.centre + n * target;
                record(i, n, target - l, sphere.friction);
            }
        }
        for (const MeshCollider& mesh : m_colliders.meshes) {
            const Point3& start = w.startPositions[i];
            // A particle that crossed the surface during the step goes back to the side it came from.
            double t;
            Vector3 n;
            if (mesh.firstCrossing(start, x, t, n)) {
                const Vector3 side = geom::dot(start - x, n) >= 0 ? n : -n;
                const Point3 hit = start + (x - start) * t;
                const double push = geom::dot(hit - x, side) + mesh.thickness();
                x = hit + side * mesh.thickness();
                record(i, side, std::max(push, 0.0), mesh.friction());
            }
            Point3 q;
            if (mesh.closestPoint(x, mesh.thickness(), q, n)) {
                const double startSide = geom::dot(start - q, n);
                const Vector3 side = startSide > 0 || (startSide == 0 && geom::dot(x - q, n) >= 0) ? n : -n;
                const Vector3 d = x - q;
                const double l = geom::length(d);
                // On the start side, keep the distance to the closest point; otherwise go back out.
                const Vector3 out = (geom::dot(d, side) > 0 && l > 0) ? d / l : side;
                const double gap = (geom::dot(d, side) > 0 ? l : -l) - mesh.thickness();
                if (gap < 0) {
                    x = q + out * mesh.thickness();
                    record(i, out, -gap, mesh.friction());
                }
            }
        }
    });
}

// ---------------------------------------------------------------------------------------------
// Self-collision

namespace {

struct CellKey {
    long long x, y, z;
};
CellKey cellOf(const Point3& p, double cell) {
    return {static_cast<long long>(std::floor(p.x / cell)), static_cast<long long>(std::floor(p.y / cell)),
            static_cast<long long>(std::floor(p.z / cell))};
}
std::size_t hashCell(long long x, long long y, long long z, std::size_t mask) {
    // Teschner et al. 2003: three large primes, xor.
    const auto h = static_cast<unsigned long long>(x * 73856093LL) ^ static_cast<unsigned long long>(y * 19349663LL) ^
                   static_cast<unsigned long long>(z * 83492791LL);
    return static_cast<std::size_t>(h) & mask;
}

}  // namespace

void ClothSimulation::resolveSelfCollisions() {
    ParticleSystem& s = m_system;
    Workspace& w = *m_work;
    const SelfCollisionOptions& opt = m_options.selfCollision;
    // Cells at least the thickness (so the 27 around a particle hold every particle within it) and
    // about a cloth edge (so a triangle's box covers few cells).
    const double thickness = opt.thickness, cell = std::max(thickness, w.meanStructuralLength);
    const std::size_t n = s.size();

    // The hash grid of the particles (counting sort into buckets).
    std::size_t tableSize = 1;
    while (tableSize < 2 * n) tableSize <<= 1;
    const std::size_t mask = tableSize - 1;
    std::vector<std::size_t> bucketOf(n);
    w.cellStart.assign(tableSize + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
        const CellKey c = cellOf(s.positions[i], cell);
        bucketOf[i] = hashCell(c.x, c.y, c.z, mask);
        ++w.cellStart[bucketOf[i] + 1];
    }
    for (std::size_t k = 0; k < tableSize; ++k) w.cellStart[k + 1] += w.cellStart[k];
    w.cellItems.resize(n);
    {
        std::vector<std::uint32_t> fill(w.cellStart.begin(), w.cellStart.end() - 1);
        for (std::size_t i = 0; i < n; ++i) w.cellItems[fill[bucketOf[i]]++] = static_cast<std::uint32_t>(i);
    }

    // Projects C = Σ g_k (x_k · n) − thickness >= 0 (ClothInternal.h) and records the contact.
    const auto project = [&](Workspace::SelfContact& c) {
        double value = -thickness, denominator = 0;
        for (int k = 0; k < c.count; ++k) {
            value += c.coefficient[static_cast<std::size_t>(k)] * geom::dot(s.positions[c.index[static_cast<std::size_t>(k)]].fromOrigin(), c.normal);
            denominator += c.coefficient[static_cast<std::size_t>(k)] * c.coefficient[static_cast<std::size_t>(k)] *
                           s.inverseMasses[c.index[static_cast<std::size_t>(k)]];
        }
        if (value >= 0 || denominator <= 0) return;
        const double lambda = -value / denominator;
        for (int k = 0; k < c.count; ++k) {
            const std::uint32_t p = c.index[static_cast<std::size_t>(k)];
            s.positions[p] += c.normal * (lambda * c.coefficient[static_cast<std::size_t>(k)] * s.inverseMasses[p]);
        }
        w.selfContacts.push_back(c);
    };

    // Point–point.
    for (std::size_t i = 0; i < n; ++i) {
        const CellKey c = cellOf(s.positions[i], cell);
        for (long long dz = -1; dz <= 1; ++dz)
            for (long long dy = -1; dy <= 1; ++dy)
                for (long long dx = -1; dx <= 1; ++dx) {
                    const std::size_t bucket = hashCell(c.x + dx, c.y + dy, c.z + dz, mask);
                    for (std::uint32_t k = w.cellStart[bucket]; k < w.cellStart[bucket + 1]; ++k) {
                        const std::uint32_t j = w.cellItems[k];
                        if (j <= i || (s.isPinned(i) && s.isPinned(j))) continue;
                        const Vector3 d = s.positions[j] - s.positions[i];
                        const double l2 = geom::lengthSquared(d);
                        if (l2 >= thickness * thickness) continue;
                        if (detail::inRow(w.neighbourStart, w.neighbours, static_cast<std::uint32_t>(i), j)) continue;
                        const double l = std::sqrt(l2);
                        Vector3 normal = l > 0 ? d / l : geom::normalized(w.startPositions[j] - w.startPositions[i]);
                        if (!(geom::length(normal) > 0)) normal = {0, 0, 1};
                        Workspace::SelfContact contact;
                        contact.index = {static_cast<std::uint32_t>(i), j, 0, 0};
                        contact.coefficient = {-1, 1, 0, 0};
                        contact.count = 2;
                        contact.normal = normal;
                        project(contact);
                    }
                }
    }

    // Point–triangle: each triangle's box, widened by the thickness, against the particles' grid.
    if (!opt.pointTriangle) return;
    for (const auto& tri : s.triangles) {
        const Point3 &a = s.positions[tri[0]], &b = s.positions[tri[1]], &c = s.positions[tri[2]];
        const Point3 boxLo{std::min({a.x, b.x, c.x}) - thickness, std::min({a.y, b.y, c.y}) - thickness,
                           std::min({a.z, b.z, c.z}) - thickness};
        const Point3 boxHi{std::max({a.x, b.x, c.x}) + thickness, std::max({a.y, b.y, c.y}) + thickness,
                           std::max({a.z, b.z, c.z}) + thickness};
        const CellKey lo = cellOf(boxLo, cell), hi = cellOf(boxHi, cell);
        const double cells = static_cast<double>(hi.x - lo.x + 1) * static_cast<double>(hi.y - lo.y + 1) *
                             static_cast<double>(hi.z - lo.z + 1);
        const auto test = [&](std::uint32_t p) {
            const Point3& x = s.positions[p];
            if (x.x < boxLo.x || x.y < boxLo.y || x.z < boxLo.z || x.x > boxHi.x || x.y > boxHi.y || x.z > boxHi.z) return;
            if (p == tri[0] || p == tri[1] || p == tri[2]) return;
            if (s.isPinned(p) && s.isPinned(tri[0]) && s.isPinned(tri[1]) && s.isPinned(tri[2])) return;
            double wa, wb, wc;
            const Point3 q = detail::closestPointOnTriangle(x, a, b, c, wa, wb, wc);
            if (geom::distance(x, q) >= thickness) return;
            for (std::uint32_t v : tri)
                if (detail::inRow(w.ringStart, w.ring, p, v)) return;
            // The side is the one the particle was on at the start of the step.
            const Point3 &a0 = w.startPositions[tri[0]], &b0 = w.startPositions[tri[1]], &c0 = w.startPositions[tri[2]];
            const double startSide = geom::dot(w.startPositions[p] - a0, geom::cross(b0 - a0, c0 - a0));
            Vector3 normal = geom::normalized(geom::cross(s.positions[tri[1]] - s.positions[tri[0]], s.positions[tri[2]] - s.positions[tri[0]]));
            if (!(geom::length(normal) > 0)) return;
            if (startSide < 0 || (startSide == 0 && geom::dot(x - q, normal) < 0)) normal = -normal;
            Workspace::SelfContact contact;
            contact.index = {p, tri[0], tri[1], tri[2]};
            contact.coefficient = {1, -wa, -wb, -wc};
            contact.count = 4;
            contact.normal = normal;
            project(contact);
        };
        if (cells > static_cast<double>(n)) {
            for (std::uint32_t p = 0; p < n; ++p) test(p);
            continue;
        }
        for (long long z = lo.z; z <= hi.z; ++z)
            for (long long y = lo.y; y <= hi.y; ++y)
                for (long long x = lo.x; x <= hi.x; ++x) {
                    const std::size_t bucket = hashCell(x, y, z, mask);
                    for (std::uint32_t k = w.cellStart[bucket]; k < w.cellStart[bucket + 1]; ++k) test(w.cellItems[k]);
                }
    }
}

// ---------------------------------------------------------------------------------------------
// Both, and the velocity response

void ClothSimulation::resolveCollisions(bool positionBased) {
    ParticleSystem& s = m_system;
    Workspace& w = *m_work;
    w.selfContacts.clear();
    const bool self = m_options.selfCollision.enabled;
    const bool any = self || !m_colliders.planes.empty() || !m_colliders.spheres.empty() || !m_colliders.meshes.empty();
    const double h = m_options.timeStep;
    if (any) {
        const int passes = std::max(m_options.collisionIterations, self ? m_options.selfCollision.iterations : 0);
        for (int pass = 0; pass < passes; ++pass) {
            if (self) resolveSelfCollisions();
            resolveObstacles();  // last, so the obstacles win
        }
    }
    if (positionBased)
        detail::parallelEach(s.size(), m_options.threads, detail::kParticleGrain, [&](std::size_t i) {
            if (!s.isPinned(i)) s.velocities[i] = (s.positions[i] - w.startPositions[i]) / h;
        });
    if (!any) return;

    // Obstacles: no velocity into the surface; Coulomb friction takes up to μ times the normal
    // velocity change from the tangential velocity (position-based: the push-out over h).
    detail::parallelEach(s.size(), m_options.threads, detail::kParticleGrain, [&](std::size_t i) {
        if (!w.inContact[i]) return;
        Vector3& v = s.velocities[i];
        const Vector3 n = w.contactNormal[i];
        const double vn = geom::dot(v, n);
        double normalChange = 0;
        if (vn < 0) {
            v -= n * vn;
            normalChange = -vn;
        }
        if (positionBased) return;  // friction acted on the positions (resolveObstacles)
        const Vector3 tangential = v - n * geom::dot(v, n);
        const double vt = geom::length(tangential);
        if (vt > 0) v -= tangential * (std::min(vt, w.contactFriction[i] * normalChange) / vt);
    });

    // Self contacts (velocity-level integrators): no approaching relative normal velocity, friction on
    // the relative tangential velocity, both as impulses weighted by the inverse masses.
    if (positionBased) return;
    const double mu = m_options.selfCollision.friction;
    for (const Workspace::SelfContact& c : w.selfContacts) {
        double relative = 0, denominator = 0;
        Vector3 relativeVelocity;
        for (int k = 0; k < c.count; ++k) {
            const auto kk = static_cast<std::size_t>(k);
            relativeVelocity += s.velocities[c.index[kk]] * c.coefficient[kk];
            denominator += c.coefficient[kk] * c.coefficient[kk] * s.inverseMasses[c.index[kk]];
        }
        relative = geom::dot(relativeVelocity, c.normal);
        if (relative >= 0 || denominator <= 0) continue;
        const Vector3 tangential = relativeVelocity - c.normal * relative;
        const double vt = geom::length(tangential);
        const Vector3 impulse = c.normal * (-relative / denominator) -
                                (vt > 0 ? tangential * (std::min(vt, -mu * relative) / (vt * denominator)) : Vector3{});
        for (int k = 0; k < c.count; ++k) {
            const auto kk = static_cast<std::size_t>(k);
            s.velocities[c.index[kk]] += impulse * (c.coefficient[kk] * s.inverseMasses[c.index[kk]]);
        }
    }
}

}  // namespace isolab::animation
