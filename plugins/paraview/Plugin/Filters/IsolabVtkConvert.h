#pragma once
/// @file IsolabVtkConvert.h
/// @brief Between ParaView's VTK 9.2 data objects and Isolab's cores: volumes from image data, the
/// whole volume's geometry carried in field data, meshes and isosurface pieces as poly data.
///
/// The reader (vtkIsolabVolumeReader) writes the geometry Isolab read into the image's field data:
/// `IsolabGeometry` (15 doubles: spacing mm, origin LPS mm, direction row-major), `IsolabSlicePositions`
/// (3-component, one tuple per slice, only when the slices are uneven or tilted by position) and
/// `IsolabGeometryReport` (strings, one line each). The image's own spacing, origin and direction are
/// the same numbers (the affine approximation when there are per-slice positions), so another source
/// of image data works too: its geometry is then read from the image.
///
/// A piece (vtkIsolabIsosurface's output) carries its global edge keys as the unsigned 64-bit point
/// array `IsolabEdgeKey` and what PieceInfo records as field data (`IsolabPiece`, `IsolabPieceLevel`,
/// `IsolabGeometryHash`), so vtkIsolabMergePieces can weld the pieces of all ranks with mergePieces.

#include <string>
#include <vector>

#include "isolab/geom/Result.h"
#include "isolab/geom/TriangleMesh.h"
#include "isolab/volume/IsoPieces.h"
#include "isolab/volume/Volume.h"

class vtkFieldData;
class vtkImageData;
class vtkInformation;
class vtkPolyData;

namespace isolab::paraview {

/// VTK's scalar type for an Isolab one (VTK_UNSIGNED_CHAR ... VTK_DOUBLE).
int vtkTypeOf(volume::ScalarType type);

/// The field data arrays that describe @p geometry and its report lines.
void addGeometryFieldData(vtkFieldData* fieldData, const volume::VolumeGeometry& geometry, const std::vector<std::string>& reportLines);

/// Spacing, origin and direction of a VTK image (VTK's index-to-physical: origin + direction·(spacing ∘ ijk)).
void setImageGeometry(vtkInformation* outInfo, const volume::VolumeGeometry& geometry);

/// The geometry of the whole volume behind @p image, whose whole extent is @p wholeExtent: the
/// Isolab field data when present, else the image's spacing, origin and direction (index
/// wholeExtent's minimum becomes voxel 0).
Result<volume::VolumeGeometry> wholeGeometryOf(vtkImageData* image, const int wholeExtent[6]);

/// The whole slices an image holds, in place (its scalars' buffer, not copied).
struct HeldSlices {
    const void* data = nullptr;
    volume::ScalarType type = volume::ScalarType::UInt8;
    int64_t firstSlice = 0, sliceCount = 0;  ///< slice indices of the whole volume (0: wholeExtent's z minimum)
};

/// The slices [extent z0, z1] that @p image holds (full x and y of the whole extent required: the
/// caller requested them). Fails naming the reason on a scalar type Isolab does not have, several
/// components, a missing scalar array or an extent short of the whole rows.
Result<HeldSlices> heldSlicesOf(vtkImageData* image, const int wholeExtent[6]);

/// A triangle mesh as poly data (float points, normals when present).
void meshToPolyData(const geom::TriangleMesh& mesh, vtkPolyData* out);

/// A piece as poly data (mesh, keys, info).
void pieceToPolyData(const volume::IsoPiece& piece, vtkPolyData* out);

/// True when @p data carries a piece (pieceToPolyData's field data).
bool isPiece(vtkPolyData* data);

/// The piece that pieceToPolyData wrote. Fails when the arrays are missing or inconsistent.
Result<volume::IsoPiece> pieceFromPolyData(vtkPolyData* data);

/// A piece as bytes for another rank of the same machine type (native byte order): its info, then
/// positions, normals, triangles and keys as they are. Sent with MPI instead of the poly data,
/// whose serialisation (VTK's legacy writer and reader) costs several times the merge itself.
std::vector<char> packPiece(const volume::IsoPiece& piece);

/// The piece packPiece made. Fails when the bytes are cut short or hold more than the counts say.
Result<volume::IsoPiece> unpackPiece(const char* bytes, std::size_t size, const std::string& source);

/// The triangles of @p data as an indexed mesh (points shared as they are). Fails on polygons
/// other than triangles and on strips.
Result<geom::TriangleMesh> meshFromPolyData(vtkPolyData* data);

/// The geometry report lines of a volume as read (spacing, origin, direction, slices, warnings).
std::vector<std::string> geometryReportLines(const volume::Volume& volume);

}  // namespace isolab::paraview
