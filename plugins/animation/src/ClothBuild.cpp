// Cloth: the particle system's validation, energies, spring forces and the builders (grid, cable,
// triangle mesh). Provot 1995 for the structural / shear / bend spring families.
#include <algorithm>
#include <bit>
#include <cmath>
#include <map>
#include <string>

#include "Cloth.h"

namespace isolab::animation {

using geom::Point3;
using geom::Vector3;

namespace {

bool finite(const Point3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }
bool finite(const Vector3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

Status checkSpringParameters(const SpringParameters& p, const char* family) {
    const std::string name = std::string(family) + " springs";
    if (!std::isfinite(p.stiffness) || p.stiffness < 0)
        return Status::failure("the stiffness must be finite and >= 0 N/m, not " + std::to_string(p.stiffness), name);
    if (!std::isfinite(p.damping) || p.damping < 0)
        return Status::failure("the damping must be finite and >= 0 N·s/m, not " + std::to_string(p.damping), name);
    if (!(p.pbdStiffness >= 0 && p.pbdStiffness <= 1))
        return Status::failure("pbdStiffness must be in [0, 1], not " + std::to_string(p.pbdStiffness), name);
    return Ok{};
}

bool makesSprings(const SpringParameters& p) { return p.enabled && (p.stiffness > 0 || p.pbdStiffness > 0); }

void addSpring(ParticleSystem& s, std::uint32_t a, std::uint32_t b, const SpringParameters& p, SpringKind kind) {
    const double rest = geom::distance(s.positions[a], s.positions[b]);
    s.springs.push_back({a, b, rest, p.stiffness, p.damping, p.pbdStiffness, kind});
}

/// The grid's 12-colour partition, as few colours as there can be (an inner particle has 12
/// springs), two per family and direction: springs of one family and direction that start on
/// columns (rows) of one parity never share a particle; bend springs, two long, by that of i/2 (j/2).
enum GridColour : std::uint32_t { Right = 0, Up = 2, Diagonal = 4, AntiDiagonal = 6, BendRight = 8, BendUp = 10 };
void addGridSpring(ParticleSystem& s, std::uint32_t a, std::uint32_t b, const SpringParameters& p, SpringKind kind,
                   std::uint32_t colour) {
    addSpring(s, a, b, p, kind);
    s.springColours.push_back(colour);
}

Status checkMass(double totalMass) {
    if (!std::isfinite(totalMass) || totalMass <= 0)
        return Status::failure("the total mass must be finite and > 0 kg, not " + std::to_string(totalMass));
    return Ok{};
}

/// Inverse masses from lumped masses (kg); pinned particles get 0.
void setInverseMasses(ParticleSystem& s, const std::vector<double>& masses) {
    s.inverseMasses.resize(masses.size());
    for (std::size_t i = 0; i < masses.size(); ++i) s.inverseMasses[i] = 1.0 / masses[i];
}

}  // namespace

Status validateParticleSystem(const ParticleSystem& s) {
    const std::size_t n = s.positions.size();
    if (n == 0) return Status::failure("the particle system has no particles");
    if (s.velocities.size() != n || s.inverseMasses.size() != n)
        return Status::failure("the particle system has " + std::to_string(n) + " positions but " +
                               std::to_string(s.velocities.size()) + " velocities and " +
                               std::to_string(s.inverseMasses.size()) + " inverse masses");
    for (std::size_t i = 0; i < n; ++i) {
        const std::string where = "particle " + std::to_string(i);
        if (!finite(s.positions[i])) return Status::failure("the position is not finite", where);
        if (!finite(s.velocities[i])) return Status::failure("the velocity is not finite", where);
        if (!std::isfinite(s.inverseMasses[i]) || s.inverseMasses[i] < 0)
            return Status::failure("the inverse mass must be finite and >= 0 (0 pins it), not " +
                                       std::to_string(s.inverseMasses[i]) + " (a negative or zero mass?)",
                                   where);
    }
    for (std::size_t k = 0; k < s.springs.size(); ++k) {
        const Spring& sp = s.springs[k];
        const std::string where = "spring " + std::to_string(k);
        if (sp.a >= n || sp.b >= n || sp.a == sp.b)
            return Status::failure("connects particles " + std::to_string(sp.a) + " and " + std::to_string(sp.b) +
                                       " of " + std::to_string(n),
                                   where);
        if (!std::isfinite(sp.restLength) || sp.restLength <= 0)
            return Status::failure("the rest length must be finite and > 0 m", where);
        if (!std::isfinite(sp.stiffness) || sp.stiffness < 0)
            return Status::failure("the stiffness is not finite and >= 0 N/m", where);
        if (!std::isfinite(sp.damping) || sp.damping < 0)
            return Status::failure("the damping is not finite and >= 0 N·s/m", where);
        if (!(sp.pbdStiffness >= 0 && sp.pbdStiffness <= 1))
            return Status::failure("pbdStiffness is not in [0, 1]", where);
    }
    for (std::size_t t = 0; t < s.triangles.size(); ++t)
        for (std::uint32_t v : s.triangles[t])
            if (v >= n)
                return Status::failure("vertex index " + std::to_string(v) + " is out of range (" + std::to_string(n) +
                                           " particles)",
                                       "triangle " + std::to_string(t));
    if (s.springColours.empty()) return Ok{};
    if (s.springColours.size() != s.springs.size())
        return Status::failure(std::to_string(s.springColours.size()) + " spring colours for " + std::to_string(s.springs.size()) +
                               " springs");
    // Two springs of one colour on one particle: the same (particle, colour) twice.
    std::vector<std::uint64_t> ends;
    ends.reserve(2 * s.springs.size());
    for (std::size_t k = 0; k < s.springs.size(); ++k)
        for (const std::uint64_t p : {s.springs[k].a, s.springs[k].b}) ends.push_back(p << 32 | s.springColours[k]);
    std::sort(ends.begin(), ends.end());
    if (const auto twice = std::adjacent_find(ends.begin(), ends.end()); twice != ends.end())
        return Status::failure("two springs of colour " + std::to_string(*twice & 0xffffffffu) + " share particle " +
                               std::to_string(*twice >> 32) + " (a colour's springs are projected at once)");
    return Ok{};
}

std::vector<std::uint32_t> colourSprings(const ParticleSystem& s) {
    // Per particle, a bit for each colour its springs have so far.
    std::vector<std::vector<std::uint64_t>> taken(s.size());
    std::vector<std::uint32_t> colours(s.springs.size());
    for (std::size_t k = 0; k < s.springs.size(); ++k) {
        std::vector<std::uint64_t>& ta = taken[s.springs[k].a];
        std::vector<std::uint64_t>& tb = taken[s.springs[k].b];
        std::size_t word = 0;
        std::uint64_t used = 0;
        for (;; ++word) {
            used = (word < ta.size() ? ta[word] : 0) | (word < tb.size() ? tb[word] : 0);
            if (~used != 0) break;
        }
        const int bit = std::countr_one(used);
        for (std::vector<std::uint64_t>* t : {&ta, &tb}) {
            if (t->size() <= word) t->resize(word + 1, 0);
            (*t)[word] |= std::uint64_t{1} << bit;
        }
        colours[k] = static_cast<std::uint32_t>(64 * word + static_cast<std::size_t>(bit));
    }
    return colours;
}

double freeMass(const ParticleSystem& s) {
    double m = 0;
    for (double w : s.inverseMasses)
        if (w > 0) m += 1.0 / w;
    return m;
}

ClothEnergy computeEnergy(const ParticleSystem& s, const Vector3& gravity) {
    ClothEnergy e;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s.isPinned(i)) continue;
        const double m = 1.0 / s.inverseMasses[i];
        e.kinetic += 0.5 * m * geom::lengthSquared(s.velocities[i]);
        e.gravitational -= m * geom::dot(gravity, s.positions[i].fromOrigin());
    }
    for (const Spring& sp : s.springs) {
        const double stretch = geom::distance(s.positions[sp.a], s.positions[sp.b]) - sp.restLength;
        e.elastic += 0.5 * sp.stiffness * stretch * stretch;
    }
    return e;
}

