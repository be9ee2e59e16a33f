#pragma once
/// @file IsoPieces.h
/// @brief The isosurface in pieces that any farm can run (ParaView, `mpiexec`, a batch scheduler):
/// piece i of n is a slab of cube layers along z, extracted by its own process from only the
/// slices it needs, and mergePieces stitches the pieces into the mesh one process makes.
///
/// Piece i owns the cube layers [firstLayer, endLayer) of pieceExtent: every cell, and so every
/// triangle, is in exactly one piece. It reads slices firstLayer..endLayer and one ghost slice each
/// side (for the gradient normals of its border slices), out of core from an uncompressed raw file
/// (NIfTI, NRRD raw, MetaImage raw; RawVolumeFile.h) or from a Volume in memory (DICOM and
/// compressed files are read whole). The engine is MC33 (extractIsosurface's default); its cells
/// decide from their own samples only, so two pieces share exactly the vertices on the grid edges
/// of their common slice. Those vertices carry their global edge key; mergePieces welds them by key.
/// The merged mesh is extractIsosurface's for the same volume and options: the same vertices
/// (positions and normals bit for bit), the same triangles, in the order of the pieces.
///
/// A piece file is a binary little-endian PLY that any PLY reader opens (the keys as two extra
/// `uint` vertex properties, `key_hi key_lo`) with `comment isolab-piece ...` header lines naming
/// the piece, the volume's dims and geometry, the level and the method, so mergePieces can check
/// that the pieces belong together.

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "isolab/geom/Result.h"
#include "isolab/geom/TriangleMesh.h"
#include "isolab/volume/MarchingCubes.h"
#include "isolab/volume/RawVolumeFile.h"
#include "isolab/volume/VolumeIO.h"

