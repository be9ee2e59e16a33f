// The radiosity model: patches checked and refined into conforming elements (RadiosityModel.h).
#include "RadiosityModel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unordered_map>

#include "isolab/volume/MemoryBudget.h"

namespace isolab::radiosity {

namespace {

Point3 toPoint(const std::array<float, 3>& p) { return {p[0], p[1], p[2]}; }

std::string describe(const Surface& s) {
    std::string what = s.name.empty() ? std::string("surface") : "surface '" + s.name + "'";
    if (s.node != plugin::kNoNode) what += " (node " + std::to_string(s.node) + ")";
    return what;
}

/// A triangle being refined: corners (Model::points), its surface and patch.
struct Piece {
    std::array<std::uint32_t, 3> v;
    std::uint32_t surface, patch, parent;
};

std::uint64_t edgeKey(std::uint32_t a, std::uint32_t b) {
    if (a > b) std::swap(a, b);
    return (static_cast<std::uint64_t>(a) << 32) | b;
}

/// One red-green pass: every edge in @p marked gets its midpoint (shared by both triangles of the
/// edge); a triangle with 1, 2 or 3 marked edges splits into 2, 3 or 4. Conforming because the
/// marks are per edge.
std::vector<Piece> splitPass(std::vector<Point3>& points, const std::vector<Piece>& pieces,
                             const std::unordered_map<std::uint64_t, std::uint32_t>& markedIn) {
    std::unordered_map<std::uint64_t, std::uint32_t> mid = markedIn;
    for (auto& [key, index] : mid) {
        const auto a = static_cast<std::uint32_t>(key >> 32), b = static_cast<std::uint32_t>(key & 0xffffffffu);
        index = static_cast<std::uint32_t>(points.size());
        points.push_back(lerp(points[a], points[b], 0.5));
    }
    std::vector<Piece> out;
    out.reserve(pieces.size() * 2);
    for (const Piece& p : pieces) {
        std::array<std::int64_t, 3> m{-1, -1, -1};  // m[k]: midpoint of edge (v[k], v[k+1])
        int count = 0;
        for (int k = 0; k < 3; ++k) {
            auto it = mid.find(edgeKey(p.v[static_cast<std::size_t>(k)], p.v[static_cast<std::size_t>((k + 1) % 3)]));
            if (it != mid.end()) {
                m[static_cast<std::size_t>(k)] = it->second;
                ++count;
            }
        }
        const auto make = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) { out.push_back({{a, b, c}, p.surface, p.patch, p.parent}); };
        if (count == 0) {
            out.push_back(p);
        } else if (count == 3) {
            const auto m0 = static_cast<std::uint32_t>(m[0]), m1 = static_cast<std::uint32_t>(m[1]), m2 = static_cast<std::uint32_t>(m[2]);
            make(p.v[0], m0, m2);
            make(m0, p.v[1], m1);
            make(m2, m1, p.v[2]);
            make(m0, m1, m2);
        } else {
            // Rotate so that edge 0 (v0, v1) is marked, and for two marks edge 1 (v1, v2) too.
            int r = 0;
            if (count == 1) {
                while (m[static_cast<std::size_t>(r)] < 0) ++r;
            } else {
                while (!(m[static_cast<std::size_t>(r)] >= 0 && m[static_cast<std::size_t>((r + 1) % 3)] >= 0)) ++r;
            }
            const auto at = [&](int k) { return p.v[static_cast<std::size_t>((r + k) % 3)]; };
            const auto midAt = [&](int k) { return static_cast<std::uint32_t>(m[static_cast<std::size_t>((r + k) % 3)]); };
            const std::uint32_t a = at(0), b = at(1), c = at(2), mab = midAt(0);
            if (count == 1) {
                make(a, mab, c);
                make(mab, b, c);
            } else {
                const std::uint32_t mbc = midAt(1);
                make(mab, b, mbc);
                // The quad (a, mab, mbc, c) by its shorter diagonal.
                if (distance(points[a], points[mbc]) <= distance(points[mab], points[c])) {
                    make(a, mab, mbc);
                    make(a, mbc, c);
                } else {
                    make(a, mab, c);
                    make(mab, mbc, c);
                }
            }
        }
    }
    return out;
}

void fillElements(Model& model, const std::vector<Piece>& pieces) {
    model.elements.clear();
    model.elements.reserve(pieces.size());
    for (const Piece& p : pieces) {
        Element e;
        e.v = p.v;
        e.surface = p.surface;
        e.patch = p.patch;
        const Triangle t{model.points[p.v[0]], model.points[p.v[1]], model.points[p.v[2]]};
        e.centre = t.centroid();
        e.normal = t.normal();
        e.area = t.area();
        model.elements.push_back(e);
    }
}

std::vector<Piece> piecesOf(const Model& model) {
    std::vector<Piece> pieces;
    pieces.reserve(model.size());
    for (std::size_t i = 0; i < model.size(); ++i) {
        const Element& e = model.elements[i];
        pieces.push_back({e.v, e.surface, e.patch, static_cast<std::uint32_t>(i)});
    }
    return pieces;
}

bool validColour(const Rgb& c, double lo, double hi, bool hiOpen) {
    for (int k = 0; k < 3; ++k) {
        const double v = c[k];
        if (!std::isfinite(v) || v < lo || (hiOpen ? v >= hi : v > hi)) return false;
    }
    return true;
}

std::string colourText(const Rgb& c) {
    char text[96];
    std::snprintf(text, sizeof text, "(%g, %g, %g)", c.r, c.g, c.b);
    return text;
}

}  // namespace

