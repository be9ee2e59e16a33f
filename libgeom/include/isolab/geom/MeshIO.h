#pragma once
/// @file MeshIO.h
/// @brief Writing and reading indexed triangle meshes: PLY, STL, OBJ, OFF (one file per format in
/// libgeom/src/io/).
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

/// Reads a mesh file of any of the four formats (the format from the first bytes, else the
/// extension): PLY (ASCII, binary little- or big-endian), STL (binary or ASCII, every `solid` block;
/// vertices welded by exact position), OBJ, OFF (ASCII, [ST][C][N][4][n]OFF). Text with a UTF-8 or
/// UTF-16 byte-order mark is decoded. Polygons are triangulated: convex ones as a fan from the
/// first corner, others by ear clipping in their plane.
///
/// Nothing is dropped silently: the result's warnings (Severity::Warning diagnostics, also on
/// success) say what was skipped or changed: polygons triangulated, faces with fewer than three
/// corners, OBJ points, lines, free-form geometry, texture coordinates, materials and colours, PLY
/// elements and properties other than vertex x/y/z/nx/ny/nz and the face index list, unknown PLY
/// header lines, data after the end, more than one STL solid.
/// Fails, with a message naming the file, on malformed or truncated input, binary OFF, UTF-32, and
/// on a file that yields no faces (a point cloud or a wire frame is not a surface).
Result<TriangleMesh> readMesh(const std::filesystem::path& path);

struct PolygonMesh;
/// The same file with its faces as they are (quads stay quads: the control cage of subdivision):
/// the readers of readMesh() with each kept face recorded instead of its triangles (consecutive
/// repeated corners merged; faces readMesh skips, skipped). STL gives its triangles. Positions are
/// the float ones readMesh reads.
Result<PolygonMesh> readPolygonMesh(const std::filesystem::path& path);
/// Writes @p mesh with its faces as they are (OBJ, OFF, ASCII PLY with double coordinates, to 17
/// digits), atomically; STL gets the triangulation (triangulatePolygonMesh).
Status writePolygonMesh(const PolygonMesh& mesh, const std::filesystem::path& path);

}  // namespace isolab::geom