namespace isolab::volume {

/// The cube layers [firstLayer, endLayer) one piece owns (layer k: the cells between slices k and k+1).
struct PieceExtent {
    int64_t firstLayer = 0, endLayer = 0;
    bool operator==(const PieceExtent&) const = default;
};

/// Piece @p index (0-based) of @p count: the dims[2] - 1 cube layers split as evenly as possible
/// (layers·i/n to layers·(i+1)/n). Fails when count < 1, index is outside [0, count), dims[2] < 2,
/// or count is over the number of layers (a piece would be empty).
Result<PieceExtent> pieceExtent(const Dims& dims, int64_t index, int64_t count);

/// "I/N" with I 0-based (an MPI rank, a 0-based array task id): {I, N}. Fails with a message
/// naming the text on anything else (a missing slash, signs, spaces, I >= N, N < 1).
Result<std::pair<int64_t, int64_t>> parsePieceSpec(std::string_view text);

/// The key of a vertex no other piece has (off the piece's shared slices, or inside a cell).
inline constexpr uint64_t kUnsharedVertex = ~uint64_t(0);

/// What a piece records about the extraction it belongs to.
struct PieceInfo {
    int64_t index = 0, count = 1;
    Dims dims{0, 0, 0};          ///< the whole volume's
    PieceExtent extent;          ///< pieceExtent(dims, index, count)
    double level = 0;
    IsoMethod method = IsoMethod::MC33;
    bool normals = true;
    /// Minimum and maximum of the slices the piece owns (firstLayer..endLayer), NaN when all are
    /// NaN: mergePieces reports a level outside the whole range as extractIsosurface does.
    std::array<double, 2> range{0, 0};
    uint64_t geometryHash = 0;   ///< fingerprint of the whole volume's geometry (geometryFingerprint)
    uint64_t vertices = 0, triangles = 0;  ///< the piece's counts (readPieceHeader gives them without the mesh)
};

/// One extracted piece: its mesh (LPS mm) and, for each vertex, its key: the global grid edge
/// (i + nx·(j + ny·k))·3 + axis (axis 0: x, 1: y) for a vertex on a slice the piece shares with a
/// neighbour (k = firstLayer > 0 or k = endLayer < dims[2] - 1), else kUnsharedVertex.
struct IsoPiece {
    PieceInfo info;
    geom::TriangleMesh mesh;
    std::vector<uint64_t> keys;
    std::string source;  ///< the file it was read from (readPieceFile), for messages; else empty
};

/// A 64-bit fingerprint of a geometry (spacing, origin, direction, slice positions, bit for bit).
uint64_t geometryFingerprint(const VolumeGeometry& geometry);

/// Piece @p index of @p count of the isosurface of a volume in memory (options.method must be
/// MC33). Fails like extractIsosurface on bad input (no volume, a level that is not a number, a
/// degenerate slice, the mesh over the budget, a cancel) and like pieceExtent; a piece with no
/// surface in it is an empty mesh, not a failure (the level is checked against the whole range when
/// the pieces are merged).
Result<IsoPiece> extractPiece(const Volume& volume, const IsoOptions& options, int64_t index, int64_t count);

/// The same from the slices one process holds (ParaView's ghosted update extent): @p slices holds
/// slices firstSlice, firstSlice + 1, ... of a volume of @p dims whose geometry is @p whole (the
/// geometry of @p slices is not used). It must hold the piece's slices firstLayer..endLayer and, where
/// they exist, the ghost slice each side; the piece is then bit for bit the one extractPiece(volume,
/// ...) makes of the whole volume. Fails like it, and when the slices held do not cover the piece.
Result<IsoPiece> extractPiece(const Volume& slices, int64_t firstSlice, const VolumeGeometry& whole, const Dims& dims,
                              const IsoOptions& options, int64_t index, int64_t count);

/// The slices held as a buffer someone else owns (a ParaView rank's image data, not copied first):
/// @p sliceCount whole slices of @p type, x fastest, the first being slice @p firstSlice.
Result<IsoPiece> extractPiece(const void* slices, ScalarType type, int64_t firstSlice, int64_t sliceCount, const VolumeGeometry& whole,
                              const Dims& dims, const IsoOptions& options, int64_t index, int64_t count);

/// The same from a raw file's layout (readRawVolumeLayout), reading only the piece's slices and its
/// two ghost slices. Fails as readRawSlices does on a file cut short (naming the slice).
Result<IsoPiece> extractPiece(const RawVolumeLayout& layout, const IsoOptions& options, int64_t index, int64_t count);

/// The same from a file or DICOM folder: out of core when the file can be streamed (uncompressed
/// NIfTI, NRRD raw, MetaImage raw; read.volumeIndex of a 4-D file), else read whole with @p read.
/// Failures name the path.
Result<IsoPiece> extractPiece(const std::filesystem::path& path, const ReadOptions& read, const IsoOptions& options, int64_t index,
                              int64_t count);

/// Writes a piece file (binary little-endian PLY, see above) atomically. Fails naming the file.
Status writePieceFile(const IsoPiece& piece, const std::filesystem::path& path);

/// Reads a piece file written by writePieceFile. Every count and size is checked against the
/// header and the file's length before anything is allocated; fails, naming the file, on anything
/// else: not a piece file, a damaged or inconsistent header, a truncated body or data after it,
/// indices out of range, non-finite positions, keys that are not edges of the piece's shared slices.
Result<IsoPiece> readPieceFile(const std::filesystem::path& path);

/// The header of a piece file: the piece's info (and source) with an empty mesh, checked as
/// readPieceFile checks it, the file's length included; nothing else is read.
Result<IsoPiece> readPieceHeader(const std::filesystem::path& path);

/// Stitches the pieces of one extraction (any order) into one mesh. Fails with a message when they
/// do not belong together (different count, dims, geometry, level, method or normals; a piece
/// missing or given twice; the vertices of a shared slice not the same on both sides) and, as
/// extractIsosurface, when the level is outside the whole data range or every voxel is NaN.
Result<geom::TriangleMesh> mergePieces(std::vector<IsoPiece> pieces);

/// The piece files of @p paths, read and merged: their headers first (the set is checked before
/// any mesh is read), then one piece at a time, so memory holds the merged mesh and one piece. A folder stands for the piece files in it (every
/// `.ply` file in it must be one); a name whose last part holds `*` or `?` for the files it matches
/// there. Failures name the file.
Result<geom::TriangleMesh> mergePieceFiles(const std::vector<std::filesystem::path>& paths);

/// The files mergePieceFiles reads for @p paths (folders and patterns expanded, sorted by name);
/// fails when a folder or pattern has none.
Result<std::vector<std::filesystem::path>> pieceFilesOf(const std::vector<std::filesystem::path>& paths);

}  // namespace isolab::volume
