#include <catch2/catch.hpp>

#include "TestMeshes.h"
#include "isolab/geom/Mesh.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/geom/MeshTransform.h"
#include "isolab/geom/Primitives.h"

using namespace isolab::geom;
using namespace isolab::geom::test;

namespace {

std::size_t openMeshBoundaryEdges(const Mesh& mesh) {
    std::size_t n = 0;
    for (const auto e : mesh.edges()) n += mesh.is_boundary(e) ? 1 : 0;
    return n;
}

}  // namespace

TEST_CASE("toOpenMesh: boundary edge count agrees with analyseTopology on an open mesh", "[libgeom][openmesh]") {
    TriangleMesh open = uvSphere(10, 12, 24);
    // Remove the northern cap and a band of quads: a mesh with two boundary loops.
    open.triangles.erase(open.triangles.begin(), open.triangles.begin() + 24 + 10);
    const MeshTopology topo = analyseTopology(open);
    REQUIRE(topo.boundaryEdges > 0);
    MeshConversionReport report;
    const Mesh mesh = toOpenMesh(open, &report);
    CHECK(report.droppedTriangles() == 0);
    CHECK(mesh.n_faces() == open.triangles.size());
    CHECK(mesh.n_edges() == topo.edges);
    CHECK(openMeshBoundaryEdges(mesh) == topo.boundaryEdges);

    const TriangleMesh box1 = [] {
        TriangleMesh m = box({0, 0, 0}, {1, 1, 1});
        m.triangles.resize(10);
        return m;
    }();
    CHECK(openMeshBoundaryEdges(toOpenMesh(box1)) == analyseTopology(box1).boundaryEdges);
}

TEST_CASE("toOpenMesh/fromOpenMesh: a closed mesh round trips with its vertices and faces", "[libgeom][openmesh]") {
    const TriangleMesh sphere = uvSphere(3, 8, 16, {10, 20, 30});
    const Mesh mesh = toOpenMesh(sphere);
    CHECK(mesh.n_vertices() == sphere.positions.size());
    CHECK(mesh.n_faces() == sphere.triangles.size());
    for (const auto v : mesh.vertices()) CHECK_FALSE(mesh.is_boundary(v));
    // Copied vertex normals.
    CHECK(mesh.normal(Mesh::VertexHandle(0))[2] == Approx(1.0));

    const TriangleMesh back = fromOpenMesh(mesh);
    CHECK(back.positions == sphere.positions);
    CHECK(back.normals == sphere.normals);
    REQUIRE(back.triangles.size() == sphere.triangles.size());
    // OpenMesh may start a face at another corner: compare up to rotation.
    bool same = true;
    for (std::size_t f = 0; f < back.triangles.size(); ++f) {
        auto t = back.triangles[f];
        const auto& o = sphere.triangles[f];
        while (t[0] != o[0] && (std::rotate(t.begin(), t.begin() + 1, t.end()), t != back.triangles[f])) {}
        same = same && t == o;
    }
    CHECK(same);
    CHECK(enclosedVolumeMm3(back) == Approx(enclosedVolumeMm3(sphere)));
}

TEST_CASE("toOpenMesh: non-manifold and invalid triangles are counted, not silently dropped", "[libgeom][openmesh]") {
    TriangleMesh mesh = threeTrianglesOnOneEdge();
    mesh.triangles.push_back({2, 2, 3});  // degenerate
    mesh.triangles.push_back({0, 1, 9});  // a vertex that does not exist
    MeshConversionReport report;
    const Mesh om = toOpenMesh(mesh, &report);
    CHECK(report.rejectedTriangles == 1);  // the third face on edge (0, 1)
    CHECK(report.invalidTriangles == 2);
    CHECK(report.droppedTriangleIndices == std::vector<std::uint32_t>{2, 3, 4});
    CHECK(om.n_faces() == 2);
    CHECK(om.n_vertices() == 5);

    const auto converted = convertToOpenMesh(mesh);
    REQUIRE(converted);
    REQUIRE(converted.diagnostics().size() == 1);
    CHECK(converted.diagnostics()[0].severity == isolab::Severity::Warning);
    CHECK_THAT(converted.diagnostics()[0].message, Catch::Contains("3 of 5 triangles dropped"));

    const auto clean = convertToOpenMesh(octahedron());
    REQUIRE(clean);
    CHECK(clean.diagnostics().empty());
}

