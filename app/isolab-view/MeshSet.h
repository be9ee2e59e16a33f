#pragma once
/// @file MeshSet.h
/// @brief The meshes isolab-view shows, read from PLY/STL/OBJ/OFF files, with vertex normals and
/// a triangle order for the post-transform vertex cache (course notes 2.2.3), and the figures the
/// overlay reports. A mesh's vertex colours (a PLY file's, a scene payload's) are kept and drawn.
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "isolab/geom/Result.h"
#include "isolab/geom/TriangleMesh.h"

namespace isolab::view {

struct NamedMesh {
    std::string name;  ///< the file or scene node it came from
    geom::TriangleMesh mesh;
    /// Linear RGB of its front faces (a scene material's diffuse colour); none: the viewer's own.
    std::optional<std::array<float, 3>> colour;
    /// Part of the framed bounds (false for the quads that stand for infinite planes).
    bool framed = true;
    /// Drawn without lighting: its vertex colours are final radiance (a scene mesh node's
    /// baked_lighting). Only meaningful for a mesh with vertex colours.
    bool unlit = false;
    /// 1 − its material's transparency: below 1 it is blended over what lies behind it, drawn after
    /// the opaque meshes, farthest first (a transparent union shows its operands' inner surfaces).
    float opacity = 1.0f;
};

/// What the geometry engine is sent per frame for one solid draw of every mesh (indexed triangles).
struct DrawStats {
    std::size_t triangles = 0;
    std::size_t indices = 0;          ///< 3 per triangle
    std::size_t vertices = 0;         ///< unique vertices in the buffers
    double verticesSent = 0;          ///< vertices transformed through a FIFO vertex cache of 20
    double verticesPerTriangle() const { return triangles ? verticesSent / static_cast<double>(triangles) : 0; }
};

struct MeshSet {
    std::vector<NamedMesh> meshes;
    std::array<float, 3> centre{0, 0, 0};  ///< centre of the bounding box of the framed meshes
    float radius = 1;                      ///< the farthest framed vertex from the centre (> 0)
    /// The same for every mesh (the depth range must hold them all).
    std::array<float, 3> extentCentre{0, 0, 0};
    float extentRadius = 1;
    DrawStats stats;
};

struct LoadOptions {
    bool optimiseVertexCache = true;  ///< reorder triangles by Tipsify before upload
};

/// Reads one mesh file; the message names the file.
Result<NamedMesh> readNamedMesh(const std::filesystem::path& path);

/// Reads every file. Fails on the first that cannot be read, with a message naming it, or when the
/// meshes hold no triangle at all.
Result<MeshSet> loadMeshSet(const std::vector<std::filesystem::path>& paths, const LoadOptions& options = {});

/// Completes a mesh set built in memory: normals where missing (creases unwelded into vertices of
/// their own, which copy their vertex's colour), cache order, bounds and stats.
void finishMeshSet(MeshSet& set, const LoadOptions& options = {});

}  // namespace isolab::view
