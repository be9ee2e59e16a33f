// Catmull-Clark refinement (course notes 7.2; OpenSubdiv Sdc "catmark" rules): face points are
// centroids, edge points (v0 + v1 + f0 + f1) / 4, vertex points ((n - 2) v + (sum of edge
// neighbours + sum of face points) / n) / n, which on quads expands to the notes' weights
// 1/4n^2 (diagonal), 3/2n^2 (edge neighbour) and 1 - 7/4n (the vertex): 1/64, 6/64, 36/64 at
// valence 4. Sharp edges take the midpoint, crease vertices (6 v + c0 + c1) / 8, corners stay;
// semi-sharp features blend (RefinementTopology.cpp).

#include "RefinementTopology.h"
#include "Schemes.h"

namespace isolab::geom::detail {

namespace {

// Face points, and their scatter into the vertex and edge accumulators; FACE_SIZE 0: mixed.
template <int FACE_SIZE>
void facePoints(const RefinementLevel& level, const Point3* points, Point3* out) {
    const std::size_t faceCount = level.faceCount();
    Point3* faceOut = out + level.vertexCount;
    Point3* edgeOut = faceOut + faceCount;
    const std::uint32_t* fv = level.faceVerts.data();
    const std::uint32_t* fe = level.faceEdges.data();
    for (std::size_t f = 0; f < faceCount; ++f) {
        const std::uint32_t b = FACE_SIZE ? std::uint32_t(f * FACE_SIZE) : level.faceStarts[f];
        const std::uint32_t e = FACE_SIZE ? b + FACE_SIZE : level.faceStarts[f + 1];
        Point3 c{};
        for (std::uint32_t i = b; i < e; ++i) accumulate(c, points[fv[i]]);
        const double w = 1.0 / double(e - b);
        c = {c.x * w, c.y * w, c.z * w};
        faceOut[f] = c;
        for (std::uint32_t i = b; i < e; ++i) {
            accumulate(out[fv[i]], c);
            accumulate(edgeOut[fe[i]], c);
        }
    }
}

}  // namespace

void catmullClarkPoints(const RefinementLevel& level, const Point3* points, Point3* out, std::vector<std::uint32_t>& valence) {
    const std::uint32_t vertexCount = level.vertexCount;
    if (level.faceSize == 4) facePoints<4>(level, points, out);
    else if (level.faceSize == 3) facePoints<3>(level, points, out);
    else facePoints<0>(level, points, out);

    // Edge points; the vertices gather their edge neighbours on the way.
    Point3* edgeOut = out + vertexCount + level.faceCount();
    edgePointsAndNeighbours(level, points, out, edgeOut, valence, 0.25, 0.25);
    const bool sharpVertices = !level.edgeSharpness.empty() || !level.vertexSharpness.empty();
    SharpVertexData sharp;
    if (sharpVertices) gatherSharpVertexData(level, points, sharp);
    for (std::uint32_t v = 0; v < vertexCount; ++v) {
        const std::uint32_t n = valence[v];
        const Point3& p = points[v];
        Point3 smooth = p;  // an isolated vertex stays
        if (n) {
            const double vw = double(n - 2) / double(n), ew = 1.0 / double(n * n);
            const Point3& s = out[v];
            smooth = {vw * p.x + ew * s.x, vw * p.y + ew * s.y, vw * p.z + ew * s.z};
        }
        out[v] = sharpVertices ? sharpVertexPoint(level, sharp, points, v, smooth) : smooth;
    }
}

void catmullClarkChild(const RefinementLevel& parent, RefinementLevel& child, ChildTopology what) {
    const std::uint32_t vertexCount = parent.vertexCount;
    const auto faceCount = static_cast<std::uint32_t>(parent.faceCount());
    const auto edgeCount = static_cast<std::uint32_t>(parent.edgeCount());
    const auto corners = static_cast<std::uint32_t>(parent.cornerCount());
    const std::uint32_t facePoint0 = vertexCount, edgePoint0 = vertexCount + faceCount;
    const bool full = what == ChildTopology::Full;
    child.vertexCount = vertexCount + faceCount + edgeCount;
    child.faceSize = 4;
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
    // Child quad c (parent corner c, vertex v between edges ePrev and eNext): v, the point of
    // eNext, the face point, the point of ePrev; a quad's child at corner j is rotated to put v
    // at position j (Vtr's QuadRefinement does, so that the children keep the parent's
    // parametric orientation and the next level numbers its edges as Far's). Child edge c joins
    // the face point and the point of eNext; parent edge e has children corners + 2e (at its
    // first end) and + 1.
    for (std::uint32_t f = 0; f < faceCount; ++f) {
        const std::uint32_t b = parent.faceBegin(f), e = parent.faceEnd(f);
        const bool quad = e - b == 4;
        for (std::uint32_t c = b, cPrev = e - 1; c < e; cPrev = c++) {
            const std::uint32_t v = fv[c], eNext = fe[c], ePrev = fe[cPrev];
            const std::uint32_t r = quad ? c - b : 0;
            std::uint32_t* q = cfv + 4 * std::size_t(c);
            q[r] = v;
            q[(r + 1) & 3] = edgePoint0 + eNext;
            q[(r + 2) & 3] = facePoint0 + f;
            q[(r + 3) & 3] = edgePoint0 + ePrev;
            if (!full) continue;
            std::uint32_t* qe = cfe + 4 * std::size_t(c);
            qe[r] = corners + 2 * eNext + (ev[2 * eNext] == v ? 0 : 1);
            qe[(r + 1) & 3] = c;
            qe[(r + 2) & 3] = cPrev;
            qe[(r + 3) & 3] = corners + 2 * ePrev + (ev[2 * ePrev] == v ? 0 : 1);
            cev[2 * std::size_t(c)] = facePoint0 + f;
            cev[2 * std::size_t(c) + 1] = edgePoint0 + eNext;
        }
    }
    finishChildEdges(parent, child, corners, edgePoint0, full);
}

Result<PolygonMesh> catmullClarkRefine(const PolygonMesh& mesh, const SubdivisionOptions& options) {
    auto base = buildBaseLevel(mesh, options);
    if (!base) return Result<PolygonMesh>::failureFrom(base);
    return refineUniformly(std::move(*base), mesh.points, RefineScheme::CatmullClark, options.levels, options);
}

}  // namespace isolab::geom::detail
