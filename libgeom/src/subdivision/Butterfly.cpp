// The modified butterfly scheme (Zorin, Schröder and Sweldens, "Interpolating Subdivision for
// Meshes with Arbitrary Topology", SIGGRAPH 1996) for triangle meshes: interpolating (the old
// vertices stay where they are), each triangle split into four by a new vertex on every edge.
//
// Edge a-b inside the mesh, in triangles (a, b, c) and (b, a, d):
// - a and b both of valence 6 (or on the boundary): the butterfly of Dyn, Gregory and Levin with
//   w = 1/16: 1/2 on a and b, 1/8 on c and d, -1/16 on the four wing vertices across the edges
//   a-c, b-c, a-d, b-d.
// - a interior of valence k != 6 and b regular: 3/4 a + sum_j s_j v_j over a's ring v_0 = b,
//   v_1, ... in order, with k = 3: (5/12, -1/12, -1/12); k = 4: (3/8, 0, -1/8, 0);
//   k >= 5: s_j = (1/4 + cos(2 pi j / k) + 1/2 cos(4 pi j / k)) / k.
// - both interior and extraordinary: the average of the two stencils.
// Boundary (a documented variant of ZSS's boundary rules): a boundary edge takes the four-point
// rule along the boundary chain w -> a -> b -> y, (-w + 9 a + 9 b - y) / 16, so the boundary curve
// is the four-point curve of the boundary polygon. An interior edge with a boundary endpoint takes
// the extraordinary stencil of an interior extraordinary endpoint if it has one, else the butterfly
// with each wing missing across a boundary edge replaced by its reflection (the wing across a-c is
// a + c - b, exact on a regular lattice, so planes and linear data are kept).

#include "Schemes.h"

#include <cmath>
#include <numbers>
#include <vector>

#include "SchemeSupport.h"

