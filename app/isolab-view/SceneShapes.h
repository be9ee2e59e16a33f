#pragma once
/// @file SceneShapes.h
/// @brief Internal to SceneLoader: reading a node's properties through SceneQuery (a wrong kind is
/// thrown as a QueryError) and the meshes of the shapes isolab-view tessellates itself (SceneShapes.cpp).

#include <string>
#include <vector>

#include "isolab/geom/Result.h"
#include "isolab/geom/TriangleMesh.h"
#include "isolab/plugin/Scene.h"
#include "isolab/plugin/SceneQuery.h"

namespace isolab::view::detail {

// --- property access: SceneQuery's readers (typed or as JSON kept them; another kind is an error,
// thrown as a QueryError and returned by drawableScene as the query's diagnostic) ---

struct QueryError {
    Diagnostic diagnostic;
};

template <class T>
T take(Result<T> r) {
    if (!r) {
        for (const auto& d : r.diagnostics())
            if (d.severity == Severity::Error) throw QueryError{d};
        throw QueryError{{Severity::Error, r.errorText(), {}}};
    }
    return std::move(*r);
}

inline double real(const plugin::Node& n, const std::string& key, double fallback) { return take(plugin::realProperty(n, key, fallback)); }
inline std::vector<double> listOf(const plugin::Node& n, const std::string& key) { return take(plugin::listProperty(n, key)); }
inline plugin::Vec3 vec3(const plugin::Node& n, const std::string& key, plugin::Vec3 fallback) { return take(plugin::vec3Property(n, key, fallback)); }
inline std::string text(const plugin::Node& n, const std::string& key, const std::string& fallback) { return take(plugin::textProperty(n, key, fallback)); }

// --- shapes (SceneShapes.cpp) ---

/// For tessellations without corner normals (TriangleMesh::cornerNormals; finishMeshSet unwelds those).
/// Splits vertices at creases (box edges, cap rims, the cone apex): where a face's normal is more
/// than 30 degrees from the shared vertex normal, that corner gets a vertex of its own whose normal
/// is the mean of the faces round the vertex within 30 degrees of the face (and the vertex's colour,
/// when the mesh has colours). libgeom's primitives
/// share such vertices (watertight, with averaged normals), which Phong shading shows as rounded.
void splitCreases(geom::TriangleMesh& mesh);

/// A raytracer.polygon node triangulated by ear clipping, in its plane (Newell's normal).
Result<geom::TriangleMesh> polygonMesh(const plugin::Node& n);

}  // namespace isolab::view::detail