TEST_CASE("fromOpenMesh: deleted elements are skipped and vertices renumbered", "[libgeom][openmesh]") {
    Mesh mesh = toOpenMesh(box({0, 0, 0}, {1, 1, 1}));
    mesh.delete_vertex(Mesh::VertexHandle(7));  // removes the faces around the corner too
    const TriangleMesh flat = fromOpenMesh(mesh, false);
    CHECK(flat.positions.size() == 7);
    CHECK(flat.triangles.size() == 12 - 6);
    CHECK(flat.normals.empty());
    for (const auto& t : flat.triangles)
        for (auto v : t) CHECK(v < 7);
}

TEST_CASE("materialProperty: added on demand, zero for every face", "[libgeom][openmesh]") {
    Mesh mesh = toOpenMesh(tetrahedron());
    CHECK_FALSE(materialProperty(mesh));
    const auto handle = ensureMaterialProperty(mesh);
    REQUIRE(materialProperty(mesh));
    CHECK(*materialProperty(mesh) == handle);
    for (const auto f : mesh.faces()) CHECK(mesh.property(handle, f) == 0);
    mesh.property(handle, Mesh::FaceHandle(2)) = 5;
    CHECK(mesh.property(ensureMaterialProperty(mesh), Mesh::FaceHandle(2)) == 5);
}

TEST_CASE("OpenMesh core: corner normals travel as half-edge normals and back", "[libgeom][openmesh]") {
    const TriangleMesh box = isolab::geom::box({.halfX = 1, .halfY = 2, .halfZ = 3, .subdivisions = 1});
    REQUIRE(box.hasCornerNormals());
    const auto mesh = convertToOpenMesh(box);
    REQUIRE(mesh);
    REQUIRE(mesh->has_halfedge_normals());
    // Each face's half-edges carry that face's normal at the vertex they point to.
    for (const auto f : mesh->faces())
        for (const auto h : f.halfedges()) CHECK((mesh->normal(h) - mesh->normal(f)).norm() < 1e-6);
    const TriangleMesh back = fromOpenMesh(*mesh);
    CHECK(back.triangles == box.triangles);
    CHECK(back.cornerNormals == box.cornerNormals);
    CHECK(back.normals == box.normals);
    // Without corner normals nothing is invented.
    const TriangleMesh smooth = fromOpenMesh(*convertToOpenMesh(isolab::geom::uvSphere({.radius = 1})));
    CHECK_FALSE(smooth.hasCornerNormals());
}

TEST_CASE("transformMesh: corner normals by the inverse transpose, reflections keep them with their corners", "[libgeom][openmesh]") {
    TriangleMesh box = isolab::geom::box({.halfX = 1, .halfY = 1, .halfZ = 1, .subdivisions = 1});
    transformMesh(box, Transform::scale(-2, 1, 3));  // a reflection: windings flip
    REQUIRE(box.hasCornerNormals());
    for (std::size_t t = 0; t < box.triangleCount(); ++t) {
        const auto& f = box.triangles[t];
        const auto p = [&](int k) { const auto& q = box.positions[f[static_cast<std::size_t>(k)]]; return Vec3d{q[0], q[1], q[2]}; };
        const Vec3d fn = normalized(cross(p(1) - p(0), p(2) - p(0)));
        for (int k = 0; k < 3; ++k) {
            const auto& n = box.cornerNormals[t][static_cast<std::size_t>(k)];
            CHECK(dot(Vec3d{n[0], n[1], n[2]}, fn) == Approx(1).epsilon(1e-6));
        }
    }
}