namespace isolab::geom::detail {

using namespace schemes;

namespace {

/// ZSS's extraordinary stencil of interior vertex a for its edge to ring vertex b, added with weight @p share.
void addExtraordinary(Stencil& s, const PolygonMesh& mesh, const CornerTopology& topo, std::uint32_t a, std::uint32_t b, double share) {
    const auto fan = topo.fan(a);
    const std::size_t k = fan.size();
    std::size_t start = 0;
    while (topo.vertex(topo.next(fan[start])) != b) ++start;
    s.add(mesh.points[a], 0.75 * share);
    for (std::size_t j = 0; j < k; ++j) {
        double w;
        if (k == 3) w = j == 0 ? 5.0 / 12 : -1.0 / 12;
        else if (k == 4) w = j == 0 ? 3.0 / 8 : (j == 2 ? -1.0 / 8 : 0.0);
        else {
            const double t = 2 * std::numbers::pi * static_cast<double>(j) / static_cast<double>(k);
            w = (0.25 + std::cos(t) + 0.5 * std::cos(2 * t)) / static_cast<double>(k);
        }
        if (w != 0) s.add(mesh.points[topo.vertex(topo.next(fan[(start + j) % k]))], w * share);
    }
}

Point3 interiorEdgePoint(const PolygonMesh& mesh, const CornerTopology& topo, std::uint32_t c, const std::vector<std::uint32_t>& valence) {
    const auto& p = mesh.points;
    const std::uint32_t d = topo.opposite(c);
    const std::uint32_t a = topo.vertex(c), b = topo.vertex(d);
    const bool extraordinaryA = !topo.boundaryVertex(a) && valence[a] != 6;
    const bool extraordinaryB = !topo.boundaryVertex(b) && valence[b] != 6;
    // Around a: a's own weight is what the others leave (all the stencils are affine).
    Stencil s{p[a], {}};
    if (extraordinaryA || extraordinaryB) {
        const double share = extraordinaryA && extraordinaryB ? 0.5 : 1.0;
        if (extraordinaryA) addExtraordinary(s, mesh, topo, a, b, share);
        if (extraordinaryB) addExtraordinary(s, mesh, topo, b, a, share);
        return s.point();
    }
    const std::uint32_t cv = topo.vertex(topo.prev(c)), dv = topo.vertex(topo.prev(d));
    s.add(p[b], 0.5);
    s.add(p[cv], 0.125);
    s.add(p[dv], 0.125);
    // The wing across edge corner e (from -> to) of a triangle whose third vertex is `apex`.
    const auto wing = [&](std::uint32_t e, std::uint32_t apex) {
        const std::uint32_t o = topo.opposite(e);
        if (o != kNoCorner) return p[topo.vertex(topo.prev(o))];
        return p[topo.vertex(e)] + (p[topo.vertex(topo.next(e))] - p[apex]);  // reflection of the apex
    };
    s.add(wing(topo.next(c), a), -1.0 / 16);  // across b -> cv
    s.add(wing(topo.prev(c), b), -1.0 / 16);  // across cv -> a
    s.add(wing(topo.next(d), b), -1.0 / 16);  // across a -> dv
    s.add(wing(topo.prev(d), a), -1.0 / 16);  // across dv -> b
    return s.point();
}

PolygonMesh refineOnce(const PolygonMesh& mesh, const CornerTopology& topo) {
    const std::size_t nv = mesh.vertexCount();
    const std::size_t nc = topo.corners();
    std::vector<std::uint32_t> valence(nv, 0);
    for (std::uint32_t c = 0; c < nc; ++c) ++valence[topo.vertex(c)];  // faces; edges for interior vertices
    std::vector<std::uint32_t> edgeVertex(nc, kNoCorner);
    PolygonMesh out;
    out.points = mesh.points;
    for (std::uint32_t c = 0; c < nc; ++c) {
        const std::uint32_t d = topo.opposite(c);
        if (d != kNoCorner && d < c) {
            edgeVertex[c] = edgeVertex[d];
            continue;
        }
        edgeVertex[c] = static_cast<std::uint32_t>(out.points.size());
        if (d != kNoCorner) {
            out.points.push_back(interiorEdgePoint(mesh, topo, c, valence));
            continue;
        }
        // Boundary edge a -> b on the chain w -> a -> b -> y: the four-point rule.
        const std::uint32_t a = topo.vertex(c), b = topo.vertex(topo.next(c));
        const std::uint32_t w = topo.boundaryPrevious(a), y = topo.boundaryNext(b);
        Stencil s{mesh.points[a], {}};  // a keeps 9/16
        s.add(mesh.points[b], 9.0 / 16);
        s.add(mesh.points[w], -1.0 / 16);
        s.add(mesh.points[y], -1.0 / 16);
        out.points.push_back(s.point());
    }
    out.faceVertices.reserve(12 * mesh.faceCount());
    for (std::size_t f = 0; f < mesh.faceCount(); ++f) {
        const std::uint32_t c0 = mesh.faceStarts[f], c1 = c0 + 1, c2 = c0 + 2;
        const std::uint32_t a = mesh.faceVertices[c0], b = mesh.faceVertices[c1], c = mesh.faceVertices[c2];
        const std::uint32_t ab = edgeVertex[c0], bc = edgeVertex[c1], ca = edgeVertex[c2];
        out.addFace({a, ab, ca});
        out.addFace({b, bc, ab});
        out.addFace({c, ca, bc});
        out.addFace({ab, bc, ca});
    }
    return out;
}

}  // namespace

Result<PolygonMesh> butterflyRefine(const PolygonMesh& mesh, const SubdivisionOptions& options) {
    const auto sizes = [&](const CornerTopology& topo) -> Result<std::vector<LevelSize>> {
        // V' = V + E, F' = 4F, E' = 2E + 3F.
        std::size_t edges = (topo.corners() + topo.boundaryEdges()) / 2;
        std::vector<LevelSize> out{{mesh.vertexCount(), mesh.faceCount(), mesh.faceVertices.size()}};
        for (int l = 0; l < options.levels; ++l) {
            const LevelSize s = out.back();
            out.push_back({s.vertices + edges, 4 * s.faces, 12 * s.faces});
            edges = 2 * edges + 3 * s.faces;
        }
        return out;
    };
    return refineScheme(mesh, options, "butterfly", true, sizes,
                        [](const PolygonMesh& m, const CornerTopology& topo, int) { return refineOnce(m, topo); });
}

}  // namespace isolab::geom::detail
