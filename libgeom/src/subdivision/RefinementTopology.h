#pragma once
// Private to libgeom/src/subdivision: the compact refinement topology Catmull-Clark and Loop share,
// in the manner of OpenSubdiv's Vtr::Level. One level is flat arrays only: face-vertices and
// face-edges (corner j of a face owns the edge from its vertex j to j + 1), edge-vertices, and the
// edge and vertex sharpness (float, as Sdc keeps it, so semi-sharp blends agree with OpenSubdiv to
// the last bit). Vertex-edge and vertex-face incidence are never stored: the position kernels
// scatter over faces and edges instead, which is what the vertex masks need (sums, counts).
//
// Child levels are not rebuilt from their faces: their face-vertices, face-edges, edge-vertices
// and sharpness follow from the parent's numbering (vertex children first, then face children for
// Catmull-Clark, then edge children; child faces in parent corner order), as in Vtr's
// QuadRefinement and TriRefinement.

#include <cstdint>
#include <vector>

#include "isolab/geom/PolygonMesh.h"
#include "isolab/geom/Result.h"
#include "isolab/geom/Subdivision.h"

namespace isolab::geom::detail {

/// Sdc::Crease::SHARPNESS_INFINITE: boundary edges and sharp creases carry it.
inline constexpr float kInfiniteSharpness = 10.0f;

/// Sdc's uniform crease method: one less per level, infinite stays, at most 1 becomes smooth.
inline float decrementSharpness(float s) {
    if (s <= 0.0f) return 0.0f;
    if (s >= kInfiniteSharpness) return kInfiniteSharpness;
    return s > 1.0f ? s - 1.0f : 0.0f;
}

struct RefinementLevel {
    std::uint32_t vertexCount = 0;
    /// 3 or 4 when every face has that size (faceStarts is then empty); 0 for mixed faces.
    std::uint32_t faceSize = 0;
    std::vector<std::uint32_t> faceStarts;  ///< #F + 1 offsets, mixed faces only
    std::vector<std::uint32_t> faceVerts;   ///< per corner
    std::vector<std::uint32_t> faceEdges;   ///< per corner: the edge from corner j to corner j + 1
    std::vector<std::uint32_t> edgeVerts;   ///< 2 per edge
    std::vector<float> edgeSharpness;       ///< per edge; empty: every edge smooth
    std::vector<float> vertexSharpness;     ///< per vertex; empty: every vertex smooth

