// limitSurface(): closed-form limit positions and normals of the cage's vertices (Catmull-Clark:
// Halstead, Kass and DeRose 1993, with the tangent masks OpenSubdiv's Sdc uses; Loop: Loop 1987;
// crease and boundary vertices the cubic B-spline curve limit (p[i-1] + 4 p[i] + p[i+1]) / 6 and
// Biermann et al.'s cross tangents; corners stay). The masks are exact only on quads
// (Catmull-Clark) and once no semi-sharp feature is left, so the cage is first refined max(1,
// ceil(largest semi-sharp sharpness)) levels (Catmull-Clark) or ceil(...) levels (Loop), and the
// masks are applied to the cage vertices' descendants there (vertex children come first).

#include <algorithm>
#include <cmath>
#include <numbers>

#include "RefinementTopology.h"
#include "isolab/geom/Subdivision.h"

namespace isolab::geom {

namespace {

using detail::RefinementLevel;

/// The one-ring of a vertex in counter-clockwise order: edges[i] ends at the i-th neighbour,
/// face i lies between edges i and i + 1 (diagonal: its vertex opposite, for quads); a boundary
/// vertex starts at its leading boundary edge and has one more edge than faces.
struct Ring {
    std::vector<std::uint32_t> neighbours, edgeIds, diagonals;
    std::size_t faces = 0;
};

struct LimitPoint {
    Point3 position;
    Vector3 tan1, tan2;
};

/// Corners of the level grouped by their vertex, for the first @p vertexCount vertices.
struct CornerIndex {
    std::vector<std::uint32_t> start, corners;
};

CornerIndex cornersByVertex(const RefinementLevel& level, std::uint32_t vertexCount) {
    CornerIndex index;
    index.start.assign(vertexCount + 1, 0);
    for (const std::uint32_t v : level.faceVerts)
        if (v < vertexCount) ++index.start[v + 1];
    for (std::uint32_t v = 0; v < vertexCount; ++v) index.start[v + 1] += index.start[v];
    index.corners.resize(index.start[vertexCount]);
    std::vector<std::uint32_t> fill(index.start.begin(), index.start.end() - 1);
    for (std::uint32_t c = 0; c < level.faceVerts.size(); ++c)
        if (level.faceVerts[c] < vertexCount) index.corners[fill[level.faceVerts[c]]++] = c;
    return index;
}

Ring ringOf(const RefinementLevel& level, const CornerIndex& index, std::uint32_t v) {
    const std::uint32_t k = level.faceSize;  // refined levels are all quads or all triangles
    struct Corner {
        std::uint32_t c, next, prev;
    };
    std::vector<Corner> around;
    for (std::uint32_t i = index.start[v]; i < index.start[v + 1]; ++i) {
        const std::uint32_t c = index.corners[i], f0 = c - c % k;
        around.push_back({c, level.faceVerts[f0 + (c - f0 + 1) % k], level.faceVerts[f0 + (c - f0 + k - 1) % k]});
    }
    Ring ring;
    if (around.empty()) return ring;
    // Start where no face precedes (the leading boundary edge), else anywhere.
    std::size_t first = 0;
    for (std::size_t i = 0; i < around.size(); ++i) {
        const bool preceded = std::any_of(around.begin(), around.end(), [&](const Corner& o) { return o.prev == around[i].next; });
        if (!preceded) {
            first = i;
            break;
        }
    }
    std::size_t at = first;
    for (std::size_t n = 0; n < around.size(); ++n) {
        const Corner& c = around[at];
        const std::uint32_t f0 = c.c - c.c % k;
        ring.neighbours.push_back(c.next);
        ring.edgeIds.push_back(level.faceEdges[c.c]);
        ring.diagonals.push_back(k == 4 ? level.faceVerts[f0 + (c.c - f0 + 2) % 4] : c.prev);
        ++ring.faces;
        const auto nextFace = std::find_if(around.begin(), around.end(), [&](const Corner& o) { return o.next == c.prev; });
        if (nextFace == around.end()) {  // boundary: the trailing edge closes the ring
            ring.neighbours.push_back(c.prev);
            ring.edgeIds.push_back(level.faceEdges[f0 + (c.c - f0 + k - 1) % k]);
            break;
        }
        at = std::size_t(nextFace - around.begin());
        if (at == first) break;
    }
    return ring;
}

/// Weighted sum helper: the vertex, the ring's neighbours and diagonals.
struct Mask {
    double vertex = 0;
    std::vector<double> edges, faces;
};

Vector3 applyMask(const Mask& m, const Point3* points, std::uint32_t v, const Ring& ring) {
    Vector3 s = points[v].fromOrigin() * m.vertex;
    for (std::size_t i = 0; i < m.edges.size(); ++i) s += points[ring.neighbours[i]].fromOrigin() * m.edges[i];
    for (std::size_t i = 0; i < m.faces.size(); ++i) s += points[ring.diagonals[i]].fromOrigin() * m.faces[i];
    return s;
}

enum class Rule { Smooth, Crease, Corner };

LimitPoint limitAt(const RefinementLevel& level, const Point3* points, std::uint32_t v, Ring ring, bool catmark) {
    const std::size_t ne = ring.neighbours.size(), nf = ring.faces;
    int sharpEdges = 0;
    for (const auto e : ring.edgeIds) sharpEdges += !level.edgeSharpness.empty() && level.edgeSharpness[e] > 0.0f;
    const bool sharpVertex = !level.vertexSharpness.empty() && level.vertexSharpness[v] > 0.0f;
    const Rule rule = sharpVertex || sharpEdges > 2 || ne == 0 ? Rule::Corner : sharpEdges == 2 ? Rule::Crease : Rule::Smooth;
    LimitPoint out;
    Mask pos, t1, t2;
    pos.edges.assign(ne, 0.0);
    pos.faces.assign(catmark ? nf : 0, 0.0);
    t1 = t2 = pos;
    if (rule == Rule::Corner || (rule == Rule::Smooth && catmark && nf == 2)) {
        pos.vertex = 1;
        if (ne >= 2) {
            t1.vertex = t2.vertex = -1;
            t1.edges[0] = 1;
            t2.edges[1] = 1;
        }
    } else if (rule == Rule::Smooth) {
        const double n = double(nf);
        if (catmark) {
            const double fw = 1.0 / (n * (n + 5.0)), ew = 4.0 * fw;
            pos.vertex = 1.0 - n * (ew + fw);
            std::fill(pos.edges.begin(), pos.edges.end(), ew);
            std::fill(pos.faces.begin(), pos.faces.end(), fw);
            const double theta = 2.0 * std::numbers::pi / n;
            const double lambda = 5.0 / 16.0 + (std::cos(theta) + std::cos(theta / 2) * std::sqrt(2.0 * (9.0 + std::cos(theta)))) / 16.0;
            const double faceScale = 1.0 / (4.0 * lambda - 1.0);
            for (std::size_t i = 0; i < nf; ++i) {
                const double a = double(i) * theta;
                t1.edges[i] = 4.0 * std::cos(a);
                t1.faces[i] = faceScale * (std::cos(a) + std::cos(a + theta));
                t2.edges[i] = 4.0 * std::cos(a - theta);
                t2.faces[i] = faceScale * (std::cos(a - theta) + std::cos(a));
            }
        } else {
            double ew = 1.0 / 12.0;
            if (nf != 6) {
                const double beta = 0.25 * std::cos(2.0 * std::numbers::pi / n) + 0.375;
                const double gamma = (0.625 - beta * beta) / n;
                ew = 1.0 / (n + 3.0 / (8.0 * gamma));
            }
            pos.vertex = 1.0 - ew * n;
            std::fill(pos.edges.begin(), pos.edges.end(), ew);
            for (std::size_t i = 0; i < nf; ++i) {
                t1.edges[i] = std::cos(2.0 * std::numbers::pi * double(i) / n);
                t2.edges[i] = std::sin(2.0 * std::numbers::pi * double(i) / n);
            }
        }
    } else {
        // Rotate an interior ring so that its first sharp edge leads: the cross tangent is then
        // the one of the counter-clockwise span from it to the second (one side of the crease).
        if (ne == nf) {
            std::size_t s = 0;
            while (level.edgeSharpness[ring.edgeIds[s]] <= 0.0f) ++s;
            std::rotate(ring.neighbours.begin(), ring.neighbours.begin() + long(s), ring.neighbours.end());
            std::rotate(ring.edgeIds.begin(), ring.edgeIds.begin() + long(s), ring.edgeIds.end());
            std::rotate(ring.diagonals.begin(), ring.diagonals.begin() + long(s), ring.diagonals.end());
        }
        std::size_t a = 0, b = ne - 1;
        while (level.edgeSharpness[ring.edgeIds[b]] <= 0.0f) --b;
        pos.vertex = 4.0 / 6.0;
        pos.edges[a] = pos.edges[b] = 1.0 / 6.0;
        const std::size_t inner = b - a - 1;
        if (catmark) {
            t1.edges[a] = 0.5;
            t1.edges[b] = -0.5;
            if (inner == 1) {
                t2.vertex = -4.0 / 6.0;
                t2.edges[a] = t2.edges[b] = -1.0 / 6.0;
                t2.edges[a + 1] = 4.0 / 6.0;
                t2.faces[a] = t2.faces[a + 1] = 1.0 / 6.0;
            } else if (inner > 1) {  // Biermann, Levin and Zorin 2000
                const double k = double(inner + 1), theta = std::numbers::pi / k;
                const double denom = 1.0 / (k * (3.0 + std::cos(theta))), r = (std::cos(theta) + 1.0) / std::sin(theta);
                t2.vertex = 4.0 * r * (std::cos(theta) - 1.0) * denom;
                t2.edges[a] = t2.edges[b] = -r * (1.0 + 2.0 * std::cos(theta)) * denom;
                t2.faces[a] = std::sin(theta) * denom;
                for (std::size_t i = 1; i < inner + 1; ++i) {
                    t2.edges[a + i] = 4.0 * std::sin(double(i) * theta) * denom;
                    t2.faces[a + i] = (std::sin(double(i) * theta) + std::sin(double(i + 1) * theta)) * denom;
                }
            } else {
                t2.vertex = -6.0;
                t2.edges[a] = t2.edges[b] = 3.0;
            }
        } else {
            t1.edges[a] = 1.5;
            t1.edges[b] = -1.5;
            const double root3 = std::sqrt(3.0);
            if (inner == 2) {
                t2.vertex = -root3;
                t2.edges[a] = t2.edges[b] = -root3 / 2;
                t2.edges[a + 1] = t2.edges[a + 2] = root3;
            } else if (inner > 2) {
                const double theta = std::numbers::pi / double(inner + 1);
                t2.edges[a] = t2.edges[b] = -3.0 * std::sin(theta);
                for (std::size_t i = 1; i <= inner; ++i) t2.edges[a + i] = -6.0 * (std::cos(theta) - 1.0) * std::sin(double(i) * theta);
            } else if (inner == 1) {
                t2.vertex = -3.0;
                t2.edges[a + 1] = 3.0;
            } else {
                t2.vertex = -6.0;
                t2.edges[a] = t2.edges[b] = 3.0;
            }
        }
    }
    out.position = Point3(applyMask(pos, points, v, ring).vec());
    out.tan1 = applyMask(t1, points, v, ring);
    out.tan2 = applyMask(t2, points, v, ring);
    return out;
}

}  // namespace

Result<LimitSurface> limitSurface(const PolygonMesh& mesh, SubdivisionScheme scheme, const SubdivisionOptions& options) {
    if (scheme != SubdivisionScheme::CatmullClark && scheme != SubdivisionScheme::Loop)
        return Result<LimitSurface>::failure(std::string("limit surfaces are for catmull-clark and loop, not ") + schemeName(scheme));
    const auto valid = estimateSubdivision(mesh, scheme, 0);
    if (!valid) return Result<LimitSurface>::failureFrom(valid);
    const bool catmark = scheme == SubdivisionScheme::CatmullClark;
    int levels = 1;  // Loop's masks are exact on the cage too, but Far takes its tangents from level 1
    const auto semiSharpLevels = [](double s) { return s > 0 && s < double(detail::kInfiniteSharpness) ? int(std::ceil(s)) : 0; };
    for (const auto& c : options.creases) levels = std::max(levels, semiSharpLevels(c.sharpness));
    for (const auto& c : options.corners) levels = std::max(levels, semiSharpLevels(c.sharpness));
    SubdivisionOptions plain = options;
    plain.progress = nullptr;
    auto base = detail::buildBaseLevel(mesh, plain);
    if (!base) return Result<LimitSurface>::failureFrom(base);
    RefinementLevel last;
    const auto refined = detail::refineUniformly(std::move(*base), mesh.points, catmark ? detail::RefineScheme::CatmullClark : detail::RefineScheme::Loop,
                                                 levels, plain, &last);
    if (!refined) return Result<LimitSurface>::failureFrom(refined);
    const auto vertexCount = static_cast<std::uint32_t>(mesh.vertexCount());
    const CornerIndex index = cornersByVertex(last, vertexCount);
    LimitSurface surface;
    surface.positions.resize(vertexCount);
    surface.normals.resize(vertexCount);
    for (std::uint32_t v = 0; v < vertexCount; ++v) {
        const LimitPoint p = limitAt(last, refined->points.data(), v, ringOf(last, index, v), catmark);
        surface.positions[v] = p.position;
        const Vector3 n = cross(p.tan1, p.tan2);
        const double len = length(n);
        surface.normals[v] = len > 0 ? n / len : Vector3{};
    }
    return surface;
}

}  // namespace isolab::geom
