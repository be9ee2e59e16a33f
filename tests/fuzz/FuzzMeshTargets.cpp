// The mesh fuzz target (fuzz_meshes): only libgeom's readers, so it builds and runs without the
// volume stack. The first byte picks the file name the rest is written under: PLY, OBJ, STL, OFF,
// or a name without extension (readMesh then goes by the first bytes alone).
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "FuzzTargets.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/geom/PolygonMesh.h"
#include "isolab/geom/Subdivision.h"

namespace isolab::fuzz {
namespace fs = std::filesystem;

namespace {
const char* const kMeshNames[] = {"in.ply", "in.obj", "in.stl", "in.off", "in"};
constexpr std::size_t kMeshKinds = sizeof kMeshNames / sizeof kMeshNames[0];

[[noreturn]] void violation(const std::string& detail) {
    std::fprintf(stderr, "fuzz contract violation: readMesh: %s\n", detail.c_str());
    std::abort();
}
}  // namespace

std::string meshFileNameFor(uint8_t selector) { return kMeshNames[selector % kMeshKinds]; }

fs::path writeFuzzInput(const uint8_t* data, std::size_t size, const fs::path& scratchDir, const std::string& name) {
    std::error_code ec;
    fs::remove_all(scratchDir, ec);
    fs::create_directories(scratchDir, ec);
    const fs::path path = scratchDir / name;
    std::ofstream out(path, std::ios::binary);
    if (size > 1) out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
    return path;
}

namespace {

/// readPolygonMesh of the same file (the subdivision cage reader): it succeeds exactly when readMesh
/// does, with well-formed faces; checkPolygonMesh judges it without crashing, and a cage it accepts
/// refines (Catmull-Clark one level, Loop when all triangles) or is refused with a message.
void checkPolygons(const fs::path& path, bool triangles) {
    const auto polygons = geom::readPolygonMesh(path);
    if (static_cast<bool>(polygons) != triangles) violation("readPolygonMesh and readMesh disagree on " + path.filename().string());
    if (!polygons) return;
    const auto& m = *polygons;
    if (m.faceStarts.empty() || m.faceStarts.front() != 0 || m.faceStarts.back() != m.faceVertices.size()) violation("polygon offsets malformed");
    for (std::size_t f = 0; f < m.faceCount(); ++f) {
        if (m.faceStarts[f + 1] < m.faceStarts[f] + 3) violation("a polygon with fewer than 3 corners");
        for (auto v : m.face(f))
            if (v >= m.points.size()) violation("polygon vertex index out of range");
    }
    if (!geom::checkPolygonMesh(m) || m.faceCount() > 4000) return;
    geom::SubdivisionOptions options;
    options.levels = 1;
    options.memoryBudgetBytes = 64u << 20;
    for (const auto scheme : {geom::SubdivisionScheme::CatmullClark, geom::SubdivisionScheme::Loop, geom::SubdivisionScheme::DooSabin}) {
        const auto refined = geom::subdivide(m, scheme, options);
        if (refined && !geom::checkPolygonMesh(*refined)) violation(std::string(geom::schemeName(scheme)) + " made an invalid mesh from a valid cage");
        if (!refined && refined.errorText().empty()) violation("subdivision refused without a message");
    }
}

}  // namespace

int runMeshOne(const uint8_t* data, std::size_t size, const fs::path& scratchDir) {
    if (size == 0) return 0;
    const fs::path path = writeFuzzInput(data, size, scratchDir, meshFileNameFor(data[0]));
    const auto result = geom::readMesh(path);
    checkPolygons(path, static_cast<bool>(result));
    if (!result) {
        if (result.errorText().find(path.filename().string()) == std::string::npos)
            violation("message does not name the file: " + result.errorText());
        return 0;
    }
    // A success holds faces, every index in range, and normals (when any) one per vertex.
    if (result->triangles.empty()) violation("success without faces");
    for (const auto& t : result->triangles)
        for (auto v : t)
            if (v >= result->positions.size()) violation("vertex index out of range");
    if (!result->normals.empty() && result->normals.size() != result->positions.size()) violation("normals not one per vertex");
    if (!result->cornerNormals.empty() && result->cornerNormals.size() != result->triangles.size()) violation("corner normals not one per triangle");
    // Colours (PLY red/green/blue, uchar sRGB or float linear): one per vertex, linear, in [0, 1].
    if (!result->colours.empty()) {
        if (result->colours.size() != result->positions.size()) violation("colours not one per vertex");
        for (const auto& c : result->colours)
            for (float x : c)
                if (!(x >= 0.0f && x <= 1.0f)) violation("a colour outside [0, 1] (or not finite)");
    }
    for (const auto& d : result.diagnostics())
        if (d.severity == Severity::Error) violation("success with an error: " + d.text());
    return 0;
}

}  // namespace isolab::fuzz