namespace detail {

Sym3 springStiffnessJacobian(const Point3& a, const Point3& b, double restLength, double stiffness, bool definite) {
    const Vector3 d = b - a;
    const double l = geom::length(d);
    if (!(l > 0)) return {stiffness, 0, 0, stiffness, 0, stiffness};  // coincident ends: no direction, isotropic
    const Vector3 u = d / l;
    // K = k [u uᵀ + (1 − l0/l)(I − u uᵀ)] = k [(l0/l) u uᵀ + (1 − l0/l) I].
    double transverse = 1.0 - restLength / l;
    if (definite) transverse = std::max(transverse, 0.0);
    const double along = 1.0 - transverse;  // the u uᵀ coefficient after the identity part
    Sym3 k;
    k.xx = stiffness * (along * u.x * u.x + transverse);
    k.yy = stiffness * (along * u.y * u.y + transverse);
    k.zz = stiffness * (along * u.z * u.z + transverse);
    k.xy = stiffness * along * u.x * u.y;
    k.xz = stiffness * along * u.x * u.z;
    k.yz = stiffness * along * u.y * u.z;
    return k;
}

Vector3 springForce(const Point3& a, const Point3& b, const Vector3& va, const Vector3& vb, const Spring& sp) {
    const Vector3 d = b - a;
    const double l = geom::length(d);
    if (!(l > 0)) return {};
    const Vector3 u = d / l;
    return u * (sp.stiffness * (l - sp.restLength) + sp.damping * geom::dot(vb - va, u));
}

}  // namespace detail

