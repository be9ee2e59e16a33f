// Feature-adaptive Catmull-Clark (subdivideAdaptive): selective refinement in the manner of
// Niessner, Loop, Meyer and DeRose, "Feature-Adaptive GPU Rendering of Catmull-Clark Subdivision
// Surfaces" (ACM TOG 31(1), 2012) and OpenSubdiv's sparse Vtr refinement, but emitting one
// conforming polygon mesh instead of patches.
//
// Level r = regularLevels is refined uniformly (refineUniformly). Then, at each level k < levels:
//  - F_k, the irregular faces: not quads, or with an irregular vertex: valence (edge count) other
//    than 4, an incident edge of sharpness > 0 (boundary edges are infinitely sharp) or a vertex
//    sharpness > 0 (a corner);
//  - R_k = N(F_k), the faces refined: F_k and every face sharing a vertex with it;
//  - the masks of a face's child vertices read every face around its corners, so the support
//    S_k = N(R_k) is cut out as a level of its own and refined with the uniform kernels
//    (catmullClarkPoints, catmullClarkChild); only the children of R_k are kept: level k + 1.
// The support is always there: for any set Y of faces N(N(children(Y))) lies in children(N(Y)),
// and irregular faces are children of irregular faces (a vertex child keeps its valence, and
// sharpness only decays; an edge child is irregular only on a sharp edge, a face child only in a
// non-quad), so N(R_{k+1}) = N(N(F_{k+1})) lies in children(N(F_k)) = level k + 1. Every kept
// vertex is therefore computed from its complete neighbourhood, with the same masks, sharpness and
// even summation order as uniform refinement (cutting out keeps the relative order of vertices,
// edges and faces), so its position is uniform refinement's at that level.
//
// The faces of level k outside R_k are output (leaves). A vertex keeps one output index across
// levels (its vertex children inherit it) and takes the position of the deepest level that has
// it; a leaf beside refined faces gets the edge children of their shared edges (recursively)
// inserted in its sides: an n-gon, so the mesh is watertight without T-junctions. Such a face
// starts at an inserted vertex, so that a fan from its first vertex (triangulatePolygonMesh) makes
// the usual transition triangles and no sliver along the split side.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <numeric>
#include <string>
#include <unordered_map>
#include <vector>

#include "RefinementTopology.h"
#include "SchemeSupport.h"
#include "Schemes.h"

