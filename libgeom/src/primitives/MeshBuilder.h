#pragma once
// Internal helpers for building TriangleMesh buffers from exact positions and normals.

#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "isolab/geom/Normal3.h"
#include "isolab/geom/Point3.h"
#include "isolab/geom/Primitives.h"
#include "isolab/geom/TriangleMesh.h"

namespace isolab::geom::detail {

/// Triangles of the polygon @p loop (counter-clockwise) by a method of course notes Figure 16,
/// appended to @p out; CentreVertex fans from @p centre.
void appendPolygonTriangles(std::span<const std::uint32_t> loop, PolygonSplit split, std::uint32_t centre,
                            std::vector<std::array<std::uint32_t, 3>>& out);

class MeshBuilder {
public:
    std::uint32_t vertex(const Point3& p, const Normal3& n) {
        m_mesh.positions.push_back({static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
        const Normal3 u = normalized(n);
        m_mesh.normals.push_back(toFloat(u));
        m_piece.push_back(u);
        return static_cast<std::uint32_t>(m_mesh.positions.size() - 1);
    }
    std::uint32_t vertex(const Point3& p) {
        m_mesh.positions.push_back({static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
        m_piece.push_back(Normal3{0, 0, 0});
        return static_cast<std::uint32_t>(m_mesh.positions.size() - 1);
    }
    /// A triangle whose corners take the exact normal of the piece being built at each vertex (the
    /// vertex's normal, or the last one given to addNormal / setPieceNormal).
    void triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
        m_mesh.triangles.push_back({a, b, c});
        m_corners.push_back({toFloat(m_piece[a]), toFloat(m_piece[b]), toFloat(m_piece[c])});
    }
    /// Adds @p n to the stored normal of @p v and renormalises (crease vertices: sum of the exact
    /// normals of the pieces meeting there); triangles added after this see @p n at @p v.
    void addNormal(std::uint32_t v, const Normal3& n) {
        auto& s = m_mesh.normals[v];
        const Normal3 sum = Normal3{s[0], s[1], s[2]} + normalized(n);
        s = toFloat(normalized(sum));
        m_piece[v] = normalized(n);
    }
    /// The exact normal of the piece being built at @p v (without changing the vertex normal).
    void setPieceNormal(std::uint32_t v, const Normal3& n) { m_piece[v] = normalized(n); }
    /// The normal at corner @p c of triangle @p t, to correct after the fact (the cone apex).
    std::array<float, 3>& cornerNormal(std::size_t t, int c) { return m_corners[t][static_cast<std::size_t>(c)]; }
    /// Splits the polygon @p loop (counter-clockwise seen from the side its normal points to) into
    /// triangles by one of the methods of course notes Figure 16. CentreVertex needs @p centre.
    void polygon(const std::vector<std::uint32_t>& loop, PolygonSplit split, std::uint32_t centre = 0);

    TriangleMesh& mesh() { return m_mesh; }
    /// The mesh; with corner normals only where some corner's exact normal differs from its
    /// vertex normal (a creased surface).
    TriangleMesh take() {
        bool creased = false;
        for (std::size_t t = 0; m_mesh.hasNormals() && t < m_corners.size() && !creased; ++t)
            for (int c = 0; c < 3 && !creased; ++c) {
                const auto& a = m_corners[t][static_cast<std::size_t>(c)];
                const auto& v = m_mesh.normals[m_mesh.triangles[t][static_cast<std::size_t>(c)]];
                creased = std::abs(a[0] - v[0]) + std::abs(a[1] - v[1]) + std::abs(a[2] - v[2]) > 1e-6f;
            }
        if (creased) m_mesh.cornerNormals = std::move(m_corners);
        m_corners.clear();
        m_piece.clear();
        return std::move(m_mesh);
    }

private:
    static std::array<float, 3> toFloat(const Normal3& n) {
        return {static_cast<float>(n.x), static_cast<float>(n.y), static_cast<float>(n.z)};
    }
    TriangleMesh m_mesh;
    std::vector<Normal3> m_piece;  ///< per vertex: the exact normal of the piece being built
    std::vector<std::array<std::array<float, 3>, 3>> m_corners;
};

/// A row of a surface swept from one pole/rim to the other: either a ring of vertices (first index,
/// count) or a single pole vertex.
struct Row {
    std::uint32_t first = 0;
    bool pole = false;
};

/// Triangles between consecutive rows (or poles), counter-clockwise when the ring direction × the row
/// direction points outward. Periodic rings have @p segments vertices and close on themselves; open
/// ones have segments + 1.
void stitchRows(MeshBuilder& b, const std::vector<Row>& rows, int segments, bool periodic = true);

}  // namespace isolab::geom::detail