Triangle Model::patchTriangle(std::size_t e) const {
    const Surface& s = surfaces[elements[e].surface];
    const auto& t = s.mesh.triangles[elements[e].patch];
    return {toPoint(s.mesh.positions[t[0]]), toPoint(s.mesh.positions[t[1]]), toPoint(s.mesh.positions[t[2]])};
}

Rgb Model::emittedPower() const {
    Rgb sum;
    for (const Element& e : elements) sum += surfaces[e.surface].emission * e.area;
    return sum;
}

std::size_t modelBytes(std::size_t elements) {
    // Element (88 B), about half a point per element (24 B), the BVH (its boxes, nodes, order and
    // the leaf-order triangles, about 180 B) and the solvers' per-element vectors (B, unshot,
    // source, display: 4 x 24 B).
    return elements * (88 + 12 + 180 + 96);
}

Result<Model> buildModel(std::vector<Surface> surfaces, std::vector<PointSource> sources, const MeshingOptions& options) {
    using R = Result<Model>;
    if (!(options.maxElementSize >= 0) || !std::isfinite(options.maxElementSize))
        return R::failure("the element size must be a finite length >= 0 mm (0: the patches themselves)");
    std::vector<Diagnostic> warnings;
    Model model;
    std::vector<Piece> pieces;
    double estimate = 0;
    for (std::size_t si = 0; si < surfaces.size(); ++si) {
        Surface& s = surfaces[si];
        const std::string where = describe(s);
        if (!validColour(s.reflectance, 0, 1, true))
            return R::failure("the diffuse reflectance " + colourText(s.reflectance) +
                                  " is outside [0, 1): a surface must absorb some light, or the radiosity diverges",
                              where);
        if (!validColour(s.emission, 0, std::numeric_limits<double>::max(), false))
            return R::failure("the emission " + colourText(s.emission) + " must be finite and non-negative", where);
        const auto& mesh = s.mesh;
        for (const auto& p : mesh.positions)
            if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
                return R::failure("the mesh has a vertex with a non-finite coordinate", where);
        const auto base = static_cast<std::uint32_t>(model.points.size());
        for (const auto& p : mesh.positions) model.points.push_back(toPoint(p));
        // Zero-area triangles (slivers of isosurfaces, repeated corners) carry no energy: left out.
        double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
        for (const auto& p : mesh.positions)
            for (int k = 0; k < 3; ++k) {
                lo[k] = std::min(lo[k], static_cast<double>(p[static_cast<std::size_t>(k)]));
                hi[k] = std::max(hi[k], static_cast<double>(p[static_cast<std::size_t>(k)]));
            }
        const double diagonal = mesh.positions.empty() ? 0 : std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
        std::size_t degenerate = 0, kept = 0;
        for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f) {
            const auto& t = mesh.triangles[f];
            if (t[0] >= mesh.positions.size() || t[1] >= mesh.positions.size() || t[2] >= mesh.positions.size())
                return R::failure("triangle " + std::to_string(f) + " has a vertex index beyond the " +
                                      std::to_string(mesh.positions.size()) + " vertices",
                                  where);
            const Triangle tri{model.points[base + t[0]], model.points[base + t[1]], model.points[base + t[2]]};
            const double area = tri.area();
            if (!(area > 1e-12 * diagonal * diagonal)) {
                ++degenerate;
                continue;
            }
            ++kept;
            pieces.push_back({{base + t[0], base + t[1], base + t[2]}, static_cast<std::uint32_t>(si), f, 0});
            if (options.maxElementSize > 0) {
                const double longest = std::max({distance(tri.a, tri.b), distance(tri.b, tri.c), distance(tri.c, tri.a)});
                const double splits = std::ceil(longest / options.maxElementSize);
                estimate += std::max(1.0, splits * splits);
            } else {
                estimate += 1;
            }
        }
        if (degenerate > 0)
            warnings.push_back({Severity::Warning,
                                std::to_string(degenerate) + " of its " + std::to_string(mesh.triangles.size()) +
                                    " triangles have no area (degenerate) and are left out",
                                where});
        if (kept == 0) return R::failure("has no triangle with an area to light (degenerate or empty mesh)", where);
    }
    for (const PointSource& p : sources) {
        const std::string where = "light (node " + std::to_string(p.node) + ")";
        if (!validColour(p.irradiance, 0, std::numeric_limits<double>::max(), false))
            return R::failure("the light's colour and intensity must be finite and non-negative", where);
        if (!std::isfinite(p.position.x) || !std::isfinite(p.position.y) || !std::isfinite(p.position.z) || !std::isfinite(p.direction.x) ||
            !std::isfinite(p.direction.y) || !std::isfinite(p.direction.z))
            return R::failure("the light's position or direction is not finite", where);
    }
    if (pieces.empty()) return R::failure("there is nothing to light: no surface with a triangle");
    if (options.memoryBudgetBytes > 0 && estimate * static_cast<double>(modelBytes(1)) > static_cast<double>(options.memoryBudgetBytes))
        return R::failure("about " + std::to_string(static_cast<std::uint64_t>(estimate)) + " elements of at most " +
                          std::to_string(options.maxElementSize) + " mm would need about " +
                          volume::formatBytes(static_cast<std::uint64_t>(estimate * static_cast<double>(modelBytes(1)))) + ", beyond the memory budget of " +
                          volume::formatBytes(options.memoryBudgetBytes) + ": give a larger element size or a larger budget");
    if (estimate > 4.0e9) return R::failure("about " + std::to_string(estimate) + " elements: beyond 2^32; give a larger element size");
    model.surfaces = std::move(surfaces);
    model.sources = std::move(sources);
    if (options.maxElementSize > 0) {
        const double h = options.maxElementSize;
        for (int pass = 0; pass < 64; ++pass) {
            std::unordered_map<std::uint64_t, std::uint32_t> marked;
            for (const Piece& p : pieces)
                for (int k = 0; k < 3; ++k) {
                    const std::uint32_t a = p.v[static_cast<std::size_t>(k)], b = p.v[static_cast<std::size_t>((k + 1) % 3)];
                    if (distance(model.points[a], model.points[b]) > h) marked.emplace(edgeKey(a, b), 0);
                }
            if (marked.empty()) break;
            pieces = splitPass(model.points, pieces, marked);
        }
    }
    fillElements(model, pieces);
    return Result<Model>(std::move(model), std::move(warnings));
}

std::vector<std::uint32_t> splitElements(Model& model, const std::vector<std::uint32_t>& elements) {
    std::unordered_map<std::uint64_t, std::uint32_t> marked;
    for (std::uint32_t e : elements) {
        const auto& v = model.elements[e].v;
        for (int k = 0; k < 3; ++k) marked.emplace(edgeKey(v[static_cast<std::size_t>(k)], v[static_cast<std::size_t>((k + 1) % 3)]), 0);
    }
    std::vector<Piece> pieces = splitPass(model.points, piecesOf(model), marked);
    fillElements(model, pieces);
    std::vector<std::uint32_t> parents;
    parents.reserve(pieces.size());
    for (const Piece& p : pieces) parents.push_back(p.parent);
    return parents;
}

}  // namespace isolab::radiosity
