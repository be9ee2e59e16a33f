#pragma once
// What Doo-Sabin, butterfly and sqrt(3) share: corner (half-edge) connectivity over the flat
// PolygonMesh arrays, the input check, the exact size check against the memory budget and the
// progress callback. In their own namespace so that they meet no other scheme's helpers.

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "isolab/geom/PolygonMesh.h"
#include "isolab/geom/Result.h"
#include "isolab/geom/Subdivision.h"

namespace isolab::geom::detail::schemes {

inline constexpr std::uint32_t kNoCorner = UINT32_MAX;

/// Corner c of a mesh that passes checkPolygonMesh() is faceVertices[c], the start of the
/// half-edge vertex(c) -> vertex(next(c)). Opposite corners start the reverse half-edge.
class CornerTopology {
public:
    explicit CornerTopology(const PolygonMesh& mesh);

    std::size_t corners() const { return m_mesh->faceVertices.size(); }
    std::uint32_t vertex(std::uint32_t c) const { return m_mesh->faceVertices[c]; }
    std::uint32_t face(std::uint32_t c) const { return m_face[c]; }
    std::uint32_t next(std::uint32_t c) const { return c + 1 == m_mesh->faceStarts[m_face[c] + 1] ? m_mesh->faceStarts[m_face[c]] : c + 1; }
    std::uint32_t prev(std::uint32_t c) const { return c == m_mesh->faceStarts[m_face[c]] ? m_mesh->faceStarts[m_face[c] + 1] - 1 : c - 1; }
    /// The corner starting the reverse half-edge, kNoCorner on a boundary edge.
    std::uint32_t opposite(std::uint32_t c) const { return m_opposite[c]; }
    /// The next corner at vertex(c) counter-clockwise seen from outside (across the edge entering
    /// c), kNoCorner at the end of a boundary fan.
    std::uint32_t rotate(std::uint32_t c) const { return m_opposite[prev(c)]; }
    /// The first corner of the fan of @p v (for a boundary vertex the one whose outgoing edge is on
    /// the boundary), kNoCorner for a vertex no face uses.
    std::uint32_t fanStart(std::uint32_t v) const { return m_fanStart[v]; }
    bool boundaryVertex(std::uint32_t v) const { return m_fanStart[v] != kNoCorner && m_opposite[m_fanStart[v]] == kNoCorner; }
    /// The corners of vertex @p v in fan order.
    std::vector<std::uint32_t> fan(std::uint32_t v) const;
    /// For boundary vertex @p v on the faces' boundary chain w -> v -> y (the faces on its left): w and y.
    std::uint32_t boundaryPrevious(std::uint32_t v) const;
    std::uint32_t boundaryNext(std::uint32_t v) const { return vertex(next(m_fanStart[v])); }

    std::size_t boundaryEdges() const { return m_boundaryEdges; }
    std::size_t boundaryCorners() const { return m_boundaryCorners; }  ///< corners at boundary vertices
    std::size_t interiorVertices() const { return m_interiorVertices; }

private:
    const PolygonMesh* m_mesh;
    std::vector<std::uint32_t> m_face, m_opposite, m_fanStart;
    std::size_t m_boundaryEdges = 0, m_boundaryCorners = 0, m_interiorVertices = 0;
};

/// A level's size: what its PolygonMesh holds.
struct LevelSize {
    std::size_t vertices = 0, faces = 0, corners = 0;
};

/// Checks levels (0 to 12), the mesh (checkPolygonMesh) and, with @p needTriangles, that every
/// face is a triangle ("<scheme> subdivision needs a triangle mesh; face 3 has 4 vertices").
/// Warns (on success) about the options these schemes ignore (creases, corners).
Status checkSchemeInput(const PolygonMesh& mesh, const SubdivisionOptions& options, const std::string& scheme, bool needTriangles);

/// "12.5 MiB".
std::string mebibytes(std::size_t bytes);

/// Fails when the peak of any step (the level read, its corner topology and the level made)
/// exceeds options.memoryBudgetBytes; @p sizes holds the cage and every level.
Status checkMemoryBudget(const std::vector<LevelSize>& sizes, const SubdivisionOptions& options, const std::string& scheme);

/// Calls options.progress after level @p done; false when it asks to cancel.
bool reportProgress(const SubdivisionOptions& options, int done);

/// A scheme's driver: checks the input (checkSchemeInput), asks @p sizes(cage topology) for the
/// exact LevelSize of the cage and of every level (a failure refuses the mesh), checks them against
/// the memory budget before refining, then runs options.levels steps of @p step(level mesh, its
/// topology, level index) with progress (cancelling fails with "cancelled"). The result carries the
/// input check's warnings.
template <class Sizes, class Step>
Result<PolygonMesh> refineScheme(const PolygonMesh& mesh, const SubdivisionOptions& options, const std::string& scheme,
                                 bool needTriangles, Sizes sizes, Step step) {
    using R = Result<PolygonMesh>;
    const Status input = checkSchemeInput(mesh, options, scheme, needTriangles);
    if (!input) return R::failureFrom(input);
    {
        const Result<std::vector<LevelSize>> levels = sizes(CornerTopology(mesh));
        if (!levels) return R::failureFrom(levels);
        const Status budget = checkMemoryBudget(*levels, options, scheme);
        if (!budget) return R::failureFrom(budget);
    }
    PolygonMesh current = mesh;
    for (int level = 0; level < options.levels; ++level) {
        const CornerTopology topo(current);
        current = step(current, topo, level);
        if (!reportProgress(options, level + 1)) return R::failure("cancelled");
    }
    return R(std::move(current), input.diagnostics());
}

/// The affine combination base + sum w_i (p_i - base) of a stencil (origin-independent).
struct Stencil {
    Point3 base;
    Vector3 offset;
    void add(const Point3& p, double w) { offset += (p - base) * w; }
    Point3 point() const { return base + offset; }
};

}  // namespace isolab::geom::detail::schemes