Result<ParticleSystem> makeGridCloth(const GridClothOptions& o) {
    if (o.nx < 2 || o.ny < 2)
        return Result<ParticleSystem>::failure("a grid cloth needs at least 2 × 2 particles, not " + std::to_string(o.nx) +
                                               " × " + std::to_string(o.ny));
    if (static_cast<long long>(o.nx) * o.ny > (1ll << 30))
        return Result<ParticleSystem>::failure("a grid cloth of " + std::to_string(o.nx) + " × " + std::to_string(o.ny) +
                                               " particles is too large");
    if (!(std::isfinite(o.width) && std::isfinite(o.height) && o.width > 0 && o.height > 0))
        return Result<ParticleSystem>::failure("the cloth's width and height must be finite and > 0 m");
    if (!finite(o.origin)) return Result<ParticleSystem>::failure("the cloth's origin is not finite");
    const Vector3 u = geom::normalized(o.uAxis), v = geom::normalized(o.vAxis);
    if (!finite(u) || !finite(v) || geom::length(geom::cross(u, v)) < 1e-6)
        return Result<ParticleSystem>::failure("the cloth's axes must be finite, non-zero and not parallel");
    if (auto m = checkMass(o.totalMass); !m) return Result<ParticleSystem>::failureFrom(m);
    for (const auto& [p, name] : {std::pair{&o.structural, "structural"}, {&o.shear, "shear"}, {&o.bend, "bend"}})
        if (auto st = checkSpringParameters(*p, name); !st) return Result<ParticleSystem>::failureFrom(st);

    const int nx = o.nx, ny = o.ny;
    ParticleSystem s;
    const std::size_t n = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
    s.positions.reserve(n);
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i)
            s.positions.push_back(o.origin + u * (o.width * i / (nx - 1)) + v * (o.height * j / (ny - 1)));
    s.velocities.assign(n, Vector3{});

    // Mass lumped by area: each cell gives a quarter of its mass to each corner.
    std::vector<double> masses(n, 0.0);
    const double cellMass = o.totalMass / ((nx - 1) * (ny - 1));
    for (int j = 0; j + 1 < ny; ++j)
        for (int i = 0; i + 1 < nx; ++i)
            for (auto [di, dj] : {std::pair{0, 0}, {1, 0}, {0, 1}, {1, 1}}) masses[gridIndex(nx, i + di, j + dj)] += cellMass / 4;
    setInverseMasses(s, masses);
    for (const auto& [i, j] : o.pinned) {
        if (i < 0 || i >= nx || j < 0 || j >= ny)
            return Result<ParticleSystem>::failure("pinned particle (" + std::to_string(i) + ", " + std::to_string(j) +
                                                   ") is outside the " + std::to_string(nx) + " × " + std::to_string(ny) +
                                                   " grid");
        s.inverseMasses[gridIndex(nx, i, j)] = 0;
    }

    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            const std::uint32_t p = gridIndex(nx, i, j);
            const auto pi = static_cast<std::uint32_t>(i % 2), pj = static_cast<std::uint32_t>(j % 2);
            if (makesSprings(o.structural)) {
                if (i + 1 < nx) addGridSpring(s, p, gridIndex(nx, i + 1, j), o.structural, SpringKind::Structural, Right + pi);
                if (j + 1 < ny) addGridSpring(s, p, gridIndex(nx, i, j + 1), o.structural, SpringKind::Structural, Up + pj);
            }
            if (makesSprings(o.shear) && i + 1 < nx && j + 1 < ny) {
                addGridSpring(s, p, gridIndex(nx, i + 1, j + 1), o.shear, SpringKind::Shear, Diagonal + pi);
                addGridSpring(s, gridIndex(nx, i + 1, j), gridIndex(nx, i, j + 1), o.shear, SpringKind::Shear, AntiDiagonal + pi);
            }
            if (makesSprings(o.bend)) {
                if (i + 2 < nx) addGridSpring(s, p, gridIndex(nx, i + 2, j), o.bend, SpringKind::Bend, BendRight + static_cast<std::uint32_t>(i / 2 % 2));
                if (j + 2 < ny) addGridSpring(s, p, gridIndex(nx, i, j + 2), o.bend, SpringKind::Bend, BendUp + static_cast<std::uint32_t>(j / 2 % 2));
            }
        }
    for (int j = 0; j + 1 < ny; ++j)
        for (int i = 0; i + 1 < nx; ++i) {
            const std::uint32_t a = gridIndex(nx, i, j), b = gridIndex(nx, i + 1, j), c = gridIndex(nx, i + 1, j + 1),
                                d = gridIndex(nx, i, j + 1);
            s.triangles.push_back({a, b, c});
            s.triangles.push_back({a, c, d});
        }
    return s;
}

