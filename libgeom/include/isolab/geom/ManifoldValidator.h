#pragma once
/// @file ManifoldValidator.h
/// @brief Checks that a polygon mesh represents a manifold surface (course notes exercise 2.3.2),
/// with a report naming the offending vertices and faces.
///
/// The definitions checked: (a) a vertex belongs to at least two edges; (b) a vertex is a vertex of
/// at least one polygon; (c) an edge has exactly two (distinct) end points; (d) an edge is an edge of
/// one or two polygons; (e) a polygon has at least three vertices; (f) a polygon has at least three
/// (distinct) edges. Beyond the exercise's list, which admits two surfaces touching at a vertex, also:
/// (g) the polygons round each vertex form a single fan (a disc, or a half-disc on the boundary),
/// and (h) two polygons sharing an edge traverse it in opposite directions (consistent orientation).

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "isolab/geom/Mesh.h"
#include "isolab/geom/TriangleMesh.h"

namespace isolab::geom {

enum class ManifoldRule {
    VertexOnTwoEdges,      ///< (a)
    VertexInPolygon,       ///< (b): isolated vertex
    EdgeHasTwoEndPoints,   ///< (c): a polygon repeats a vertex consecutively, or an index is invalid
    EdgeInOneOrTwoPolygons,///< (d)
    PolygonHasThreeVertices,  ///< (e), (f)
    VertexFanIsDisc,       ///< (g)
    ConsistentOrientation, ///< (h)
};

struct ManifoldIssue {
    static constexpr std::uint32_t kNone = 0xffffffffu;
    ManifoldRule rule;
    std::uint32_t vertex = kNone;  ///< offending vertex index, when the rule is about a vertex or edge
    std::uint32_t face = kNone;    ///< offending polygon index, when about a polygon or edge
    std::string message;
};

struct ManifoldReport {
    std::vector<ManifoldIssue> issues;  ///< in the order found, at most kMaxIssues
    std::size_t issueCount = 0;         ///< all issues, also those not listed
    std::size_t boundaryEdges = 0;      ///< edges of exactly one polygon
    static constexpr std::size_t kMaxIssues = 1000;

    bool manifold() const { return issueCount == 0; }
    /// Manifold and without boundary (every edge in two polygons).
    bool closed() const { return manifold() && boundaryEdges == 0; }
    bool violates(ManifoldRule rule) const;
    /// The first few issues as lines of text.
    std::string summary(std::size_t maxLines = 10) const;
};

/// Validates polygons given as vertex index lists over @p vertexCount vertices.
ManifoldReport validateManifold(std::size_t vertexCount, std::span<const std::vector<std::uint32_t>> polygons);
ManifoldReport validateManifold(const TriangleMesh& mesh);
/// The half-edge mesh (deleted elements skipped, indices are handle indices).
ManifoldReport validateManifold(const Mesh& mesh);

}  // namespace isolab::geom
