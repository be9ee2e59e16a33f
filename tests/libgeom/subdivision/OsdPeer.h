#pragma once
// OpenSubdiv Far as the peer of our Catmull-Clark and Loop (tests only): a Far::TopologyRefiner
// built from a PolygonMesh with its creases and corners (TopologyDescriptor), uniform refinement
// and PrimvarRefinerReal<double> interpolation, level by level, and Far's limit positions and
// tangents of the last level.

#include <cstdint>
#include <memory>
#include <vector>

#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>

#include "isolab/geom/PolygonMesh.h"
#include "isolab/geom/Subdivision.h"

namespace isolab::geom::test {

namespace osd = OpenSubdiv::Far;

/// A primvar for Far's interpolation: three doubles.
struct OsdPoint {
    double x = 0, y = 0, z = 0;
    void Clear(void* = nullptr) { x = y = z = 0; }
    void AddWithWeight(const OsdPoint& p, double w) {
        x += w * p.x;
        y += w * p.y;
        z += w * p.z;
    }
};

inline std::unique_ptr<osd::TopologyRefiner> osdRefiner(const PolygonMesh& mesh, SubdivisionScheme scheme, const SubdivisionOptions& options) {
    using Factory = osd::TopologyRefinerFactory<osd::TopologyDescriptor>;
    std::vector<int> sizes(mesh.faceCount());
    for (std::size_t f = 0; f < mesh.faceCount(); ++f) sizes[f] = int(mesh.faceSize(f));
    std::vector<osd::Index> verts(mesh.faceVertices.begin(), mesh.faceVertices.end());
    std::vector<osd::Index> creasePairs, cornerVerts;
    std::vector<float> creaseWeights, cornerWeights;
    for (const auto& c : options.creases) {
        creasePairs.push_back(osd::Index(c.a));
        creasePairs.push_back(osd::Index(c.b));
        creaseWeights.push_back(float(c.sharpness));
    }
    for (const auto& c : options.corners) {
        cornerVerts.push_back(osd::Index(c.vertex));
        cornerWeights.push_back(float(c.sharpness));
    }
    osd::TopologyDescriptor desc;
    desc.numVertices = int(mesh.vertexCount());
    desc.numFaces = int(mesh.faceCount());
    desc.numVertsPerFace = sizes.data();
    desc.vertIndicesPerFace = verts.data();
    desc.numCreases = int(creaseWeights.size());
    desc.creaseVertexIndexPairs = creasePairs.data();
    desc.creaseWeights = creaseWeights.data();
    desc.numCorners = int(cornerWeights.size());
    desc.cornerVertexIndices = cornerVerts.data();
    desc.cornerWeights = cornerWeights.data();
    OpenSubdiv::Sdc::Options sdc;
    sdc.SetVtxBoundaryInterpolation(options.boundary == BoundaryInterpolation::EdgeAndCorner
                                        ? OpenSubdiv::Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER
                                        : OpenSubdiv::Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
    const auto type = scheme == SubdivisionScheme::Loop ? OpenSubdiv::Sdc::SCHEME_LOOP : OpenSubdiv::Sdc::SCHEME_CATMARK;
    return std::unique_ptr<osd::TopologyRefiner>(Factory::Create(desc, Factory::Options(type, sdc)));
}

/// Far's uniform refinement of @p mesh to options.levels: the last level's vertices and faces.
/// With @p limit, its vertices are moved to their limit positions (PrimvarRefiner::Limit), and
/// @p tangents (if given) receives the two limit tangents per vertex.
inline PolygonMesh osdSubdivide(const PolygonMesh& mesh, SubdivisionScheme scheme, const SubdivisionOptions& options, bool limit = false,
                                std::vector<OsdPoint>* tan1 = nullptr, std::vector<OsdPoint>* tan2 = nullptr) {
    auto refiner = osdRefiner(mesh, scheme, options);
    osd::TopologyRefiner::UniformOptions uniform(options.levels);
    uniform.fullTopologyInLastLevel = limit;
    refiner->RefineUniform(uniform);
    std::vector<OsdPoint> src(mesh.vertexCount());
    for (std::size_t v = 0; v < mesh.vertexCount(); ++v) src[v] = {mesh.points[v].x, mesh.points[v].y, mesh.points[v].z};
    osd::PrimvarRefinerReal<double> primvar(*refiner);
    for (int level = 1; level <= options.levels; ++level) {
        std::vector<OsdPoint> dst(refiner->GetLevel(level).GetNumVertices());
        primvar.Interpolate(level, src, dst);
        src = std::move(dst);
    }
    if (limit) {
        std::vector<OsdPoint> dst(src.size()), t1(src.size()), t2(src.size());
        primvar.Limit(src, dst, t1, t2);
        src = std::move(dst);
        if (tan1) *tan1 = std::move(t1);
        if (tan2) *tan2 = std::move(t2);
    }
    PolygonMesh out;
    for (const auto& p : src) out.points.emplace_back(p.x, p.y, p.z);
    const auto& last = refiner->GetLevel(options.levels);
    for (int f = 0; f < last.GetNumFaces(); ++f) {
        const auto fv = last.GetFaceVertices(f);
        std::vector<std::uint32_t> face(fv.begin(), fv.end());
        out.addFace(face);
    }
    return out;
}

}  // namespace isolab::geom::test