namespace isolab::geom::detail {

namespace {

constexpr std::uint32_t kNone = UINT32_MAX;

/// A subset of one level's faces as a level of its own (vertices, edges and faces in their
/// original relative order), and where its elements came from.
struct Cut {
    RefinementLevel level;
    std::vector<std::uint32_t> vertexFrom;  ///< local vertex -> source vertex
    std::vector<std::uint32_t> faceFrom;    ///< local face -> source face
    std::vector<std::uint32_t> edgeTo;      ///< source edge -> local edge, kNone where not kept
};

Cut cutFaces(const RefinementLevel& source, const std::vector<std::uint8_t>& keep) {
    Cut cut;
    const std::size_t faceCount = source.faceCount();
    std::vector<std::uint32_t> vertexTo(source.vertexCount, kNone);
    cut.edgeTo.assign(source.edgeCount(), kNone);
    for (std::size_t f = 0; f < faceCount; ++f) {
        if (!keep[f]) continue;
        for (std::uint32_t c = source.faceBegin(f); c < source.faceEnd(f); ++c) {
            vertexTo[source.faceVerts[c]] = 0;
            cut.edgeTo[source.faceEdges[c]] = 0;
        }
    }
    for (std::uint32_t v = 0; v < source.vertexCount; ++v)
        if (vertexTo[v] != kNone) {
            vertexTo[v] = static_cast<std::uint32_t>(cut.vertexFrom.size());
            cut.vertexFrom.push_back(v);
        }
    RefinementLevel& level = cut.level;
    level.vertexCount = static_cast<std::uint32_t>(cut.vertexFrom.size());
    level.faceSize = source.faceSize;
    if (!level.faceSize) level.faceStarts.assign(1, 0);
    std::uint32_t edges = 0;
    for (std::size_t e = 0; e < cut.edgeTo.size(); ++e) {
        if (cut.edgeTo[e] == kNone) continue;
        cut.edgeTo[e] = edges++;
        level.edgeVerts.push_back(vertexTo[source.edgeVerts[2 * e]]);
        level.edgeVerts.push_back(vertexTo[source.edgeVerts[2 * e + 1]]);
        if (!source.edgeSharpness.empty()) level.edgeSharpness.push_back(source.edgeSharpness[e]);
    }
    for (std::size_t f = 0; f < faceCount; ++f) {
        if (!keep[f]) continue;
        cut.faceFrom.push_back(static_cast<std::uint32_t>(f));
        for (std::uint32_t c = source.faceBegin(f); c < source.faceEnd(f); ++c) {
            level.faceVerts.push_back(vertexTo[source.faceVerts[c]]);
            level.faceEdges.push_back(cut.edgeTo[source.faceEdges[c]]);
        }
        if (!level.faceSize) level.faceStarts.push_back(static_cast<std::uint32_t>(level.faceVerts.size()));
    }
    if (!source.vertexSharpness.empty())
        for (const std::uint32_t v : cut.vertexFrom) level.vertexSharpness.push_back(source.vertexSharpness[v]);
    return cut;
}

/// F_k: which of the @p candidate faces of @p level are irregular (see the file comment). A
/// candidate's vertices must have all their faces in @p level, for their valence to be right.
std::vector<std::uint8_t> irregularFaces(const RefinementLevel& level, const std::vector<std::uint8_t>& candidate) {
    std::vector<std::uint32_t> valence(level.vertexCount, 0);
    std::vector<std::uint8_t> sharp(level.vertexCount, 0);
    for (std::size_t e = 0; e < level.edgeCount(); ++e) {
        const std::uint32_t a = level.edgeVerts[2 * e], b = level.edgeVerts[2 * e + 1];
        ++valence[a];
        ++valence[b];
        if (!level.edgeSharpness.empty() && level.edgeSharpness[e] > 0.0f) sharp[a] = sharp[b] = 1;
    }
    for (std::size_t v = 0; v < level.vertexSharpness.size(); ++v) sharp[v] |= level.vertexSharpness[v] > 0.0f;
    std::vector<std::uint8_t> irregular(level.faceCount(), 0);
    for (std::size_t f = 0; f < irregular.size(); ++f) {
        if (!candidate[f]) continue;
        bool is = level.faceEnd(f) - level.faceBegin(f) != 4;
        for (std::uint32_t c = level.faceBegin(f); c < level.faceEnd(f) && !is; ++c) {
            const std::uint32_t v = level.faceVerts[c];
            is = valence[v] != 4 || sharp[v];
        }
        irregular[f] = is;
    }
    return irregular;
}

/// N(faces): the faces of @p level that share a vertex with one of @p faces.
std::vector<std::uint8_t> vertexRing(const RefinementLevel& level, const std::vector<std::uint8_t>& faces) {
    const std::size_t faceCount = level.faceCount();
    std::vector<std::uint8_t> touched(level.vertexCount, 0), ring(faceCount, 0);
    for (std::size_t f = 0; f < faceCount; ++f)
        if (faces[f])
            for (std::uint32_t c = level.faceBegin(f); c < level.faceEnd(f); ++c) touched[level.faceVerts[c]] = 1;
    for (std::size_t f = 0; f < faceCount; ++f)
        for (std::uint32_t c = level.faceBegin(f); c < level.faceEnd(f) && !ring[f]; ++c) ring[f] = touched[level.faceVerts[c]];
    return ring;
}

/// The faces of one level that the hierarchy holds, with their vertices' positions and output
/// indices, and which of them may be irregular (the children of irregular faces).
struct HeldLevel {
    RefinementLevel topology;
    std::vector<Point3> points;
    std::vector<std::uint32_t> ids;
    std::vector<std::uint8_t> candidate;
};

/// Leaf faces as lists of output vertex indices.
struct Leaves {
    std::vector<std::uint32_t> starts{0}, corners;
    void add(const HeldLevel& level, std::size_t f) {
        for (std::uint32_t c = level.topology.faceBegin(f); c < level.topology.faceEnd(f); ++c)
            corners.push_back(level.ids[level.topology.faceVerts[c]]);
        starts.push_back(static_cast<std::uint32_t>(corners.size()));
    }
};

std::uint64_t edgeKey(std::uint32_t a, std::uint32_t b) {
    return (std::uint64_t{std::min(a, b)} << 32) | std::max(a, b);
}

/// Bytes of a level of @p vertices, @p corners and @p edges with positions, output indices and
/// flags (the working-set part of the estimate).
double levelBytes(double vertices, double corners, double edges) {
    return vertices * (sizeof(Point3) + 2 * sizeof(std::uint32_t)) + corners * 2 * sizeof(std::uint32_t) + edges * 3 * sizeof(std::uint32_t);
}

/// The output: every leaf with the edge children of its split sides inserted, starting at an
/// inserted vertex where it has one.
PolygonMesh assemble(std::vector<Point3> positions, const Leaves& leaves, const std::unordered_map<std::uint64_t, std::uint32_t>& splits) {
    PolygonMesh out;
    out.points = std::move(positions);
    out.faceVertices.reserve(leaves.corners.size() + splits.size());
    out.faceStarts.reserve(leaves.starts.size());
    std::vector<std::uint32_t> face;
    std::size_t firstInserted = 0;
    const auto side = [&](const auto& self, std::uint32_t a, std::uint32_t b) -> void {
        const auto it = splits.find(edgeKey(a, b));
        if (it == splits.end()) return;
        self(self, a, it->second);
        if (firstInserted == kNone) firstInserted = face.size();
        face.push_back(it->second);
        self(self, it->second, b);
    };
    for (std::size_t f = 0; f + 1 < leaves.starts.size(); ++f) {
        face.clear();
        firstInserted = kNone;
        const std::uint32_t b = leaves.starts[f], e = leaves.starts[f + 1];
        for (std::uint32_t c = b; c < e; ++c) {
            face.push_back(leaves.corners[c]);
            side(side, leaves.corners[c], leaves.corners[c + 1 == e ? b : c + 1]);
        }
        if (firstInserted != kNone) std::rotate(face.begin(), face.begin() + std::ptrdiff_t(firstInserted), face.end());
        out.addFace(face);
    }
    return out;
}

}  // namespace

Result<PolygonMesh> catmullClarkAdaptiveRefine(const PolygonMesh& mesh, const SubdivisionOptions& options, int regularLevels,
                                               std::size_t budgetBytes) {
    using R = Result<PolygonMesh>;
    const int levels = options.levels;
    auto base = buildBaseLevel(mesh, options);
    if (!base) return R::failureFrom(base);
    SubdivisionOptions uniform;
    if (options.progress) uniform.progress = [&](int done, int) { return options.progress(done, levels); };
    HeldLevel held;
    auto regular = refineUniformly(std::move(*base), mesh.points, RefineScheme::CatmullClark, regularLevels, uniform, &held.topology);
    if (!regular) return regular;
    std::vector<Point3> positions = std::move(regular->points);  // by output index; deeper levels overwrite
    held.points = positions;
    held.ids.resize(positions.size());
    std::iota(held.ids.begin(), held.ids.end(), 0u);
    held.candidate.assign(held.topology.faceCount(), 1);

    Leaves leaves;
    std::unordered_map<std::uint64_t, std::uint32_t> splits;  // a leaf's side (output indices) -> its edge child
    std::vector<std::uint32_t> valence, refinedAtEdge;
    bool refinedToTheEnd = true;
    for (int k = regularLevels; k < levels; ++k) {
        const RefinementLevel& level = held.topology;
        const std::vector<std::uint8_t> irregular = irregularFaces(level, held.candidate);
        const std::vector<std::uint8_t> refined = vertexRing(level, irregular);
        for (std::size_t f = 0; f < refined.size(); ++f)
            if (!refined[f]) leaves.add(held, f);
        if (std::find(refined.begin(), refined.end(), 1) == refined.end()) {
            refinedToTheEnd = false;  // all regular: every face of this level is a leaf
            for (int done = k + 1; done <= levels; ++done)
                if (options.progress && !options.progress(done, levels)) return R::failure("cancelled");
            break;
        }
        const Cut support = cutFaces(level, vertexRing(level, refined));
        const RefinementLevel& cut = support.level;
        const std::size_t childVertices = childVertexCount(cut, RefineScheme::CatmullClark);
        if (budgetBytes) {
            // Held: the output so far and this level; made: the support, its child and the kept part.
            const double childCorners = 4.0 * double(cut.cornerCount()), childEdges = 2.0 * double(cut.edgeCount()) + double(cut.cornerCount());
            const double bytes = double(positions.size()) * sizeof(Point3) + double(leaves.corners.size() + leaves.starts.size()) * sizeof(std::uint32_t) +
                                 double(splits.size()) * 4 * sizeof(std::uint64_t) +
                                 levelBytes(double(level.vertexCount), double(level.cornerCount()), double(level.edgeCount())) +
                                 levelBytes(double(cut.vertexCount), double(cut.cornerCount()), double(cut.edgeCount())) +
                                 2 * levelBytes(double(childVertices), childCorners, childEdges);
            if (bytes > double(budgetBytes))
                return R::failure("catmull-clark adaptive subdivision to level " + std::to_string(k + 1) + " needs an estimated " +
                                  schemes::mebibytes(std::size_t(bytes)) + ", over the memory budget of " + schemes::mebibytes(budgetBytes));
        }
        if (double(positions.size()) + double(childVertices) >= double(std::numeric_limits<std::uint32_t>::max()))
            return R::failure("adaptive subdivision to level " + std::to_string(k + 1) + " would make more vertices than 32-bit indices hold");

        std::vector<Point3> cutPoints(cut.vertexCount);
        for (std::uint32_t v = 0; v < cut.vertexCount; ++v) cutPoints[v] = held.points[support.vertexFrom[v]];
        std::vector<Point3> childPoints(childVertices, Point3{});
        catmullClarkPoints(cut, cutPoints.data(), childPoints.data(), valence);
        RefinementLevel child;
        catmullClarkChild(cut, child, ChildTopology::Full);

        // Keep the children of R_k (child face c is the child of cut corner c); the children of
        // irregular faces are the next level's candidates.
        std::vector<std::uint8_t> keep(child.faceCount(), 0), childCandidate(child.faceCount(), 0);
        for (std::size_t f = 0; f < cut.faceCount(); ++f) {
            const std::uint32_t from = support.faceFrom[f];
            for (std::uint32_t c = cut.faceBegin(f); c < cut.faceEnd(f); ++c) {
                keep[c] = refined[from];
                childCandidate[c] = irregular[from];
            }
        }
        Cut kept = cutFaces(child, keep);
        HeldLevel next;
        next.topology = std::move(kept.level);
        next.points.resize(next.topology.vertexCount);
        next.ids.resize(next.topology.vertexCount);
        std::vector<std::uint32_t> childId(childVertices, kNone);
        for (std::uint32_t v = 0; v < next.topology.vertexCount; ++v) {
            const std::uint32_t from = kept.vertexFrom[v];
            std::uint32_t id;
            if (from < cut.vertexCount) {  // a vertex child keeps its vertex's output index
                id = held.ids[support.vertexFrom[from]];
                positions[id] = childPoints[from];
            } else {
                id = static_cast<std::uint32_t>(positions.size());
                positions.push_back(childPoints[from]);
            }
            next.points[v] = childPoints[from];
            next.ids[v] = childId[from] = id;
        }
        next.candidate.resize(next.topology.faceCount());
        for (std::size_t f = 0; f < next.candidate.size(); ++f) next.candidate[f] = childCandidate[kept.faceFrom[f]];

        // The edges of R_k with a leaf (or nothing) on the other side are split for that leaf.
        refinedAtEdge.assign(level.edgeCount(), 0);
        for (std::size_t f = 0; f < refined.size(); ++f)
            if (refined[f])
                for (std::uint32_t c = level.faceBegin(f); c < level.faceEnd(f); ++c) ++refinedAtEdge[level.faceEdges[c]];
        const std::uint32_t edgeChild0 = cut.vertexCount + static_cast<std::uint32_t>(cut.faceCount());
        for (std::size_t e = 0; e < refinedAtEdge.size(); ++e)
            if (refinedAtEdge[e] == 1)
                splits.emplace(edgeKey(held.ids[level.edgeVerts[2 * e]], held.ids[level.edgeVerts[2 * e + 1]]), childId[edgeChild0 + support.edgeTo[e]]);

        held = std::move(next);
        if (options.progress && !options.progress(k + 1, levels)) return R::failure("cancelled");
    }
    if (refinedToTheEnd)
        for (std::size_t f = 0; f < held.topology.faceCount(); ++f) leaves.add(held, f);
    held = {};
    return assemble(std::move(positions), leaves, splits);
}

}  // namespace isolab::geom::detail
