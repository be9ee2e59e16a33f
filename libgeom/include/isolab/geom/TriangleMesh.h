#pragma once
/// @file TriangleMesh.h
/// @brief The indexed triangle buffer that extraction algorithms produce (shared vertices, no
/// duplicates). Positions in patient LPS mm; normals unit length and outward.
///
/// Hot paths (isosurface extraction, tessellation) fill this flat buffer; the OpenMesh half-edge
/// core (Mesh.h) is built from it when connectivity queries or editing are needed.

#include <array>
#include <cstdint>
#include <vector>

namespace isolab::geom {

struct TriangleMesh {
    std::vector<std::array<float, 3>> positions;   ///< #V by 3, LPS mm
    std::vector<std::array<float, 3>> normals;     ///< #V by 3 unit outward normals, or empty
    std::vector<std::array<uint32_t, 3>> triangles;  ///< #F by 3 vertex indices, counter-clockwise seen from outside

    std::size_t vertexCount() const { return positions.size(); }
    std::size_t triangleCount() const { return triangles.size(); }
    bool hasNormals() const { return !normals.empty() && normals.size() == positions.size(); }
};

}  // namespace isolab::geom
