#pragma once
/// @file MeshIO.h
/// @brief Writing and reading indexed triangle meshes: binary PLY, binary STL, OBJ, OFF (ASCII).
/// Writes go to a temporary file that is renamed on success, so a failed write leaves any
/// existing file untouched.

#include <filesystem>

#include "isolab/geom/Result.h"
#include "isolab/geom/TriangleMesh.h"

namespace isolab::geom {

enum class MeshFormat { Ply, Stl, Obj, Off };

/// The format named by a path's extension (.ply, .stl, .obj, .off; case-insensitive).
Result<MeshFormat> meshFormatFromPath(const std::filesystem::path& path);

/// Writes the mesh (with normals when present) atomically. Fails with a message naming the file.
Status writeMesh(const TriangleMesh& mesh, const std::filesystem::path& path);
Status writeMesh(const TriangleMesh& mesh, const std::filesystem::path& path, MeshFormat format);

/// Reads a mesh written by writeMesh (binary little-endian PLY with float xyz, binary STL, OBJ
/// with triangular or polygonal faces, fan-triangulated; ASCII OFF, polygons fan-triangulated).
/// STL vertices are welded by exact position.
Result<TriangleMesh> readMesh(const std::filesystem::path& path);

}  // namespace isolab::geom