Result<ParticleSystem> makeCable(const CableOptions& o) {
    if (o.particleCount < 2)
        return Result<ParticleSystem>::failure("a cable needs at least 2 particles, not " + std::to_string(o.particleCount));
    if (!finite(o.start) || !finite(o.end)) return Result<ParticleSystem>::failure("the cable's ends are not finite");
    const double span = geom::distance(o.start, o.end);
    if (!std::isfinite(o.length) || o.length <= 0 || o.length < span * (1 - 1e-12))
        return Result<ParticleSystem>::failure("the cable's length (" + std::to_string(o.length) +
                                               " m) must be finite and at least the distance between its ends (" +
                                               std::to_string(span) + " m)");
    if (auto m = checkMass(o.totalMass); !m) return Result<ParticleSystem>::failureFrom(m);
    for (const auto& [p, name] : {std::pair{&o.stretch, "stretch"}, {&o.bend, "bend"}})
        if (auto st = checkSpringParameters(*p, name); !st) return Result<ParticleSystem>::failureFrom(st);

    const int n = o.particleCount;
    const Vector3 along = span > 0 ? (o.end - o.start) / span : Vector3{1, 0, 0};
    // The dip direction: sagDirection without its component along the cable.
    Vector3 dip = o.sagDirection - along * geom::dot(o.sagDirection, along);
    if (!(geom::length(dip) > 1e-9)) dip = geom::anyPerpendicular(along);
    dip = geom::normalized(dip);
    // A V of two straight halves, each length/2 long: apex depth from Pythagoras.
    const double depth = std::sqrt(std::max(0.0, 0.25 * o.length * o.length - 0.25 * span * span));
    const Point3 apex = geom::lerp(o.start, o.end, 0.5) + dip * depth;

    ParticleSystem s;
    const double segment = o.length / (n - 1);
    for (int i = 0; i < n; ++i) {
        const double arc = segment * i;  // arc length from start
        const double half = 0.5 * o.length;
        s.positions.push_back(arc <= half ? geom::lerp(o.start, apex, half > 0 ? arc / half : 0)
                                          : geom::lerp(apex, o.end, (arc - half) / half));
    }
    s.velocities.assign(static_cast<std::size_t>(n), Vector3{});
    std::vector<double> masses(static_cast<std::size_t>(n), o.totalMass / (n - 1));
    masses.front() *= 0.5;
    masses.back() *= 0.5;
    setInverseMasses(s, masses);
    if (o.pinStart) s.inverseMasses.front() = 0;
    if (o.pinEnd) s.inverseMasses.back() = 0;
    // Rest lengths are the arc-length spacing, not the V's chords (which are shorter at the apex).
    for (int i = 0; i + 1 < n; ++i)
        if (makesSprings(o.stretch))
            s.springs.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(i + 1), segment,
                                 o.stretch.stiffness, o.stretch.damping, o.stretch.pbdStiffness, SpringKind::Structural});
    for (int i = 0; i + 2 < n; ++i)
        if (makesSprings(o.bend))
            s.springs.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(i + 2), 2 * segment,
                                 o.bend.stiffness, o.bend.damping, o.bend.pbdStiffness, SpringKind::Bend});
    s.springColours = colourSprings(s);  // first fit along the chain: segments by parity, bend springs by that of i/2
    return s;
}

