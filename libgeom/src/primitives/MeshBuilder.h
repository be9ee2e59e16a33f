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
        m_mesh.normals.push_back({static_cast<float>(u.x), static_cast<float>(u.y), static_cast<float>(u.z)});
        return static_cast<std::uint32_t>(m_mesh.positions.size() - 1);
    }
    std::uint32_t vertex(const Point3& p) {
        m_mesh.positions.push_back({static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
        return static_cast<std::uint32_t>(m_mesh.positions.size() - 1);
    }
    void triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) { m_mesh.triangles.push_back({a, b, c}); }
    /// Adds @p n to the stored normal of @p v and renormalises (crease vertices: sum of the exact
    /// normals of the pieces meeting there).
    void addNormal(std::uint32_t v, const Normal3& n) {
        auto& s = m_mesh.normals[v];
        const Normal3 sum = Normal3{s[0], s[1], s[2]} + normalized(n);
        const Normal3 u = normalized(sum);
        s = {static_cast<float>(u.x), static_cast<float>(u.y), static_cast<float>(u.z)};
    }
    /// Splits the polygon @p loop (counter-clockwise seen from the side its normal points to) into
    /// triangles by one of the methods of course notes Figure 16. CentreVertex needs @p centre.
    void polygon(const std::vector<std::uint32_t>& loop, PolygonSplit split, std::uint32_t centre = 0);

    TriangleMesh& mesh() { return m_mesh; }
    TriangleMesh take() { return std::move(m_mesh); }

private:
    TriangleMesh m_mesh;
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
