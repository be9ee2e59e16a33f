#pragma once
// Control cages with known topology for the subdivision tests: the unit cube (quads), the
// octahedron and tetrahedron (triangles), an open quad grid (boundaries), and broken meshes.

#include <cstdint>

#include "isolab/geom/PolygonMesh.h"

namespace isolab::geom::test {

/// Cube [-1, 1]^3, six outward quads, 8 vertices of valence 3 (extraordinary for Catmull-Clark).
inline PolygonMesh cubeCage() {
    PolygonMesh m;
    for (int i = 0; i < 8; ++i) m.points.emplace_back(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1);
    m.addFace({0, 2, 3, 1});  // z = -1
    m.addFace({4, 5, 7, 6});  // z = +1
    m.addFace({0, 1, 5, 4});  // y = -1
    m.addFace({2, 6, 7, 3});  // y = +1
    m.addFace({0, 4, 6, 2});  // x = -1
    m.addFace({1, 3, 7, 5});  // x = +1
    return m;
}

/// Octahedron of radius 1, eight outward triangles, vertices of valence 4.
inline PolygonMesh octahedronCage() {
    PolygonMesh m;
    m.points = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    m.addFace({0, 2, 4});
    m.addFace({2, 1, 4});
    m.addFace({1, 3, 4});
    m.addFace({3, 0, 4});
    m.addFace({2, 0, 5});
    m.addFace({1, 2, 5});
    m.addFace({3, 1, 5});
    m.addFace({0, 3, 5});
    return m;
}

/// An open n x n grid of unit quads in z = 0, normals +z: boundary edges and corners.
inline PolygonMesh gridCage(int n = 3) {
    PolygonMesh m;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) m.points.emplace_back(i, j, 0);
    const auto id = [n](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) m.addFace({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
    return m;
}

/// A unit quad with two triangles on its edge 0-1, one each side: that edge has three faces
/// (non-manifold).
inline PolygonMesh threeFacesOnEdge() {
    auto m = gridCage(1);
    m.points.emplace_back(0.5, 0.5, 1);
    m.points.emplace_back(0.5, -0.5, 1);
    m.addFace({1, 0, 4});
    m.addFace({0, 1, 5});
    return m;
}

}  // namespace isolab::geom::test
