// Doo-Sabin subdivision (Doo and Sabin 1978; course notes 7.2, Figure 18 and equations 118/119).
//
// Each corner (f, v) of the mesh becomes a new vertex, a blend of face f's k vertices with the
// weights alpha_0 = 1/4 + 5/(4k) on v and alpha_i = (3 + 2 cos(2 i pi / k)) / (4k) on the vertex i
// steps away (9:3:3:1 / 16 for quads). The new mesh has three kinds of faces:
// - an F-face per face: its corners' new vertices, the face shrunk;
// - an E-face per interior edge: the quad of the four new vertices at its two ends;
// - a V-face per interior vertex: the new vertices of its corners, in fan order.
// Boundary rule (as CGAL's DQQ refinement in Subdivision_method_3): a boundary edge makes no
// E-face and a boundary vertex no V-face, so the surface pulls away from the old boundary and the
// new boundary runs along the F-faces and E-faces. The limit of a regular quad grid is the uniform
// biquadratic B-spline of its control net (the tensor product of Chaikin).

#include "Schemes.h"

#include <cmath>
#include <numbers>
#include <numeric>
#include <vector>

#include "SchemeSupport.h"

namespace isolab::geom::detail {

using namespace schemes;

namespace {

/// The size after one step, from the corner statistics (see sizes()).
struct DooSabinCounts {
    std::size_t faces, corners, boundaryEdges, boundaryCorners, interiorVertices;
};

/// F' = F + E_interior + V_interior, V' = C, C' = C + 4 E_interior + C_interior; on the boundary
/// the E-face sides at boundary vertices join the F-face sides: Eb' = Cb, and the new boundary
/// vertices (the corners at old boundary vertices) carry Cb' = 3 Cb - 2 Eb corners.
DooSabinCounts step(const DooSabinCounts& m) {
    const std::size_t interiorEdges = (m.corners - m.boundaryEdges) / 2;
    const std::size_t interiorCorners = m.corners - m.boundaryCorners;
    return {m.faces + interiorEdges + m.interiorVertices, m.corners + 4 * interiorEdges + interiorCorners, m.boundaryCorners,
            3 * m.boundaryCorners - 2 * m.boundaryEdges, interiorCorners};
}

PolygonMesh refineOnce(const PolygonMesh& mesh, const CornerTopology& topo) {
    PolygonMesh out;
    const std::size_t nc = mesh.faceVertices.size();
    out.points.resize(nc);
    std::vector<double> alpha;
    for (std::size_t f = 0; f < mesh.faceCount(); ++f) {
        const auto face = mesh.face(f);
        const std::size_t k = face.size();
        alpha.resize(k);
        for (std::size_t i = 0; i < k; ++i)
            alpha[i] = i == 0 ? 0.25 + 5.0 / (4.0 * static_cast<double>(k))
                              : (3 + 2 * std::cos(2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(k))) / (4.0 * static_cast<double>(k));
        for (std::size_t i = 0; i < k; ++i) {
            Stencil s{mesh.points[face[i]], {}};
            for (std::size_t j = 1; j < k; ++j) s.add(mesh.points[face[(i + j) % k]], alpha[j]);
            out.points[mesh.faceStarts[f] + i] = s.point();
        }
    }
    // F-faces: the corners of each face, in order (new vertex c is corner c).
    out.faceStarts = mesh.faceStarts;
    out.faceVertices.resize(nc);
    std::iota(out.faceVertices.begin(), out.faceVertices.end(), 0u);
    // E-faces: edge a -> b is corner c in f, b -> a corner d in g; the quad (f,b) (f,a) (g,a) (g,b)
    // runs against both F-faces.
    for (std::uint32_t c = 0; c < nc; ++c) {
        const std::uint32_t d = topo.opposite(c);
        if (d == kNoCorner || d < c) continue;
        out.addFace({topo.next(c), c, topo.next(d), d});
    }
    // V-faces: the corners of an interior vertex in fan order, which runs against the E-faces.
    for (std::uint32_t v = 0; v < mesh.vertexCount(); ++v) {
        if (topo.fanStart(v) == kNoCorner || topo.boundaryVertex(v)) continue;
        out.addFace(topo.fan(v));
    }
    return out;
}

}  // namespace

Result<PolygonMesh> dooSabinRefine(const PolygonMesh& mesh, const SubdivisionOptions& options) {
    const auto sizes = [&](const CornerTopology& topo) -> Result<std::vector<LevelSize>> {
        // Two faces sharing both edges at an interior vertex would make a two-sided V-face.
        for (std::uint32_t v = 0; v < mesh.vertexCount(); ++v)
            if (!topo.boundaryVertex(v) && topo.fanStart(v) != kNoCorner && topo.fan(v).size() < 3)
                return Result<std::vector<LevelSize>>::failure("interior vertex of valence 2: its Doo-Sabin vertex face would have 2 sides",
                                                               "vertex " + std::to_string(v));
        DooSabinCounts counts{mesh.faceCount(), mesh.faceVertices.size(), topo.boundaryEdges(), topo.boundaryCorners(), topo.interiorVertices()};
        std::vector<LevelSize> out{{mesh.vertexCount(), mesh.faceCount(), mesh.faceVertices.size()}};
        for (int l = 0; l < options.levels; ++l) {
            const std::size_t vertices = counts.corners;
            counts = step(counts);
            out.push_back({vertices, counts.faces, counts.corners});
        }
        return out;
    };
    return refineScheme(mesh, options, "doo-sabin", false, sizes,
                        [](const PolygonMesh& m, const CornerTopology& topo, int) { return refineOnce(m, topo); });
}

}  // namespace isolab::geom::detail
