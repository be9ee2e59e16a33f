// The refinement topology shared by Catmull-Clark and Loop (RefinementTopology.h): the cage's
// edges from sorted per-vertex half-edge buckets, child sharpness under Sdc's uniform crease
// method, the vertex rules and the level-by-level driver.

#include "RefinementTopology.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace isolab::geom::detail {

namespace {

std::string sharpnessProblem(double s) {
    if (std::isnan(s)) return "sharpness is NaN";
    if (s < 0) return "negative sharpness " + std::to_string(s);
    return {};
}

}  // namespace

Result<RefinementLevel> buildBaseLevel(const PolygonMesh& mesh, const SubdivisionOptions& options) {
    RefinementLevel level;
    const auto vertexCount = static_cast<std::uint32_t>(mesh.vertexCount());
    const std::size_t faceCount = mesh.faceCount();
    level.vertexCount = vertexCount;
    level.faceSize = mesh.allTriangles() ? 3 : (mesh.allQuads() ? 4 : 0);
    if (level.faceSize == 0) level.faceStarts = mesh.faceStarts;
    level.faceVerts = mesh.faceVertices;
    const std::size_t corners = level.faceVerts.size();

    // Half-edges bucketed by their lower vertex: the edge a-b is found by a short scan of the
    // bucket of min(a, b), never by hashing.
    std::vector<std::uint32_t> bucketStart(vertexCount + 1, 0);
    std::vector<std::uint32_t> facesAtVertex(vertexCount, 0);
    for (std::size_t f = 0; f < faceCount; ++f) {
        const std::uint32_t b = mesh.faceStarts[f], e = mesh.faceStarts[f + 1];
        for (std::uint32_t c = b; c < e; ++c) {
            const std::uint32_t u = level.faceVerts[c], w = level.faceVerts[c + 1 == e ? b : c + 1];
            ++bucketStart[std::min(u, w) + 1];
            ++facesAtVertex[u];
        }
    }
    for (std::uint32_t v = 0; v < vertexCount; ++v) bucketStart[v + 1] += bucketStart[v];
    std::vector<std::uint32_t> bucketFill(bucketStart.begin(), bucketStart.end() - 1);
    std::vector<std::uint32_t> bucketOther(corners), bucketEdge(corners);
    std::vector<std::uint8_t> edgeFaceCount;
    level.faceEdges.resize(corners);
    level.edgeVerts.reserve(corners + 2);
    edgeFaceCount.reserve(corners / 2 + 1);
    for (std::size_t f = 0; f < faceCount; ++f) {
        const std::uint32_t b = mesh.faceStarts[f], e = mesh.faceStarts[f + 1];
        for (std::uint32_t c = b; c < e; ++c) {
            const std::uint32_t u = level.faceVerts[c], w = level.faceVerts[c + 1 == e ? b : c + 1];
            const std::uint32_t lo = std::min(u, w), hi = std::max(u, w);
            std::uint32_t edge = ~0u;
            for (std::uint32_t i = bucketStart[lo]; i < bucketFill[lo]; ++i)
                if (bucketOther[i] == hi) { edge = bucketEdge[i]; break; }
            if (edge == ~0u) {
                edge = static_cast<std::uint32_t>(level.edgeVerts.size() / 2);
                level.edgeVerts.push_back(u);
                level.edgeVerts.push_back(w);
                edgeFaceCount.push_back(0);
                bucketOther[bucketFill[lo]] = hi;
                bucketEdge[bucketFill[lo]++] = edge;
            }
            ++edgeFaceCount[edge];
            level.faceEdges[c] = edge;
        }
    }
    const std::size_t edgeCount = level.edgeCount();
    const auto findEdge = [&](std::uint32_t a, std::uint32_t b) {
        const std::uint32_t lo = std::min(a, b), hi = std::max(a, b);
        for (std::uint32_t i = bucketStart[lo]; i < bucketFill[lo]; ++i)
            if (bucketOther[i] == hi) return bucketEdge[i];
        return ~0u;
    };

    bool anyBoundary = false;
    for (std::size_t e = 0; e < edgeCount; ++e) anyBoundary |= edgeFaceCount[e] == 1;
    if (anyBoundary || !options.creases.empty()) {
        level.edgeSharpness.assign(edgeCount, 0.0f);
        for (std::size_t i = 0; i < options.creases.size(); ++i) {
            const auto& crease = options.creases[i];
            const std::string where = "crease " + std::to_string(i);
            if (auto problem = sharpnessProblem(crease.sharpness); !problem.empty()) return Result<RefinementLevel>::failure(problem, where);
            const std::uint32_t edge = crease.a < vertexCount && crease.b < vertexCount ? findEdge(crease.a, crease.b) : ~0u;
            if (edge == ~0u)
                return Result<RefinementLevel>::failure("edge " + std::to_string(crease.a) + "-" + std::to_string(crease.b) + " does not exist in the mesh", where);
            level.edgeSharpness[edge] = static_cast<float>(std::min(crease.sharpness, double(kInfiniteSharpness)));
        }
        // Sdc::Crease::SharpenBoundaryEdge: boundary edges are always infinitely sharp.
        for (std::size_t e = 0; e < edgeCount; ++e)
            if (edgeFaceCount[e] == 1) level.edgeSharpness[e] = kInfiniteSharpness;
    }
    const bool boundaryCorners = anyBoundary && options.boundary == BoundaryInterpolation::EdgeAndCorner;
    if (!options.corners.empty() || boundaryCorners) {
        level.vertexSharpness.assign(vertexCount, 0.0f);
        for (std::size_t i = 0; i < options.corners.size(); ++i) {
            const auto& corner = options.corners[i];
            const std::string where = "corner " + std::to_string(i);
            if (auto problem = sharpnessProblem(corner.sharpness); !problem.empty()) return Result<RefinementLevel>::failure(problem, where);
            if (corner.vertex >= vertexCount)
                return Result<RefinementLevel>::failure("vertex " + std::to_string(corner.vertex) + " out of range (" + std::to_string(vertexCount) + " vertices)", where);
            level.vertexSharpness[corner.vertex] = static_cast<float>(std::min(corner.sharpness, double(kInfiniteSharpness)));
        }
        // Sdc::Crease::SharpenBoundaryVertex under VTX_BOUNDARY_EDGE_AND_CORNER: a boundary
        // vertex with a single face is a corner.
        if (boundaryCorners)
            for (std::uint32_t v = 0; v < vertexCount; ++v)
                if (facesAtVertex[v] == 1) level.vertexSharpness[v] = kInfiniteSharpness;
    }
    return level;
}

