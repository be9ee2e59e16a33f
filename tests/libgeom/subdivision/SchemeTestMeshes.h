#pragma once
// Cages and peers for the Doo-Sabin, butterfly and sqrt(3) tests: meshes with mixed face sizes,
// boundaries and curved height fields, conversion to and from CGAL's Surface_mesh (the peer), and
// a comparison that matches vertices by nearest neighbour and then compares faces exactly.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include "isolab/geom/PolygonMesh.h"
#include "isolab/geom/Subdivision.h"

namespace isolab::geom::test {

/// A square pyramid: one quad base and four triangles (face sizes 3 and 4, apex valence 4).
inline PolygonMesh pyramidCage() {
    PolygonMesh m;
    m.points = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}, {0.1, -0.2, 1.5}};
    m.addFace({0, 3, 2, 1});
    m.addFace({0, 1, 4});
    m.addFace({1, 2, 4});
    m.addFace({2, 3, 4});
    m.addFace({3, 0, 4});
    return m;
}

/// A pentagonal prism, slightly twisted: two pentagons and five quads.
inline PolygonMesh pentagonalPrismCage() {
    PolygonMesh m;
    for (int layer = 0; layer < 2; ++layer)
        for (int i = 0; i < 5; ++i) {
            const double a = 2 * M_PI * i / 5 + layer * 0.3;
            m.points.emplace_back(std::cos(a) * (1 + 0.1 * i), std::sin(a), layer * 1.7);
        }
    m.addFace({4, 3, 2, 1, 0});
    m.addFace({5, 6, 7, 8, 9});
    for (std::uint32_t i = 0; i < 5; ++i) {
        const std::uint32_t j = (i + 1) % 5;
        m.addFace({i, j, j + 5, i + 5});
    }
    return m;
}

/// The (n + 1)^2 lattice points position(i, j), vertex j (n + 1) + i, and the cells' corners.
template <class Position, class Cell>
PolygonMesh latticeCage(int n, Position position, Cell cell) {
    PolygonMesh m;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) m.points.push_back(position(i, j));
    const auto id = [n](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) cell(m, i, j, id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
    return m;
}

/// An open n x n quad grid over [0, n]^2 with heights z = @p height(x, y).
template <class Height>
PolygonMesh heightGridCage(int n, Height height) {
    return latticeCage(n, [&](int i, int j) { return Point3(i, j, height(i, j)); },
                       [](PolygonMesh& m, int, int, std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) { m.addFace({a, b, c, d}); });
}

/// The same grid split into triangles along alternating diagonals (valences 4 and 8 inside).
template <class Height>
PolygonMesh heightTriangleGridCage(int n, Height height) {
    return latticeCage(n, [&](int i, int j) { return Point3(i, j, height(i, j)); },
                       [](PolygonMesh& m, int i, int j, std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
                           if ((i + j) % 2 == 0) {
                               m.addFace({a, b, c});
                               m.addFace({a, c, d});
                           } else {
                               m.addFace({a, b, d});
                               m.addFace({b, c, d});
                           }
                       });
}

/// A regular triangulated grid (every interior vertex of valence 6) over the lattice
/// x = i + j / 2, y = j sqrt(3) / 2, heights @p height(i, j).
template <class Height>
PolygonMesh regularTriangleGridCage(int n, Height height) {
    return latticeCage(n, [&](int i, int j) { return Point3(i + 0.5 * j, j * 0.8660254037844386, height(i, j)); },
                       [](PolygonMesh& m, int, int, std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
                           m.addFace({a, b, d});
                           m.addFace({b, c, d});
                       });
}

