// The piece file fuzz target (fuzz_pieces): readPieceFile (volume/IsoPieces.h), the reader of the
// files `isolab-cli iso --piece` writes and `isolab-cli merge` reads. The first byte is ignored (a
// selector, as in the other targets); the rest is the file. A failure must name the file; a piece
// that reads must be self-consistent (a key and a normal per vertex, indices in range, finite
// positions, its extent that of piece I of N, its header read alone agreeing), write back and read
// again to the same piece, and merge alone (a 1-piece split) or be refused naming what is missing.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "FuzzTargets.h"
#include "isolab/volume/IsoPieces.h"

namespace isolab::fuzz {
namespace fs = std::filesystem;

namespace {

[[noreturn]] void violation(const std::string& detail) {
    std::fprintf(stderr, "fuzz contract violation: readPieceFile: %s\n", detail.c_str());
    std::abort();
}

void checkNamed(const Result<volume::IsoPiece>& read, const fs::path& path) {
    if (read.errorText().find(path.string()) == std::string::npos) violation("a failure not naming the file: " + read.errorText());
}

void checkPiece(const volume::IsoPiece& p) {
    const auto& m = p.mesh;
    if (p.keys.size() != m.positions.size()) violation("keys and vertices differ in number");
    if (p.info.normals ? m.normals.size() != m.positions.size() : !m.normals.empty()) violation("normals and vertices differ in number");
    for (const auto& v : m.positions)
        if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2])) violation("a non-finite position");
    for (const auto& t : m.triangles)
        if (t[0] >= m.positions.size() || t[1] >= m.positions.size() || t[2] >= m.positions.size()) violation("an index out of range");
    auto extent = volume::pieceExtent(p.info.dims, p.info.index, p.info.count);
    if (!extent || *extent != p.info.extent) violation("an extent that is not piece I of N's");
}

}  // namespace

int runPieceOne(const uint8_t* data, std::size_t size, const fs::path& scratchDir) {
    const fs::path path = writeFuzzInput(data, size, scratchDir, "piece.ply");
    auto read = volume::readPieceFile(path);
    if (!read) {
        checkNamed(read, path);
        return 0;
    }
    checkPiece(*read);
    auto header = volume::readPieceHeader(path);
    if (!header || header->info.vertices != read->mesh.positions.size() || header->info.triangles != read->mesh.triangles.size())
        violation("the header of a piece that reads disagrees with it");
    const fs::path again = scratchDir / "again.ply";
    if (!volume::writePieceFile(*read, again)) violation("a piece that reads does not write");
    auto back = volume::readPieceFile(again);
    if (!back) violation("a written piece does not read back: " + back.errorText());
    if (back->keys != read->keys || back->mesh.triangles != read->mesh.triangles || back->mesh.positions != read->mesh.positions ||
        back->mesh.normals != read->mesh.normals || back->info.extent != read->info.extent || back->info.geometryHash != read->info.geometryHash)
        violation("a piece read back differs");
    const int64_t count = read->info.count;
    auto merged = volume::mergePieces({std::move(*read)});
    if (count > 1 && merged) violation("one piece of several merged");
    if (!merged && merged.errorText().empty()) violation("a merge failure without a message");
    if (merged)
        for (const auto& t : merged->triangles)
            if (t[0] >= merged->positions.size() || t[1] >= merged->positions.size() || t[2] >= merged->positions.size())
                violation("a merged index out of range");
    return 0;
}

}  // namespace isolab::fuzz
