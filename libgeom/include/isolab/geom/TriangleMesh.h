#pragma once
/// @file TriangleMesh.h
/// @brief The indexed triangle buffer that extraction algorithms produce (shared vertices, no
/// duplicates). Positions in patient LPS mm; normals unit length and outward.
///
/// Hot paths (isosurface extraction, tessellation) fill this flat buffer; the OpenMesh half-edge
/// core (Mesh.h) is built from it when connectivity queries or editing are needed.
///
/// Per-vertex arrays (normals, colours) are either empty or one entry per position. Code that
/// copies, reorders, merges or splits vertices keeps every such array in step (a copied vertex
/// copies its colour); code that makes new vertices it cannot give a colour (CSG, subdivision,
/// remeshing) returns a mesh without colours.

#include <array>
#include <cstdint>
#include <vector>

namespace isolab::geom {

struct TriangleMesh {
    std::vector<std::array<float, 3>> positions;   ///< #V by 3, LPS mm
    std::vector<std::array<float, 3>> normals;     ///< #V by 3 unit outward normals, or empty
    std::vector<std::array<uint32_t, 3>> triangles;  ///< #F by 3 vertex indices, counter-clockwise seen from outside
    /// Optional, #F entries: the normal at each corner of each triangle, for creased surfaces whose
    /// vertices are shared by pieces with different exact normals (cap rims, box edges, the cone
    /// apex; the half-edge normals of the OpenMesh core). Empty when the vertex normals say it all.
    /// Code that reorders or drops triangles keeps these in step, or clears them.
    std::vector<std::array<std::array<float, 3>, 3>> cornerNormals;
    /// Per-vertex colours (a radiosity solution's radiance, a scanned surface's albedo), linear,
    /// not sRGB-encoded: file formats and views encode them (Srgb.h); interpolation across a
    /// triangle is the views' business.
    std::vector<std::array<float, 3>> colours;  ///< #V linear RGB in [0, 1], or empty

    std::size_t vertexCount() const { return positions.size(); }
    std::size_t triangleCount() const { return triangles.size(); }
    bool hasNormals() const { return !normals.empty() && normals.size() == positions.size(); }
    bool hasColours() const { return !colours.empty() && colours.size() == positions.size(); }
    bool hasCornerNormals() const { return !cornerNormals.empty() && cornerNormals.size() == triangles.size(); }
    /// The normal at corner @p c (0..2) of triangle @p t: its corner normal when there are any,
    /// else the vertex normal (the caller checks hasNormals() or hasCornerNormals()).
    const std::array<float, 3>& normalAt(std::size_t t, int c) const {
        return hasCornerNormals() ? cornerNormals[t][static_cast<std::size_t>(c)] : normals[triangles[t][static_cast<std::size_t>(c)]];
    }
};

}  // namespace isolab::geom
