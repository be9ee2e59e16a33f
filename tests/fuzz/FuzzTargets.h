#pragma once
// Fuzz targets for the parsing paths Isolab owns: volume headers (our NIfTI checks in front of ITK,
// NRRD, MetaImage), DICOM files, mesh files and memory sizes. Each input's first byte picks the
// file kind; the rest is the file. Built two ways: with clang's libFuzzer (ISOLAB_FUZZ=ON, see
// tests/fuzz/CMakeLists.txt) and, in every build, replayed over the stored corpus by a Catch2 test.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

namespace isolab::fuzz {

/// Empties @p scratchDir and writes the input less its first (selector) byte to scratchDir / name;
/// returns that path. Shared by the targets.
std::filesystem::path writeFuzzInput(const uint8_t* data, std::size_t size, const std::filesystem::path& scratchDir, const std::string& name);

/// The file name (extension) an input is written under, from its first byte.
std::string fileNameFor(uint8_t selector);

/// Runs one input: writes it to a scratch file and reads it back through the public readers.
/// Returns 0 when the input was read or rejected with a message; aborts on a contract violation
/// (a failure without a message, a result naming no file).
int runOne(const uint8_t* data, std::size_t size, const std::filesystem::path& scratchDir);

/// The mesh-only target (FuzzMeshTargets.cpp, libgeom alone): the first byte picks .ply, .obj,
/// .stl, .off or no extension. A success must hold faces with every index in range; a failure must
/// name the file.
std::string meshFileNameFor(uint8_t selector);
int runMeshOne(const uint8_t* data, std::size_t size, const std::filesystem::path& scratchDir);

/// The scene target (FuzzSceneTargets.cpp, the plugin API and the ray tracer's core): the first byte
/// picks a typed or untyped "isolab-scene" document (read by loadSceneFile, mesh file references
/// in the input's folder), a POV-Ray-subset file, a ray tracer JSON scene or a label map's segments
/// text alone; a document that loads is checked, walked and built for rendering, and its label map
/// nodes' segments read as the application reads them (LabelMapDocument.cpp). Failures must name
/// the file or the node (and a refused mesh file reference the mesh file).
std::string sceneFileNameFor(uint8_t selector);
int runSceneOne(const uint8_t* data, std::size_t size, const std::filesystem::path& scratchDir);

/// The STEP/IGES target (FuzzStepTargets.cpp, the splines plugin's exchange library over OCCT): the
/// first byte picks STEP (even) or IGES (odd). A failure must name the file (and not be a reader
/// process dying in our NURBS conversion); a success must hold valid splines the writer accepts.
std::string stepFileNameFor(uint8_t selector);
int runStepOne(const uint8_t* data, std::size_t size, const std::filesystem::path& scratchDir);

/// The BVH target (FuzzBvhTargets.cpp, the animation plugin's core): the first byte picks the read
/// limits (bit 0: nesting depth 4, bit 1: 64 KiB of frames), the rest is a .bvh file, read from the
/// file and from memory (they must agree). A failure must name the file; a success must hold a valid
/// hierarchy in file order (parents before children, one root), one finite unit rotation per joint
/// in every frame, finite translations, and survive playback, the writer (read back with the same
/// joints and frames) and a few IK steps with finite results.
std::string bvhFileNameFor(uint8_t selector);
int runBvhOne(const uint8_t* data, std::size_t size, const std::filesystem::path& scratchDir);

/// The DICOMweb target (FuzzNetTargets.cpp, libvolume's DICOMweb parsers, no network): the first
/// byte picks a WADO-RS multipart body (its Content-Type the input's first line, or one of a few
/// fixed ones) or a QIDO-RS JSON answer at the study or series level. A failure must carry an error
/// with a message; a success must hold parts within the input, in order, and records with the UIDs
/// the JSON gives. No files: @p scratchDir is not used.
int runNetOne(const uint8_t* data, std::size_t size, const std::filesystem::path& scratchDir);

/// The piece file target (FuzzPieceTargets.cpp, libvolume's readPieceFile): the first byte is
/// ignored, the rest is a piece file. A failure must name the file; a piece that reads must be
/// self-consistent, write and read back the same, and merge alone or be refused with a message.
int runPieceOne(const uint8_t* data, std::size_t size, const std::filesystem::path& scratchDir);

}  // namespace isolab::fuzz