/// An icosahedron (valence 5 everywhere), radius about 1.
inline PolygonMesh icosahedronCage() {
    PolygonMesh m;
    const double t = (1 + std::sqrt(5.0)) / 2;
    m.points = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    const std::uint32_t f[20][3] = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                    {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                                    {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
    for (const auto& tri : f) m.addFace({tri[0], tri[1], tri[2]});
    return m;
}

using CgalKernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalMesh = CGAL::Surface_mesh<CgalKernel::Point_3>;

inline CgalMesh toCgal(const PolygonMesh& mesh) {
    CgalMesh out;
    std::vector<CgalMesh::Vertex_index> ids;
    for (const Point3& p : mesh.points) ids.push_back(out.add_vertex({p.x, p.y, p.z}));
    for (std::size_t f = 0; f < mesh.faceCount(); ++f) {
        std::vector<CgalMesh::Vertex_index> face;
        for (std::uint32_t v : mesh.face(f)) face.push_back(ids[v]);
        out.add_face(face);
    }
    return out;
}

inline PolygonMesh fromCgal(const CgalMesh& mesh) {
    PolygonMesh out;
    std::map<CgalMesh::Vertex_index, std::uint32_t> index;
    for (auto v : mesh.vertices()) {
        index[v] = static_cast<std::uint32_t>(out.points.size());
        const auto& p = mesh.point(v);
        out.points.emplace_back(p.x(), p.y(), p.z());
    }
    for (auto f : mesh.faces()) {
        std::vector<std::uint32_t> face;
        for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) face.push_back(index[v]);
        out.addFace(face);
    }
    return out;
}

/// How two meshes compare once each vertex of @p a is matched to the nearest vertex of @p b.
struct MeshComparison {
    bool sameCounts = false;      ///< vertex and face counts
    bool bijective = false;       ///< the matching is one-to-one
    bool sameFaces = false;       ///< the faces, as cyclic vertex sequences, are the same sets
    double maxDistance = 1e300;   ///< the largest distance between matched vertices
    std::string text() const {
        return "counts " + std::to_string(sameCounts) + ", bijective " + std::to_string(bijective) + ", faces " +
               std::to_string(sameFaces) + ", max distance " + std::to_string(maxDistance);
    }
};

inline std::vector<std::uint32_t> canonicalFace(std::vector<std::uint32_t> face) {
    std::rotate(face.begin(), std::min_element(face.begin(), face.end()), face.end());
    return face;
}

inline MeshComparison compareMeshes(const PolygonMesh& a, const PolygonMesh& b) {
    MeshComparison r;
    r.sameCounts = a.vertexCount() == b.vertexCount() && a.faceCount() == b.faceCount();
    if (!r.sameCounts) return r;
    std::vector<std::uint32_t> match(a.vertexCount());
    std::vector<char> used(b.vertexCount(), 0);
    r.bijective = true;
    r.maxDistance = 0;
    for (std::size_t i = 0; i < a.vertexCount(); ++i) {
        double best = 1e300;
        for (std::size_t j = 0; j < b.vertexCount(); ++j) {
            const double d = distance(a.points[i], b.points[j]);
            if (d < best) {
                best = d;
                match[i] = static_cast<std::uint32_t>(j);
            }
        }
        r.maxDistance = std::max(r.maxDistance, best);
        if (used[match[i]]) r.bijective = false;
        used[match[i]] = 1;
    }
    std::vector<std::vector<std::uint32_t>> fa, fb;
    for (std::size_t f = 0; f < a.faceCount(); ++f) {
        std::vector<std::uint32_t> face;
        for (std::uint32_t v : a.face(f)) face.push_back(match[v]);
        fa.push_back(canonicalFace(face));
    }
    for (std::size_t f = 0; f < b.faceCount(); ++f) {
        const auto face = b.face(f);
        fb.push_back(canonicalFace({face.begin(), face.end()}));
    }
    std::sort(fa.begin(), fa.end());
    std::sort(fb.begin(), fb.end());
    r.sameFaces = fa == fb;
    return r;
}

inline SubdivisionOptions levels(int n) {
    SubdivisionOptions o;
    o.levels = n;
    return o;
}

/// Catch checks that @p ours and @p theirs (a peer's result) are the same mesh up to vertex order.
inline void checkSameMesh(const PolygonMesh& ours, const PolygonMesh& theirs) {
    const auto cmp = compareMeshes(ours, theirs);
    INFO(cmp.text());
    CHECK(cmp.sameCounts);
    CHECK(cmp.bijective);
    CHECK(cmp.sameFaces);
    CHECK(cmp.maxDistance < 1e-12);
    const auto topology = checkPolygonMesh(ours);
    const std::string problem = topology.ok() ? std::string() : topology.errorText();
    CHECK(problem.empty());
}

}  // namespace isolab::geom::test
