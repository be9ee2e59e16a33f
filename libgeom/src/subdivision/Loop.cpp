// Loop refinement (Loop 1987; OpenSubdiv Sdc "loop" rules), triangles only: edge points
// 3/8 (v0 + v1) + 1/8 (the two opposite vertices), vertex points (1 - n w) v + w (sum of the n
// neighbours) with Loop's original w = (5/8 - (3/8 + cos(2 pi / n) / 4)^2) / n (1/16 at valence
// 6), the weights OpenSubdiv uses. Creases, boundaries and corners as for Catmull-Clark.

#include <cmath>
#include <numbers>

#include "RefinementTopology.h"
#include "Schemes.h"

namespace isolab::geom::detail {

namespace {

/// The neighbour weight of a smooth vertex of valence n, as Sdc computes it.
double loopNeighbourWeight(std::uint32_t n) {
    if (n == 6) return 0.0625;
    const double inv = 1.0 / double(n);
    const double beta = 0.25 * std::cos(2.0 * std::numbers::pi * inv) + 0.375;
    return (0.625 - beta * beta) * inv;
}

}  // namespace

void loopPoints(const RefinementLevel& level, const Point3* points, Point3* out, std::vector<std::uint32_t>& valence) {
    const std::uint32_t vertexCount = level.vertexCount;
    Point3* edgeOut = out + vertexCount;
    const std::size_t corners = level.cornerCount();
    const std::uint32_t* fv = level.faceVerts.data();
    const std::uint32_t* fe = level.faceEdges.data();
    // Each edge gathers the vertex opposite it in each of its triangles.
    for (std::size_t c0 = 0; c0 < corners; c0 += 3) {
        accumulate(edgeOut[fe[c0]], points[fv[c0 + 2]]);
        accumulate(edgeOut[fe[c0 + 1]], points[fv[c0]]);
        accumulate(edgeOut[fe[c0 + 2]], points[fv[c0 + 1]]);
    }
    edgePointsAndNeighbours(level, points, out, edgeOut, valence, 0.375, 0.125);
    const bool sharpVertices = !level.edgeSharpness.empty() || !level.vertexSharpness.empty();
    SharpVertexData sharp;
    if (sharpVertices) gatherSharpVertexData(level, points, sharp);
    std::uint32_t lastValence = 6;
    double ew = 0.0625;
    for (std::uint32_t v = 0; v < vertexCount; ++v) {
        const std::uint32_t n = valence[v];
        const Point3& p = points[v];
        Point3 smooth = p;
        if (n) {
            if (n != lastValence) {
                lastValence = n;
                ew = loopNeighbourWeight(n);
            }
            const double vw = 1.0 - ew * double(n);
            const Point3& s = out[v];
            smooth = {vw * p.x + ew * s.x, vw * p.y + ew * s.y, vw * p.z + ew * s.z};
        }
        out[v] = sharpVertices ? sharpVertexPoint(level, sharp, points, v, smooth) : smooth;
    }
}

void loopChild(const RefinementLevel& parent, RefinementLevel& child, ChildTopology what) {
    const std::uint32_t vertexCount = parent.vertexCount;
    const auto edgeCount = static_cast<std::uint32_t>(parent.edgeCount());
    const auto corners = static_cast<std::uint32_t>(parent.cornerCount());
    const bool full = what == ChildTopology::Full;
    child.vertexCount = vertexCount + edgeCount;
    child.faceSize = 3;
    child.faceStarts.clear();
    child.faceVerts.resize(std::size_t(4) * corners);
    child.faceEdges.resize(full ? std::size_t(4) * corners : 0);
    child.edgeVerts.resize(full ? std::size_t(2) * (corners + 2 * edgeCount) : 0);
    const std::uint32_t* fv = parent.faceVerts.data();
    const std::uint32_t* fe = parent.faceEdges.data();
    const std::uint32_t* ev = parent.edgeVerts.data();
    std::uint32_t* cfv = child.faceVerts.data();
    std::uint32_t* cfe = child.faceEdges.data();
    std::uint32_t* cev = child.edgeVerts.data();
    // Triangle f has children 4f + j at its corners (v, point of eNext, point of ePrev, rotated to
    // put v at position j) and 4f + 3 in the middle (from the point of edge 1), as Vtr's
    // TriRefinement orders them; child edge 3f + j joins the points of eNext and ePrev of corner j.
    for (std::uint32_t c0 = 0; c0 < corners; c0 += 3) {
        const std::uint32_t f = c0 / 3;
        for (std::uint32_t j = 0; j < 3; ++j) {
            const std::uint32_t c = c0 + j, cPrev = c0 + (j + 2) % 3;
            const std::uint32_t v = fv[c], eNext = fe[c], ePrev = fe[cPrev];
            std::uint32_t* t = cfv + 3 * (std::size_t(4) * f + j);
            t[j] = v;
            t[(j + 1) % 3] = vertexCount + eNext;
            t[(j + 2) % 3] = vertexCount + ePrev;
            if (!full) continue;
            std::uint32_t* te = cfe + 3 * (std::size_t(4) * f + j);
            te[j] = corners + 2 * eNext + (ev[2 * eNext] == v ? 0 : 1);
            te[(j + 1) % 3] = c;
            te[(j + 2) % 3] = corners + 2 * ePrev + (ev[2 * ePrev] == v ? 0 : 1);
            cev[2 * std::size_t(c)] = vertexCount + eNext;
            cev[2 * std::size_t(c) + 1] = vertexCount + ePrev;
        }
        std::uint32_t* t = cfv + 3 * (std::size_t(4) * f + 3);
        t[0] = vertexCount + fe[c0 + 1];
        t[1] = vertexCount + fe[c0 + 2];
        t[2] = vertexCount + fe[c0];
        if (!full) continue;
        std::uint32_t* te = cfe + 3 * (std::size_t(4) * f + 3);
        te[0] = c0 + 2;
        te[1] = c0;
        te[2] = c0 + 1;
    }
    finishChildEdges(parent, child, corners, vertexCount, full);
}

Result<PolygonMesh> loopRefine(const PolygonMesh& mesh, const SubdivisionOptions& options) {
    auto base = buildBaseLevel(mesh, options);
    if (!base) return Result<PolygonMesh>::failureFrom(base);
    return refineUniformly(std::move(*base), mesh.points, RefineScheme::Loop, options.levels, options);
}

}  // namespace isolab::geom::detail
