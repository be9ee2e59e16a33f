// Mesh CSG through OpenVDB narrow-band level sets (course notes 8.2). OpenVDB stays in this file.
#include "isolab/geom/MeshCsg.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <string>
#include <vector>

#include <openvdb/openvdb.h>
#include <openvdb/tools/Composite.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/VolumeToMesh.h>

#include "isolab/geom/CsgTree.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/geom/MeshNormals.h"
#include "isolab/geom/SelfIntersection.h"

namespace isolab::geom {

namespace {

void initialiseOpenVdb() {
    static std::once_flag once;
    std::call_once(once, [] { openvdb::initialize(); });
}

Status checkOptions(const CsgOptions& o) {
    if (!(o.voxelSizeMm > 0) || !std::isfinite(o.voxelSizeMm))
        return Status::failure("the voxel size must be positive, got " + std::to_string(o.voxelSizeMm), "voxel_size");
    if (!(o.halfBandVoxels >= 2)) return Status::failure("the narrow band must be at least 2 voxels wide", "half_band");
    if (!(o.adaptivity >= 0 && o.adaptivity <= 1)) return Status::failure("adaptivity must be in [0, 1]", "adaptivity");
    return Ok{};
}

/// Narrow-band voxels the mesh's level set will hold, roughly: area / voxel² per layer.
Status checkSize(const TriangleMesh& m, const CsgOptions& o, const std::string& name) {
    const double voxels = surfaceAreaMm2(m) / (o.voxelSizeMm * o.voxelSizeMm) * 2 * o.halfBandVoxels;
    if (voxels > static_cast<double>(o.maxActiveVoxels))
        return Status::failure("about " + std::to_string(static_cast<long long>(voxels)) + " voxels at " +
                                   std::to_string(o.voxelSizeMm) + " mm exceed the limit of " +
                                   std::to_string(o.maxActiveVoxels) + "; use a larger voxel size",
                               name);
    return Ok{};
}

openvdb::FloatGrid::Ptr levelSet(const TriangleMesh& m, const openvdb::math::Transform& xform, double halfBand) {
    std::vector<openvdb::Vec3s> points;
    points.reserve(m.positions.size());
    for (const auto& p : m.positions) points.emplace_back(p[0], p[1], p[2]);
    std::vector<openvdb::Vec3I> triangles;
    triangles.reserve(m.triangles.size());
    for (const auto& t : m.triangles) triangles.emplace_back(t[0], t[1], t[2]);
    return openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(xform, points, triangles, static_cast<float>(halfBand));
}

void combine(openvdb::FloatGrid& a, openvdb::FloatGrid& b, CsgOperation op) {
    // The composite operations consume b (left empty) and leave the result in a.
    switch (op) {
        case CsgOperation::Union: openvdb::tools::csgUnion(a, b); break;
        case CsgOperation::Intersection: openvdb::tools::csgIntersection(a, b); break;
        case CsgOperation::Difference: openvdb::tools::csgDifference(a, b); break;
    }
}

CsgMesh meshFromGrid(const openvdb::FloatGrid& grid, const CsgOptions& o) {
    std::vector<openvdb::Vec3s> points;
    std::vector<openvdb::Vec3I> triangles;
    std::vector<openvdb::Vec4I> quads;
    // Flat faces on voxel planes (integer-mm caps at 1 mm voxels) give signed distances of exactly 0
    // at grid points, where volumeToMesh puts several vertices on one point (zero-area triangles).
    // An iso value a ten-thousandth of a voxel off zero breaks those ties.
    const double isoValue = 1e-4 * o.voxelSizeMm;
    openvdb::tools::volumeToMesh(grid, points, triangles, quads, isoValue, o.adaptivity);
    CsgMesh out;
    TriangleMesh& m = out.mesh;
    m.positions.reserve(points.size());
    for (const auto& p : points) m.positions.push_back({p.x(), p.y(), p.z()});
    m.triangles.reserve(triangles.size() + 2 * quads.size());
    for (const auto& t : triangles) m.triangles.push_back({t[0], t[1], t[2]});
    const auto d2 = [&](unsigned a, unsigned b) { return (points[a] - points[b]).lengthSqr(); };
    for (const auto& q : quads) {
        // Split along the shorter diagonal (better-shaped triangles).
        if (d2(q[0], q[2]) <= d2(q[1], q[3])) {
            m.triangles.push_back({q[0], q[1], q[2]});
            m.triangles.push_back({q[0], q[2], q[3]});
        } else {
            m.triangles.push_back({q[0], q[1], q[3]});
            m.triangles.push_back({q[1], q[2], q[3]});
        }
    }
    // volumeToMesh's winding is the opposite of ours (inside negative): make the result outward.
    if (enclosedVolumeMm3(m) < 0)
        for (auto& t : m.triangles) std::swap(t[1], t[2]);
    computeVertexNormals(m);
    out.voxelSizeMm = o.voxelSizeMm;
    out.errorBoundMm = std::sqrt(3.0) / 2 * o.voxelSizeMm;
    return out;
}

}  // namespace

Result<CsgMesh> meshCsg(const TriangleMesh& a, const TriangleMesh& b, CsgOperation operation, const CsgOptions& options) {
    if (auto ok = checkOptions(options); !ok) return Result<CsgMesh>::failureFrom(ok);
    if (options.checkInputs) {
        if (auto ok = checkSolid(a, "mesh A"); !ok) return Result<CsgMesh>::failureFrom(ok);
        if (auto ok = checkSolid(b, "mesh B"); !ok) return Result<CsgMesh>::failureFrom(ok);
    }
    if (auto ok = checkSize(a, options, "mesh A"); !ok) return Result<CsgMesh>::failureFrom(ok);
    if (auto ok = checkSize(b, options, "mesh B"); !ok) return Result<CsgMesh>::failureFrom(ok);
    initialiseOpenVdb();
    const auto xform = openvdb::math::Transform::createLinearTransform(options.voxelSizeMm);
    auto ga = levelSet(a, *xform, options.halfBandVoxels);
    auto gb = levelSet(b, *xform, options.halfBandVoxels);
    combine(*ga, *gb, operation);
    CsgMesh out = meshFromGrid(*ga, options);
    if (out.mesh.triangles.empty()) {
        Result<CsgMesh> r(std::move(out));
        r.addWarning("the result is empty", "csg");
        return r;
    }
    return out;
}

namespace {

Result<openvdb::FloatGrid::Ptr> treeGrid(const CsgNode& node, const CsgTreeOptions& options,
                                         const openvdb::math::Transform& xform, std::size_t& leafIndex) {
    using R = Result<openvdb::FloatGrid::Ptr>;
    if (const CsgLeaf* leaf = node.asLeaf()) {
        const std::string name = "leaf " + std::to_string(leafIndex++);
        const TriangleMesh mesh = tessellateLeaf(*leaf, options.chordErrorFraction * options.csg.voxelSizeMm);
        if (std::holds_alternative<CsgMeshShape>(leaf->shape) && options.csg.checkInputs)
            if (auto ok = checkSolid(mesh, name + " (mesh)"); !ok) return R::failureFrom(ok);
        if (mesh.triangles.empty()) return R::failure("the leaf has no surface", name);
        if (auto ok = checkSize(mesh, options.csg, name); !ok) return R::failureFrom(ok);
        return levelSet(mesh, xform, options.csg.halfBandVoxels);
    }
    const CsgOperationNode& op = *node.asOperation();
    auto left = treeGrid(*op.left, options, xform, leafIndex);
    if (!left) return left;
    auto right = treeGrid(*op.right, options, xform, leafIndex);
    if (!right) return right;
    combine(**left, **right, op.operation);
    return left;
}

}  // namespace

Result<CsgMesh> meshFromCsgTree(const CsgNode& root, const CsgTreeOptions& options) {
    if (auto ok = checkOptions(options.csg); !ok) return Result<CsgMesh>::failureFrom(ok);
    initialiseOpenVdb();
    const auto xform = openvdb::math::Transform::createLinearTransform(options.csg.voxelSizeMm);
    std::size_t leafIndex = 0;
    auto grid = treeGrid(root, options, *xform, leafIndex);
    if (!grid) return Result<CsgMesh>::failureFrom(grid);
    CsgMesh out = meshFromGrid(**grid, options.csg);
    // The tessellation adds its chord error to the voxel error.
    out.errorBoundMm += options.chordErrorFraction * options.csg.voxelSizeMm;
    return out;
}

}  // namespace isolab::geom
