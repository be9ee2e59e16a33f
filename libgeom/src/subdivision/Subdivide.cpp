// subdivide(): validation (mesh, levels, sharpness, the memory budget from exact counts) and the
// dispatch to the five schemes (Schemes.h); subdivideAdaptive()'s validation; schemeName() and
// schemeFromName().

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "Schemes.h"
#include "isolab/geom/Subdivision.h"

namespace isolab::geom {

namespace {

constexpr int kMaxLevels = 12;
constexpr SubdivisionScheme kSchemes[] = {SubdivisionScheme::CatmullClark, SubdivisionScheme::Loop, SubdivisionScheme::DooSabin,
                                          SubdivisionScheme::Butterfly, SubdivisionScheme::Sqrt3};

bool needsTriangles(SubdivisionScheme scheme) {
    return scheme == SubdivisionScheme::Loop || scheme == SubdivisionScheme::Butterfly || scheme == SubdivisionScheme::Sqrt3;
}

bool takesCreases(SubdivisionScheme scheme) {
    return scheme == SubdivisionScheme::CatmullClark || scheme == SubdivisionScheme::Loop;
}

/// Element counts of one level, double so that level 12 of a big cage cannot overflow.
struct Counts {
    double vertices = 0, edges = 0, faces = 0, corners = 0, boundaryEdges = 0;
};

/// The next level's counts. Catmull-Clark and Loop (and butterfly, which splits as Loop) are
/// exact; Doo-Sabin makes one vertex per corner and faces for faces, interior edges and interior
/// vertices; sqrt(3) one vertex per face and three triangles per face (boundary rules may make
/// fewer: these are upper bounds).
Counts refineCounts(const Counts& c, SubdivisionScheme scheme) {
    Counts n;
    switch (scheme) {
    case SubdivisionScheme::CatmullClark:
        n = {c.vertices + c.edges + c.faces, 2 * c.edges + c.corners, c.corners, 4 * c.corners, 2 * c.boundaryEdges};
        break;
    case SubdivisionScheme::Loop:
    case SubdivisionScheme::Butterfly:
        n = {c.vertices + c.edges, 2 * c.edges + 3 * c.faces, 4 * c.faces, 12 * c.faces, 2 * c.boundaryEdges};
        break;
    case SubdivisionScheme::DooSabin: {
        const double interiorEdges = c.edges - c.boundaryEdges;
        const double interiorVertices = std::max(0.0, c.vertices - c.boundaryEdges);
        // Corners: the face's own, four per edge face, and each interior vertex's valence.
        const double corners = c.corners + 4 * interiorEdges + (2 * c.edges - 2 * c.boundaryEdges);
        n = {c.corners, (corners + c.corners) / 2, c.faces + interiorEdges + interiorVertices, corners, c.corners - 2 * interiorEdges};
        n.boundaryEdges = std::max(0.0, n.boundaryEdges);
        break;
    }
    case SubdivisionScheme::Sqrt3:
        n = {c.vertices + c.faces, c.edges + 3 * c.faces, 3 * c.faces, 9 * c.faces, 2 * c.boundaryEdges};
        break;
    }
    return n;
}

/// The refined mesh as a PolygonMesh, plus the parent level being refined into it (positions,
/// face-vertices and face-edges, edge-vertices, a valence per vertex).
double estimateBytes(const Counts& parent, const Counts& child) {
    const double output = child.vertices * sizeof(Point3) + child.corners * 4 + (child.faces + 1) * 4;
    const double working = parent.vertices * (sizeof(Point3) + 4) + parent.corners * 8 + parent.edges * 12;
    return output + working;
}

std::string mib(double bytes) {
    char text[64];
    std::snprintf(text, sizeof text, "%.1f MiB", bytes / (1024.0 * 1024.0));
    return text;
}

struct Estimate {
    SubdivisionEstimate value;
    double vertices = 0, bytes = 0;
};

Estimate estimateFrom(const PolygonMesh& mesh, const PolygonMeshTopology& topology, SubdivisionScheme scheme, int levels) {
    Counts c{double(mesh.vertexCount()), double(topology.edges), double(mesh.faceCount()), double(mesh.faceVertices.size()),
             double(topology.boundaryEdges)};
    Counts parent = c;
    for (int k = 0; k < levels; ++k) {
        parent = c;
        c = refineCounts(c, scheme);
    }
    Estimate e;
    e.vertices = c.vertices;
    e.bytes = levels ? estimateBytes(parent, c) : estimateBytes(Counts{}, c);
    const double cap = double(std::numeric_limits<std::size_t>::max() / 2);
    e.value = {std::size_t(std::min(c.vertices, cap)), std::size_t(std::min(c.faces, cap)), std::size_t(std::min(e.bytes, cap))};
    return e;
}

Result<PolygonMeshTopology> checkForScheme(const PolygonMesh& mesh, SubdivisionScheme scheme, int levels) {
    if (levels < 0 || levels > kMaxLevels)
        return Result<PolygonMeshTopology>::failure("levels " + std::to_string(levels) + " outside 0.." + std::to_string(kMaxLevels));
    auto topology = checkPolygonMesh(mesh);
    if (!topology) return topology;
    if (needsTriangles(scheme) && !mesh.allTriangles()) {
        for (std::size_t f = 0; f < mesh.faceCount(); ++f)
            if (mesh.faceSize(f) != 3)
                return Result<PolygonMeshTopology>::failure(std::string(schemeName(scheme)) + " subdivision needs a triangle mesh: face " + std::to_string(f) +
                                                            " has " + std::to_string(mesh.faceSize(f)) + " vertices");
    }
    if (needsTriangles(scheme) && levels > 0) {
        // Two triangles on the same three vertices (a closed pair, back to back) share all their
        // edges: the triangle schemes join the new edge vertices of both the same way, so the
        // refined mesh would use those edges three and four times (found by fuzz_meshes).
        std::vector<std::pair<std::array<std::uint32_t, 3>, std::size_t>> sorted(mesh.faceCount());
        for (std::size_t f = 0; f < mesh.faceCount(); ++f) {
            const auto face = mesh.face(f);
            std::array<std::uint32_t, 3> v{face[0], face[1], face[2]};
            std::sort(v.begin(), v.end());
            sorted[f] = {v, f};
        }
        std::sort(sorted.begin(), sorted.end());
        for (std::size_t k = 1; k < sorted.size(); ++k)
            if (sorted[k].first == sorted[k - 1].first)
                return Result<PolygonMeshTopology>::failure(std::string(schemeName(scheme)) + " subdivision cannot refine faces " +
                                                            std::to_string(sorted[k - 1].second) + " and " + std::to_string(sorted[k].second) +
                                                            ": two triangles on the same three vertices, back to back (the result would not be manifold)");
    }
    return topology;
}

/// Refuses a negative or NaN crease or corner sharpness, naming it.
Status checkSharpness(const SubdivisionOptions& options) {
    const auto badSharpness = [](double s) { return std::isnan(s) || s < 0; };
    for (std::size_t i = 0; i < options.creases.size(); ++i)
        if (badSharpness(options.creases[i].sharpness))
            return Status::failure("sharpness " + std::to_string(options.creases[i].sharpness) + " is negative or NaN", "crease " + std::to_string(i));
    for (std::size_t i = 0; i < options.corners.size(); ++i)
        if (badSharpness(options.corners[i].sharpness))
            return Status::failure("sharpness " + std::to_string(options.corners[i].sharpness) + " is negative or NaN", "corner " + std::to_string(i));
    return Ok{};
}

/// Refuses an @p estimate over @p budgetBytes (0: no limit) or beyond 32-bit indices.
Status checkSize(const Estimate& estimate, SubdivisionScheme scheme, int levels, std::size_t budgetBytes) {
    const std::string size = std::to_string(estimate.value.vertices) + " vertices, " + std::to_string(estimate.value.faces) + " faces";
    if (budgetBytes && estimate.bytes > double(budgetBytes))
        return Status::failure(std::string(schemeName(scheme)) + " subdivision to level " + std::to_string(levels) + " needs an estimated " +
                               mib(estimate.bytes) + " (" + size + "), over the memory budget of " + mib(double(budgetBytes)));
    if (estimate.vertices >= double(std::numeric_limits<std::uint32_t>::max()) || estimate.value.faces >= std::numeric_limits<std::uint32_t>::max() / 4)
        return Status::failure("subdivision to level " + std::to_string(levels) + " would make " + size + ", more than 32-bit indices hold");
    return Ok{};
}

}  // namespace

const char* schemeName(SubdivisionScheme scheme) {
    switch (scheme) {
    case SubdivisionScheme::CatmullClark: return "catmull-clark";
    case SubdivisionScheme::Loop: return "loop";
    case SubdivisionScheme::DooSabin: return "doo-sabin";
    case SubdivisionScheme::Butterfly: return "butterfly";
    case SubdivisionScheme::Sqrt3: return "sqrt3";
    }
    return "unknown";
}

Result<SubdivisionScheme> schemeFromName(const std::string& name) {
    std::string known;
    for (const auto scheme : kSchemes) {
        if (name == schemeName(scheme)) return scheme;
        known += (known.empty() ? "" : ", ") + std::string(schemeName(scheme));
    }
    return Result<SubdivisionScheme>::failure("unknown subdivision scheme '" + name + "' (known: " + known + ")");
}

PolygonMesh subdivisionCage(PolygonMesh mesh, SubdivisionScheme scheme, bool joinTriangles) {
    const bool quads = scheme == SubdivisionScheme::CatmullClark || scheme == SubdivisionScheme::DooSabin;
    if (quads && joinTriangles && mesh.faceCount() > 0 && mesh.allTriangles()) return joinCoplanarTriangles(mesh);
    return mesh;
}

Result<SubdivisionEstimate> estimateSubdivision(const PolygonMesh& mesh, SubdivisionScheme scheme, int levels) {
    const auto topology = checkForScheme(mesh, scheme, levels);
    if (!topology) return Result<SubdivisionEstimate>::failureFrom(topology);
    return estimateFrom(mesh, *topology, scheme, levels).value;
}

Result<PolygonMesh> subdivide(const PolygonMesh& mesh, SubdivisionScheme scheme, const SubdivisionOptions& options) {
    const auto topology = checkForScheme(mesh, scheme, options.levels);
    if (!topology) return Result<PolygonMesh>::failureFrom(topology);
    if (const Status sharpness = checkSharpness(options); !sharpness) return Result<PolygonMesh>::failureFrom(sharpness);
    const Status size = checkSize(estimateFrom(mesh, *topology, scheme, options.levels), scheme, options.levels, options.memoryBudgetBytes);
    if (!size) return Result<PolygonMesh>::failureFrom(size);
    if (options.levels == 0) return mesh;

    using Refine = Result<PolygonMesh> (*)(const PolygonMesh&, const SubdivisionOptions&);
    Refine refine = nullptr;
    switch (scheme) {
    case SubdivisionScheme::CatmullClark: refine = &detail::catmullClarkRefine; break;
    case SubdivisionScheme::Loop: refine = &detail::loopRefine; break;
    case SubdivisionScheme::DooSabin: refine = &detail::dooSabinRefine; break;
    case SubdivisionScheme::Butterfly: refine = &detail::butterflyRefine; break;
    case SubdivisionScheme::Sqrt3: refine = &detail::sqrt3Refine; break;
    }
    if (!refine) return Result<PolygonMesh>::failure("unknown subdivision scheme");
    Result<PolygonMesh> result = refine(mesh, options);
    if (result && !takesCreases(scheme) && (!options.creases.empty() || !options.corners.empty()))
        result.addWarning(std::string(schemeName(scheme)) + " subdivision ignores creases and corners");
    return result;
}

Result<PolygonMesh> subdivideAdaptive(const PolygonMesh& mesh, const SubdivisionOptions& options, int regularLevels) {
    using R = Result<PolygonMesh>;
    constexpr auto scheme = SubdivisionScheme::CatmullClark;
    const auto topology = checkForScheme(mesh, scheme, options.levels);
    if (!topology) return R::failureFrom(topology);
    if (regularLevels < 0 || regularLevels > options.levels)
        return R::failure("regular levels " + std::to_string(regularLevels) + " outside 0.." + std::to_string(options.levels) + " (the levels)");
    if (const Status sharpness = checkSharpness(options); !sharpness) return R::failureFrom(sharpness);
    if (regularLevels == options.levels) return subdivide(mesh, scheme, options);
    // The uniform part must fit before anything is allocated; the adaptive levels, never more
    // than uniform refinement to options.levels, are checked one by one only when that does not.
    const Status regular = checkSize(estimateFrom(mesh, *topology, scheme, regularLevels), scheme, regularLevels, options.memoryBudgetBytes);
    if (!regular) return R::failureFrom(regular);
    const bool uniformFits = checkSize(estimateFrom(mesh, *topology, scheme, options.levels), scheme, options.levels, options.memoryBudgetBytes).ok();
    return detail::catmullClarkAdaptiveRefine(mesh, options, regularLevels, uniformFits ? 0 : options.memoryBudgetBytes);
}

}  // namespace isolab::geom