    std::size_t cornerCount() const { return faceVerts.size(); }
    std::size_t faceCount() const { return faceSize ? faceVerts.size() / faceSize : faceStarts.size() - 1; }
    std::size_t edgeCount() const { return edgeVerts.size() / 2; }
    std::uint32_t faceBegin(std::size_t f) const { return faceSize ? std::uint32_t(f * faceSize) : faceStarts[f]; }
    std::uint32_t faceEnd(std::size_t f) const { return faceSize ? std::uint32_t((f + 1) * faceSize) : faceStarts[f + 1]; }
};

/// The cage as a level: edges numbered in order of first use by the faces, boundary edges
/// infinitely sharp, the creases and corners of @p options applied (EdgeAndCorner: boundary
/// vertices with one face become infinitely sharp corners). @p mesh must have passed
/// checkPolygonMesh(). Fails naming a crease whose edge does not exist, a corner out of range or
/// a negative or NaN sharpness.
Result<RefinementLevel> buildBaseLevel(const PolygonMesh& mesh, const SubdivisionOptions& options);

/// Whether the child level of @p parent is needed in full (another level follows) or only its
/// face-vertices (the last level, written straight into the output).
enum class ChildTopology { Full, FacesOnly };

/// Catmull-Clark child: vertex children [0, V), face children [V, V + F), edge children
/// [V + F, V + F + E); one quad per parent corner.
void catmullClarkChild(const RefinementLevel& parent, RefinementLevel& child, ChildTopology what);
/// Loop child: vertex children [0, V), edge children [V, V + E); four triangles per parent
/// triangle (the corners' in order, then the middle one).
void loopChild(const RefinementLevel& parent, RefinementLevel& child, ChildTopology what);

/// The child sharpness of @p parent's edges and vertices under the uniform crease method, for a
/// child whose vertex children come first and whose first @p interiorEdges edges are interior to
/// parent faces (smooth) followed by two children per parent edge.
void subdivideSharpness(const RefinementLevel& parent, RefinementLevel& child, std::size_t interiorEdges);
/// The child edges that halve each parent edge (after the @p interiorEdges edges inside faces; edge e's
/// point is vertex @p firstEdgePoint + e, first in both halves as in Vtr), then the child's
/// sharpness; a last level (@p full false) keeps no edges or sharpness.
void finishChildEdges(const RefinementLevel& parent, RefinementLevel& child, std::uint32_t interiorEdges, std::uint32_t firstEdgePoint, bool full);

/// What the vertex rules (Sdc Smooth/Dart, Crease, Corner, with the transition blend) need
/// about the sharp edges at each vertex, gathered by one pass over the edges.
struct SharpVertexData {
    std::vector<std::uint8_t> sharpCount, childSharpCount, transitionCount;
    std::vector<Point3> sharpSum, childSharpSum;  ///< sums of the far ends (coordinates only)
    std::vector<float> transitionSum;
};
void gatherSharpVertexData(const RefinementLevel& level, const Point3* points, SharpVertexData& data);

/// The vertex point of vertex @p v given its smooth-rule position: applies Sdc's rule
/// determination from parent and child sharpness and blends transitional vertices.
Point3 sharpVertexPoint(const RefinementLevel& level, const SharpVertexData& data, const Point3* points, std::uint32_t v,
                        const Point3& smooth);

inline void accumulate(Point3& sum, const Point3& p) {
    sum.x += p.x;
    sum.y += p.y;
    sum.z += p.z;
}

/// The edge points of @p level into @p edgeOut, each holding the sum of its opposite (Loop) or
/// face (Catmull-Clark) points on entry: smooth edges take vertexWeight (v0 + v1) + faceWeight
/// (that sum), sharp ones the midpoint, semi-sharp ones (0 < s < 1) the blend of the two (Sdc's
/// crease-to-smooth transition). On the way each vertex gathers the sum of its edge neighbours
/// in @p vertexOut and its valence in @p valence (which it sizes). Inline: the hot loop of both.
inline void edgePointsAndNeighbours(const RefinementLevel& level, const Point3* points, Point3* vertexOut, Point3* edgeOut,
                                    std::vector<std::uint32_t>& valence, double vertexWeight, double faceWeight) {
    valence.assign(level.vertexCount, 0);
    const std::uint32_t* ev = level.edgeVerts.data();
    const float* sharpness = level.edgeSharpness.empty() ? nullptr : level.edgeSharpness.data();
    const std::size_t edgeCount = level.edgeCount();
    for (std::size_t e = 0; e < edgeCount; ++e) {
        const std::uint32_t a = ev[2 * e], b = ev[2 * e + 1];
        const Point3 pa = points[a], pb = points[b];
        accumulate(vertexOut[a], pb);
        accumulate(vertexOut[b], pa);
        ++valence[a];
        ++valence[b];
        Point3& q = edgeOut[e];
        const float s = sharpness ? sharpness[e] : 0.0f;
        double vw = vertexWeight, fw = faceWeight;
        if (s >= 1.0f) {
            vw = 0.5;
            fw = 0.0;
        } else if (s > 0.0f) {
            vw = s * 0.5 + (1.0 - s) * vertexWeight;
            fw = (1.0 - s) * faceWeight;
        }
        q = {vw * (pa.x + pb.x) + fw * q.x, vw * (pa.y + pb.y) + fw * q.y, vw * (pa.z + pb.z) + fw * q.z};
    }
}

enum class RefineScheme { CatmullClark, Loop };

/// Position kernels: @p out holds the child level's vertices (zeroed by the caller), written as
/// face points, edge points and vertex points from the parent's @p points. @p valence is scratch.
void catmullClarkPoints(const RefinementLevel& level, const Point3* points, Point3* out, std::vector<std::uint32_t>& valence);
void loopPoints(const RefinementLevel& level, const Point3* points, Point3* out, std::vector<std::uint32_t>& valence);

/// Vertices of the child of @p level under @p scheme.
std::size_t childVertexCount(const RefinementLevel& level, RefineScheme scheme);

/// @p levels uniform steps of @p scheme from @p base with positions @p points, reporting progress
/// after each (options.progress; false fails with "cancelled"). The last level is built as
/// face-vertices only, straight into the result. With @p keepLast the last level's full topology
/// is returned in @p last as well (the limit masks need it).
Result<PolygonMesh> refineUniformly(RefinementLevel base, std::vector<Point3> points, RefineScheme scheme, int levels,
                                    const SubdivisionOptions& options, RefinementLevel* last = nullptr);

}  // namespace isolab::geom::detail
