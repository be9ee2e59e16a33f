#pragma once
// More cages for the subdivision tests (SubdivisionMeshes.h has the cube, octahedron and grid):
// extraordinary vertices, n-gons, mixed faces, triangle meshes with boundaries, slightly
// perturbed so that no two refined vertices coincide by symmetry.

#include <cmath>
#include <cstdint>
#include <numbers>

#include "isolab/geom/PolygonMesh.h"

namespace isolab::geom::test {

/// A deterministic small offset (up to 0.05) of each coordinate, so cages are not symmetric.
inline PolygonMesh jiggled(PolygonMesh m, double amount = 0.05) {
    for (std::size_t i = 0; i < m.points.size(); ++i) {
        const double t = double(i) + 1;
        m.points[i].x += amount * std::sin(1.3 * t);
        m.points[i].y += amount * std::sin(2.1 * t + 0.5);
        m.points[i].z += amount * std::sin(0.7 * t + 1.1);
    }
    return m;
}

/// An open disc of n quads around one interior vertex of valence n (vertex 0), z bumped.
inline PolygonMesh quadFan(int n) {
    PolygonMesh m;
    m.points.emplace_back(0, 0, 0.3);
    for (int i = 0; i < n; ++i) {
        const double a = 2 * std::numbers::pi * i / n, b = 2 * std::numbers::pi * (i + 0.5) / n;
        m.points.emplace_back(std::cos(a), std::sin(a), 0.1 * i);
        m.points.emplace_back(1.6 * std::cos(b), 1.6 * std::sin(b), -0.05 * i);
    }
    const auto ring = [n](int i) { return std::uint32_t(1 + 2 * (i % n)); };
    for (int i = 0; i < n; ++i) m.addFace({0, ring(i), ring(i) + 1, ring(i + 1)});
    return m;
}

/// A closed pentagonal prism: two pentagons and five quads (n-gons for Catmull-Clark).
inline PolygonMesh pentagonalPrism() {
    PolygonMesh m;
    for (int k = 0; k < 2; ++k)
        for (int i = 0; i < 5; ++i) {
            const double a = 2 * std::numbers::pi * i / 5;
            m.points.emplace_back(std::cos(a), std::sin(a), k ? 1.0 : -1.0);
        }
    m.addFace({4, 3, 2, 1, 0});
    m.addFace({5, 6, 7, 8, 9});
    for (std::uint32_t i = 0; i < 5; ++i) m.addFace({i, (i + 1) % 5, (i + 1) % 5 + 5, i + 5});
    return m;
}

/// A closed square pyramid: one quad base and four triangles (mixed faces; apex valence 4,
/// base corners valence 3).
inline PolygonMesh squarePyramid() {
    PolygonMesh m;
    m.points = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}, {0, 0, 1.5}};
    m.addFace({0, 3, 2, 1});
    m.addFace({0, 1, 4});
    m.addFace({1, 2, 4});
    m.addFace({2, 3, 4});
    m.addFace({3, 0, 4});
    return m;
}

/// The icosahedron: twenty triangles, every vertex valence 5 (extraordinary for Loop).
inline PolygonMesh icosahedron() {
    PolygonMesh m;
    const double g = (1 + std::sqrt(5.0)) / 2;
    m.points = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0}, {0, -1, g}, {0, 1, g},
                {0, -1, -g}, {0, 1, -g}, {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
    const std::uint32_t faces[20][3] = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                        {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                                        {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
    for (const auto& f : faces) m.addFace({f[0], f[1], f[2]});
    return m;
}

/// An open n x n grid split into triangles along alternating diagonals (boundary, valences 2 to 6).
inline PolygonMesh triangleGrid(int n = 4) {
    PolygonMesh m;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) m.points.emplace_back(i, j, 0);
    const auto id = [n](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            if ((i + j) % 2) {
                m.addFace({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
                m.addFace({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
            } else {
                m.addFace({id(i, j), id(i + 1, j), id(i, j + 1)});
                m.addFace({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
            }
        }
    return m;
}

}  // namespace isolab::geom::test
