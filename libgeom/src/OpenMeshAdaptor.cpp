#include <cmath>
#include <string>

#include "isolab/geom/Mesh.h"

namespace isolab::geom {

OpenMesh::FPropHandleT<int> ensureMaterialProperty(Mesh& mesh) {
    OpenMesh::FPropHandleT<int> handle;
    if (!mesh.get_property_handle(handle, kMaterialPropertyName)) {
        mesh.add_property(handle, kMaterialPropertyName);
        for (const auto f : mesh.faces()) mesh.property(handle, f) = 0;
    }
    return handle;
}

std::optional<OpenMesh::FPropHandleT<int>> materialProperty(const Mesh& mesh) {
    OpenMesh::FPropHandleT<int> handle;
    if (mesh.get_property_handle(handle, kMaterialPropertyName)) return handle;
    return std::nullopt;
}

bool hasVertexColours(const Mesh& mesh) {
    OpenMesh::MPropHandleT<bool> handle;
    return mesh.get_property_handle(handle, kVertexColoursPropertyName) && mesh.property(handle);
}

void setHasVertexColours(Mesh& mesh, bool coloured) {
    OpenMesh::MPropHandleT<bool> handle;
    if (!mesh.get_property_handle(handle, kVertexColoursPropertyName)) {
        if (!coloured) return;
        mesh.add_property(handle, kVertexColoursPropertyName);
    }
    mesh.property(handle) = coloured;
}

Mesh toOpenMesh(const TriangleMesh& input, MeshConversionReport* report) {
    MeshConversionReport local;
    MeshConversionReport& r = report ? *report : local;
    r = {};

    Mesh mesh;
    const std::size_t vertexCount = input.positions.size();
    mesh.reserve(vertexCount, input.triangles.size() * 3 / 2 + 3, input.triangles.size());
    for (const auto& p : input.positions) mesh.add_vertex(Mesh::Point(p[0], p[1], p[2]));
    if (input.hasColours()) {
        for (std::size_t i = 0; i < vertexCount; ++i) {
            const auto& c = input.colours[i];
            mesh.set_color(Mesh::VertexHandle(static_cast<int>(i)), Mesh::Color(c[0], c[1], c[2]));
        }
        setHasVertexColours(mesh, true);
    }

    const auto note = [&r](std::size_t index) {
        if (r.droppedTriangleIndices.size() < MeshConversionReport::kMaxListed)
            r.droppedTriangleIndices.push_back(static_cast<std::uint32_t>(index));
    };
    for (std::size_t i = 0; i < input.triangles.size(); ++i) {
        const auto& t = input.triangles[i];
        if (t[0] >= vertexCount || t[1] >= vertexCount || t[2] >= vertexCount || t[0] == t[1] ||
            t[1] == t[2] || t[0] == t[2]) {
            ++r.invalidTriangles;
            note(i);
            continue;
        }
        const auto f = mesh.add_face(Mesh::VertexHandle(static_cast<int>(t[0])),
                                     Mesh::VertexHandle(static_cast<int>(t[1])),
                                     Mesh::VertexHandle(static_cast<int>(t[2])));
        if (!f.is_valid()) {
            ++r.rejectedTriangles;
            note(i);
            continue;
        }
        for (const auto h : f.halfedges()) {
            if (!input.hasCornerNormals()) {
                mesh.set_normal(h, Mesh::Normal(0, 0, 0));  // OpenMesh leaves them uninitialised
                continue;
            }
            const auto to = static_cast<std::uint32_t>(h.to().idx());
            const int c = to == t[0] ? 0 : to == t[1] ? 1 : 2;
            const auto& n = input.cornerNormals[i][static_cast<std::size_t>(c)];
            mesh.set_normal(h, Mesh::Normal(n[0], n[1], n[2]));
        }
    }
    for (const auto h : mesh.halfedges())
        if (h.is_boundary()) mesh.set_normal(h, Mesh::Normal(0, 0, 0));

    mesh.update_face_normals();
    if (input.hasNormals()) {
        for (std::size_t i = 0; i < vertexCount; ++i) {
            const auto& n = input.normals[i];
            mesh.set_normal(Mesh::VertexHandle(static_cast<int>(i)), Mesh::Normal(n[0], n[1], n[2]));
        }
    } else {
        mesh.update_vertex_normals();
    }
    return mesh;
}

Result<Mesh> convertToOpenMesh(const TriangleMesh& input) {
    MeshConversionReport report;
    Mesh mesh = toOpenMesh(input, &report);
    if (report.droppedTriangles() == 0) return mesh;

    std::string message = std::to_string(report.droppedTriangles()) + " of " +
                          std::to_string(input.triangles.size()) + " triangles dropped (" +
                          std::to_string(report.invalidTriangles) + " with invalid indices, " +
                          std::to_string(report.rejectedTriangles) +
                          " non-manifold or inconsistently wound); first:";
    for (std::size_t i = 0; i < report.droppedTriangleIndices.size() && i < 10; ++i)
        (message += ' ') += std::to_string(report.droppedTriangleIndices[i]);
    std::vector<Diagnostic> warnings{{Severity::Warning, std::move(message), "toOpenMesh"}};
    return Result<Mesh>(std::move(mesh), std::move(warnings));
}

TriangleMesh fromOpenMesh(const Mesh& mesh, bool withNormals) {
    TriangleMesh out;
    const bool skipDeleted = mesh.has_vertex_status() || mesh.has_face_status();
    const auto vertexDeleted = [&mesh](Mesh::VertexHandle v) {
        return mesh.has_vertex_status() && mesh.status(v).deleted();
    };
    const auto faceDeleted = [&mesh](Mesh::FaceHandle f) {
        return mesh.has_face_status() && mesh.status(f).deleted();
    };

    // Renumber the surviving vertices in order (identity when nothing is deleted).
    std::vector<std::uint32_t> newIndex;
    if (skipDeleted) newIndex.assign(mesh.n_vertices(), UINT32_MAX);
    out.positions.reserve(mesh.n_vertices());
    withNormals = withNormals && mesh.has_vertex_normals();
    if (withNormals) out.normals.reserve(mesh.n_vertices());
    const bool withColours = mesh.has_vertex_colors() && hasVertexColours(mesh);
    if (withColours) out.colours.reserve(mesh.n_vertices());
    for (const auto v : mesh.vertices()) {
        if (vertexDeleted(v)) continue;
        if (skipDeleted) newIndex[static_cast<std::size_t>(v.idx())] = static_cast<std::uint32_t>(out.positions.size());
        const auto& p = mesh.point(v);
        out.positions.push_back({static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2])});
        if (withNormals) {
            const auto& n = mesh.normal(v);
            out.normals.push_back({static_cast<float>(n[0]), static_cast<float>(n[1]), static_cast<float>(n[2])});
        }
        if (withColours) {
            const auto& c = mesh.color(v);
            out.colours.push_back({c[0], c[1], c[2]});
        }
    }

    out.triangles.reserve(mesh.n_faces());
    std::vector<std::uint32_t> corners;
    // Half-edge normals (zero: "the vertex normal") become corner normals where one differs.
    std::vector<std::array<float, 3>> cornerNormal;
    std::vector<std::array<std::array<float, 3>, 3>> cornerNormals;
    bool creased = false;
    for (const auto f : mesh.faces()) {
        if (faceDeleted(f)) continue;
        corners.clear();
        cornerNormal.clear();
        for (const auto h : f.halfedges()) {
            const auto v = h.to();
            const auto i = static_cast<std::uint32_t>(v.idx());
            corners.push_back(skipDeleted ? newIndex[i] : i);
            if (!withNormals) continue;
            // Only unit half-edge normals count (zero means "the vertex normal"; half-edges that
            // editing operations add without one are not trusted).
            auto n = mesh.normal(h);
            const auto& vn = mesh.normal(v);
            if (!(std::abs(n.sqrnorm() - 1) < 1e-6)) n = vn;
            else if ((n - vn).sqrnorm() > 1e-12) creased = true;
            cornerNormal.push_back({static_cast<float>(n[0]), static_cast<float>(n[1]), static_cast<float>(n[2])});
        }
        for (std::size_t k = 2; k < corners.size(); ++k) {
            out.triangles.push_back({corners[0], corners[k - 1], corners[k]});
            if (withNormals) cornerNormals.push_back({cornerNormal[0], cornerNormal[k - 1], cornerNormal[k]});
        }
    }
    if (creased) out.cornerNormals = std::move(cornerNormals);
    return out;
}

}  // namespace isolab::geom