void subdivideSharpness(const RefinementLevel& parent, RefinementLevel& child, std::size_t interiorEdges) {
    child.edgeSharpness.clear();
    child.vertexSharpness.clear();
    if (!parent.edgeSharpness.empty()) {
        const std::size_t edgeCount = parent.edgeCount();
        child.edgeSharpness.assign(interiorEdges + 2 * edgeCount, 0.0f);
        bool any = false;
        for (std::size_t e = 0; e < edgeCount; ++e) {
            const float s = decrementSharpness(parent.edgeSharpness[e]);
            child.edgeSharpness[interiorEdges + 2 * e] = child.edgeSharpness[interiorEdges + 2 * e + 1] = s;
            any |= s > 0.0f;
        }
        if (!any) child.edgeSharpness.clear();
    }
    if (!parent.vertexSharpness.empty()) {
        child.vertexSharpness.assign(child.vertexCount, 0.0f);
        bool any = false;
        for (std::uint32_t v = 0; v < parent.vertexCount; ++v) {
            const float s = decrementSharpness(parent.vertexSharpness[v]);
            child.vertexSharpness[v] = s;
            any |= s > 0.0f;
        }
        if (!any) child.vertexSharpness.clear();
    }
}

void gatherSharpVertexData(const RefinementLevel& level, const Point3* points, SharpVertexData& data) {
    const std::size_t n = level.vertexCount;
    data.sharpCount.assign(n, 0);
    data.childSharpCount.assign(n, 0);
    data.transitionCount.assign(n, 0);
    data.sharpSum.assign(n, Point3{});
    data.childSharpSum.assign(n, Point3{});
    data.transitionSum.assign(n, 0.0f);
    if (level.edgeSharpness.empty()) return;
    const auto add = [](Point3& sum, const Point3& p) { sum.x += p.x; sum.y += p.y; sum.z += p.z; };
    for (std::size_t e = 0; e < level.edgeCount(); ++e) {
        const float s = level.edgeSharpness[e];
        if (s <= 0.0f) continue;
        const std::uint32_t ends[2] = {level.edgeVerts[2 * e], level.edgeVerts[2 * e + 1]};
        for (int k = 0; k < 2; ++k) {
            const std::uint32_t v = ends[k];
            const Point3& other = points[ends[1 - k]];
            data.sharpCount[v] = std::uint8_t(std::min(255, data.sharpCount[v] + 1));
            add(data.sharpSum[v], other);
            if (s > 1.0f) {
                data.childSharpCount[v] = std::uint8_t(std::min(255, data.childSharpCount[v] + 1));
                add(data.childSharpSum[v], other);
            } else {
                data.transitionSum[v] += s;
                data.transitionCount[v] = std::uint8_t(std::min(255, data.transitionCount[v] + 1));
            }
        }
    }
}

namespace {

enum class VertexRule { Smooth, Crease, Corner };  // Sdc's Dart refines as Smooth

VertexRule vertexRule(float vertexSharpness, int sharpEdges) {
    if (vertexSharpness > 0.0f || sharpEdges > 2) return VertexRule::Corner;
    return sharpEdges == 2 ? VertexRule::Crease : VertexRule::Smooth;
}

Point3 creasePoint(const Point3& p, const Point3& endSum) {
    return {0.75 * p.x + 0.125 * endSum.x, 0.75 * p.y + 0.125 * endSum.y, 0.75 * p.z + 0.125 * endSum.z};
}

}  // namespace

