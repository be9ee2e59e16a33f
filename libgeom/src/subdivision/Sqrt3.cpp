// sqrt(3) subdivision (Kobbelt, "sqrt(3)-Subdivision", SIGGRAPH 2000) for triangle meshes.
//
// Each step inserts the centroid of every triangle, joins it to the triangle's corners, flips every
// old interior edge (so it joins the centroids on its two sides) and smooths the old interior
// vertices: v' = (1 - alpha_n) v + alpha_n / n sum of its n neighbours, alpha_n = (4 - 2 cos(2 pi / n)) / 9.
// The triangle count triples; two steps split each triangle's region in nine (a triadic split).
//
// Boundary (Kobbelt section 4, as CGAL's Sqrt3_subdivision): in the first step of each pair the
// boundary is left as it is (boundary edges are not flipped, boundary vertices do not move); in the
// second the boundary is trisected with the univariate cubic rules of ternary subdivision: along
// the boundary chain w -> a -> b -> y the edge a-b gets (16 a + 10 b + w) / 27 and
// (16 b + 10 a + y) / 27, an old boundary vertex b goes to (4 a + 19 b + 4 y) / 27, and the
// boundary triangle (a, b, x), which then has no centroid, is split into three by the new points.
// Steps count from the first one of each call, so an even number of levels trisects the boundary
// levels / 2 times.

#include "Schemes.h"

#include <cmath>
#include <numbers>
#include <vector>

#include "SchemeSupport.h"

namespace isolab::geom::detail {

using namespace schemes;

namespace {

PolygonMesh refineOnce(const PolygonMesh& mesh, const CornerTopology& topo, bool trisectBoundary) {
    const std::size_t nv = mesh.vertexCount();
    const std::size_t nf = mesh.faceCount();
    // Where each face's new points start, and its boundary corner when the boundary is trisected.
    std::vector<std::uint32_t> firstPoint(nf), boundaryCorner(nf, kNoCorner);
    std::size_t count = nv;
    for (std::uint32_t f = 0; f < nf; ++f) {
        firstPoint[f] = static_cast<std::uint32_t>(count);
        if (trisectBoundary)
            for (std::uint32_t c = mesh.faceStarts[f]; c < mesh.faceStarts[f + 1]; ++c)
                if (topo.opposite(c) == kNoCorner) {
                    boundaryCorner[f] = c;  // at most one after a step without trisection
                    break;
                }
        count += boundaryCorner[f] == kNoCorner ? 1 : 2;
    }
    PolygonMesh out;
    out.points.resize(count);
    const auto& p = mesh.points;
    for (std::uint32_t v = 0; v < nv; ++v) {
        out.points[v] = p[v];
        if (topo.fanStart(v) == kNoCorner) continue;
        if (topo.boundaryVertex(v)) {
            if (trisectBoundary) {
                Stencil s{p[v], {}};
                s.add(p[topo.boundaryPrevious(v)], 4.0 / 27);
                s.add(p[topo.boundaryNext(v)], 4.0 / 27);
                out.points[v] = s.point();
            }
            continue;
        }
        const auto fan = topo.fan(v);
        const double n = static_cast<double>(fan.size());
        const double alpha = (4 - 2 * std::cos(2 * std::numbers::pi / n)) / 9;
        Stencil s{p[v], {}};
        for (std::uint32_t c : fan) s.add(p[topo.vertex(topo.next(c))], alpha / n);
        out.points[v] = s.point();
    }
    for (std::uint32_t f = 0; f < nf; ++f) {
        const auto face = mesh.face(f);
        const std::uint32_t c = boundaryCorner[f];
        if (c == kNoCorner) {
            Stencil s{p[face[0]], {}};
            s.add(p[face[1]], 1.0 / 3);
            s.add(p[face[2]], 1.0 / 3);
            out.points[firstPoint[f]] = s.point();
            continue;
        }
        const std::uint32_t a = topo.vertex(c), b = topo.vertex(topo.next(c));
        Stencil nearA{p[a], {}}, nearB{p[b], {}};
        nearA.add(p[b], 10.0 / 27);
        nearA.add(p[topo.boundaryPrevious(a)], 1.0 / 27);
        nearB.add(p[a], 10.0 / 27);
        nearB.add(p[topo.boundaryNext(b)], 1.0 / 27);
        out.points[firstPoint[f]] = nearA.point();
        out.points[firstPoint[f] + 1] = nearB.point();
    }
    // The new point of face f next to its edge starting at corner c: the centroid, or in a
    // trisected boundary triangle (a, b, x) the point near b for edge b -> x, near a for x -> a.
    const auto apex = [&](std::uint32_t c) {
        const std::uint32_t f = topo.face(c);
        const std::uint32_t bc = boundaryCorner[f];
        if (bc == kNoCorner) return firstPoint[f];
        return c == topo.next(bc) ? firstPoint[f] + 1 : firstPoint[f];
    };
    out.faceVertices.reserve(3 * 3 * nf);
    for (std::uint32_t c = 0; c < topo.corners(); ++c) {
        const std::uint32_t a = topo.vertex(c), b = topo.vertex(topo.next(c));
        const std::uint32_t d = topo.opposite(c);
        if (d == kNoCorner) {
            const std::uint32_t f = topo.face(c);
            if (boundaryCorner[f] == kNoCorner) out.addFace({a, b, firstPoint[f]});
            else out.addFace({firstPoint[f], firstPoint[f] + 1, topo.vertex(topo.prev(c))});  // the middle third
            continue;
        }
        if (d < c) continue;
        // The flipped edge joins the new points on both sides of a -> b.
        out.addFace({a, apex(d), apex(c)});
        out.addFace({apex(d), b, apex(c)});
    }
    return out;
}

}  // namespace

Result<PolygonMesh> sqrt3Refine(const PolygonMesh& mesh, const SubdivisionOptions& options) {
    const auto sizes = [&](const CornerTopology& topo) -> Result<std::vector<LevelSize>> {
        // V' = V + F (+ Eb when the boundary is trisected), F' = 3F, Eb' = Eb or 3 Eb.
        std::size_t boundaryEdges = topo.boundaryEdges();
        std::vector<LevelSize> out{{mesh.vertexCount(), mesh.faceCount(), mesh.faceVertices.size()}};
        for (int l = 0; l < options.levels; ++l) {
            const LevelSize s = out.back();
            const bool trisect = l % 2 == 1;
            out.push_back({s.vertices + s.faces + (trisect ? boundaryEdges : 0), 3 * s.faces, 9 * s.faces});
            if (trisect) boundaryEdges *= 3;
        }
        return out;
    };
    return refineScheme(mesh, options, "sqrt3", true, sizes, [](const PolygonMesh& m, const CornerTopology& topo, int level) {
        return refineOnce(m, topo, level % 2 == 1 && topo.boundaryEdges() > 0);  // trisect every second step
    });
}

}  // namespace isolab::geom::detail
