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

/// How a PLY file carries vertex colours (TriangleMesh::colours).
enum class PlyColours {
    /// `property uchar red/green/blue`: 8-bit sRGB code values (IEC 61966-2-1 encoding of the
    /// linear colours), the convention of MeshLab, Open3D, Blender and VTK. Quantised: a colour
    /// reads back within half a code value of sRGB.
    Srgb8,
    /// `property float red/green/blue`: the linear values themselves, exactly (scene sidecar files,
    /// SceneFile.h). Other programs read these floats as colours in [0, 1] but seldom agree on
    /// what they mean.
    LinearFloat,
};

struct MeshWriteOptions {
    PlyColours plyColours = PlyColours::Srgb8;
};

/// Writes the mesh atomically, with its normals and (PLY only) its vertex colours when it has them.
/// STL, OBJ and OFF are written without colours: STL has none, and OBJ's "v x y z r g b" and
/// OFF's COFF are extensions whose colour space no two programs agree on. Fails with a message
/// naming the file.
Status writeMesh(const TriangleMesh& mesh, const std::filesystem::path& path);
Status writeMesh(const TriangleMesh& mesh, const std::filesystem::path& path, MeshFormat format,
                 const MeshWriteOptions& options = {});

/// Reads a mesh file of any of the four formats (the format from the first bytes, else the
/// extension): PLY (ASCII, binary little- or big-endian), STL (binary or ASCII, every `solid` block;
/// vertices welded by exact position), OBJ, OFF (ASCII, [ST][C][N][4][n]OFF). Text with a UTF-8 or
/// UTF-16 byte-order mark is decoded. Polygons are triangulated: convex ones as a fan from the
/// first corner, others by ear clipping in their plane.
///
/// PLY vertex colours (red, green, blue; or diffuse_red, diffuse_green, diffuse_blue) are kept
/// as linear RGB in TriangleMesh::colours: uchar (and ushort) code values are sRGB-encoded, as
/// every common writer means them, and are decoded; float and double values are taken as linear
/// (what writeMesh's PlyColours::LinearFloat writes) and clamped to [0, 1], with a warning when
/// any were outside. Signed or 32-bit integer colours are not kept (a warning says so).
///
/// Nothing is dropped silently: the result's warnings (Severity::Warning diagnostics, also on
/// success) say what was skipped or changed: polygons triangulated, faces with fewer than three
/// corners, OBJ points, lines, free-form geometry, texture coordinates, materials and colours (OBJ
/// and OFF colours are not read), PLY elements and properties other than vertex x/y/z/nx/ny/nz,
/// the colours above and the face index list, unknown PLY header lines, data after the end, more
/// than one STL solid.
/// Fails, with a message naming the file, on malformed or truncated input, binary OFF, UTF-32, and
/// on a file that yields no faces (a point cloud or a wire frame is not a surface).
Result<TriangleMesh> readMesh(const std::filesystem::path& path);

struct PolygonMesh;
/// The same file with its faces as they are (quads stay quads: the control cage of subdivision):
/// the readers of readMesh() with each kept face recorded instead of its triangles (consecutive
/// repeated corners merged; faces readMesh skips, skipped). STL gives its triangles. Positions are
/// the float ones readMesh reads; vertex colours are not kept (a polygon mesh has none: a warning
/// says so).
Result<PolygonMesh> readPolygonMesh(const std::filesystem::path& path);
/// Writes @p mesh with its faces as they are (OBJ, OFF, ASCII PLY with double coordinates, to 17
/// digits), atomically; STL gets the triangulation (triangulatePolygonMesh).
Status writePolygonMesh(const PolygonMesh& mesh, const std::filesystem::path& path);

}  // namespace isolab::geom