Point3 sharpVertexPoint(const RefinementLevel& level, const SharpVertexData& data, const Point3* points, std::uint32_t v,
                        const Point3& smooth) {
    // Sdc::Scheme::ComputeVertexVertexMask: the parent's rule, and where the child's differs
    // (a semi-sharp feature decaying this level) the two masks blended by the mean sharpness of
    // the transitional features, clamped to 1 (Sdc::Crease::ComputeFractionalWeightAtVertex).
    const float vs = level.vertexSharpness.empty() ? 0.0f : level.vertexSharpness[v];
    const VertexRule parentRule = vertexRule(vs, data.sharpCount[v]);
    if (parentRule == VertexRule::Smooth) return smooth;
    const Point3 parentPoint = parentRule == VertexRule::Crease ? creasePoint(points[v], data.sharpSum[v]) : points[v];
    const float childVs = decrementSharpness(vs);
    const VertexRule childRule = vertexRule(childVs, data.childSharpCount[v]);
    if (childRule == parentRule) return parentPoint;
    const Point3 childPoint = childRule == VertexRule::Smooth ? smooth
                              : childRule == VertexRule::Crease ? creasePoint(points[v], data.childSharpSum[v])
                                                                : points[v];
    float sum = 0.0f;
    int count = 0;
    if (vs > 0.0f && childVs <= 0.0f) {
        sum = vs;
        count = 1;
    }
    sum += data.transitionSum[v];
    count += data.transitionCount[v];
    const double pw = count ? std::min(1.0f, sum / float(count)) : 0.0;
    const double cw = 1.0 - pw;
    return {pw * parentPoint.x + cw * childPoint.x, pw * parentPoint.y + cw * childPoint.y, pw * parentPoint.z + cw * childPoint.z};
}

std::size_t childVertexCount(const RefinementLevel& level, RefineScheme scheme) {
    return level.vertexCount + level.edgeCount() + (scheme == RefineScheme::CatmullClark ? level.faceCount() : 0);
}

Result<PolygonMesh> refineUniformly(RefinementLevel level, std::vector<Point3> points, RefineScheme scheme, int levels,
                                    const SubdivisionOptions& options, RefinementLevel* last) {
    RefinementLevel child;
    std::vector<Point3> next;
    std::vector<std::uint32_t> valence;
    for (int k = 0; k < levels; ++k) {
        const bool full = k + 1 < levels || last;
        next.assign(childVertexCount(level, scheme), Point3{});
        if (scheme == RefineScheme::CatmullClark) {
            catmullClarkPoints(level, points.data(), next.data(), valence);
            catmullClarkChild(level, child, full ? ChildTopology::Full : ChildTopology::FacesOnly);
        } else {
            loopPoints(level, points.data(), next.data(), valence);
            loopChild(level, child, full ? ChildTopology::Full : ChildTopology::FacesOnly);
        }
        std::swap(points, next);
        std::swap(level, child);
        if (options.progress && !options.progress(k + 1, levels)) return Result<PolygonMesh>::failure("cancelled");
    }
    PolygonMesh out;
    out.points = std::move(points);
    const std::size_t faceCount = level.faceCount();
    if (level.faceSize) {
        out.faceStarts.resize(faceCount + 1);
        for (std::size_t f = 0; f <= faceCount; ++f) out.faceStarts[f] = static_cast<std::uint32_t>(f * level.faceSize);
    } else {
        out.faceStarts = level.faceStarts;
    }
    if (last) {
        out.faceVertices = level.faceVerts;
        *last = std::move(level);
    } else {
        out.faceVertices = std::move(level.faceVerts);
    }
    return out;
}

void finishChildEdges(const RefinementLevel& parent, RefinementLevel& child, std::uint32_t interiorEdges, std::uint32_t firstEdgePoint, bool full) {
    if (!full) {
        child.edgeSharpness.clear();
        child.vertexSharpness.clear();
        return;
    }
    const std::uint32_t* ev = parent.edgeVerts.data();
    std::uint32_t* cev = child.edgeVerts.data();
    const auto edgeCount = static_cast<std::uint32_t>(parent.edgeCount());
    for (std::uint32_t e = 0; e < edgeCount; ++e) {
        std::uint32_t* ce = cev + 2 * (std::size_t(interiorEdges) + 2 * e);
        ce[0] = ce[2] = firstEdgePoint + e;  // Vtr's order: the new vertex first
        ce[1] = ev[2 * e];
        ce[3] = ev[2 * e + 1];
    }
    subdivideSharpness(parent, child, interiorEdges);
}

}  // namespace isolab::geom::detail