Result<ParticleSystem> makeClothFromMesh(const geom::TriangleMesh& mesh, const MeshClothOptions& o) {
    using R = Result<ParticleSystem>;
    if (mesh.triangles.empty()) return R::failure("the mesh has no triangles");
    if (!std::isfinite(o.metresPerMeshUnit) || o.metresPerMeshUnit <= 0)
        return R::failure("metresPerMeshUnit must be finite and > 0");
    if (auto m = checkMass(o.totalMass); !m) return R::failureFrom(m);
    for (const auto& [p, name] : {std::pair{&o.stretch, "stretch"}, {&o.bend, "bend"}})
        if (auto st = checkSpringParameters(*p, name); !st) return R::failureFrom(st);

    const std::size_t n = mesh.positions.size();
    ParticleSystem s;
    s.positions.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
        const auto& p = mesh.positions[i];
        const Point3 q{p[0] * o.metresPerMeshUnit, p[1] * o.metresPerMeshUnit, p[2] * o.metresPerMeshUnit};
        if (!finite(q)) return R::failure("the position is not finite", "vertex " + std::to_string(i));
        s.positions.push_back(q);
    }
    s.velocities.assign(n, Vector3{});

    std::vector<double> areas(n, 0.0);
    double totalArea = 0;
    // Edge (lo, hi) -> the opposite vertices of the triangles on it.
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::uint32_t>> edges;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const auto& tri = mesh.triangles[t];
        const std::string where = "triangle " + std::to_string(t);
        for (std::uint32_t v : tri)
            if (v >= n) return R::failure("vertex index " + std::to_string(v) + " is out of range", where);
        if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) return R::failure("repeats a vertex", where);
        const double area =
            0.5 * geom::length(geom::cross(s.positions[tri[1]] - s.positions[tri[0]], s.positions[tri[2]] - s.positions[tri[0]]));
        if (!(area > 0)) return R::failure("has zero area", where);
        totalArea += area;
        for (int c = 0; c < 3; ++c) {
            areas[tri[static_cast<std::size_t>(c)]] += area / 3;
            const std::uint32_t a = tri[static_cast<std::size_t>(c)], b = tri[static_cast<std::size_t>((c + 1) % 3)];
            edges[{std::min(a, b), std::max(a, b)}].push_back(tri[static_cast<std::size_t>((c + 2) % 3)]);
        }
        s.triangles.push_back(tri);
    }
    std::vector<double> masses(n);
    for (std::size_t i = 0; i < n; ++i) {
        if (!(areas[i] > 0))
            return R::failure("is on no triangle: a cloth particle needs an area to carry mass", "vertex " + std::to_string(i));
        masses[i] = o.totalMass * areas[i] / totalArea;
    }
    setInverseMasses(s, masses);
    for (std::uint32_t p : o.pinned) {
        if (p >= n) return R::failure("pinned vertex " + std::to_string(p) + " is out of range (" + std::to_string(n) + " vertices)");
        s.inverseMasses[p] = 0;
    }

    std::size_t nonManifold = 0;
    for (const auto& [edge, opposite] : edges) {
        if (makesSprings(o.stretch)) addSpring(s, edge.first, edge.second, o.stretch, SpringKind::Structural);
        if (opposite.size() > 2) ++nonManifold;
        if (!makesSprings(o.bend)) continue;
        for (std::size_t i = 0; i < opposite.size(); ++i)
            for (std::size_t j = i + 1; j < opposite.size(); ++j)
                if (opposite[i] != opposite[j] && geom::distance(s.positions[opposite[i]], s.positions[opposite[j]]) > 0)
                    addSpring(s, opposite[i], opposite[j], o.bend, SpringKind::Bend);
    }
    s.springColours = colourSprings(s);
    Result<ParticleSystem> result(std::move(s));
    if (nonManifold > 0)
        result.addWarning(std::to_string(nonManifold) + " non-manifold edges (three or more triangles): bend springs join every pair");
    return result;
}

}  // namespace isolab::animation
