// isolab-view's own tessellations of scene nodes: libgeom primitives (creases split for shading), ray-tracer polygons, payload checks.
#include "SceneShapes.h"

#include <algorithm>
#include <cmath>

#include "isolab/geom/Primitives.h"
#include "isolab/geom/Sweep.h"

namespace isolab::view::detail {

using plugin::Node;

namespace {

std::array<float, 3> toFloat(const geom::Point3& p) {
    return {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)};
}

}  // namespace

/// For tessellations without corner normals (TriangleMesh::cornerNormals; finishMeshSet unwelds those).
/// Splits vertices at creases (box edges, cap rims, the cone apex): where a face's normal is more
/// than 30 degrees from the shared vertex normal, that corner gets a vertex of its own whose normal
/// is the mean of the faces round the vertex within 30 degrees of the face. libgeom's primitives
/// share such vertices (watertight, with averaged normals), which Phong shading shows as rounded.
void splitCreases(geom::TriangleMesh& mesh) {
    if (!mesh.hasNormals()) return;
    const bool colours = mesh.hasColours();
    using V = std::array<double, 3>;
    const auto faceNormal = [&](const std::array<std::uint32_t, 3>& t) {
        const auto& a = mesh.positions[t[0]];
        const auto& b = mesh.positions[t[1]];
        const auto& c = mesh.positions[t[2]];
        const V u{double(b[0]) - a[0], double(b[1]) - a[1], double(b[2]) - a[2]};
        const V w{double(c[0]) - a[0], double(c[1]) - a[1], double(c[2]) - a[2]};
        return V{u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};  // area-weighted
    };
    const auto unit = [](V v) {
        const double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        return l > 0 ? V{v[0] / l, v[1] / l, v[2] / l} : V{0, 0, 0};
    };
    const auto dotv = [](const V& a, const V& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
    const double cosLimit = std::cos(30.0 * 3.14159265358979 / 180.0);
    std::vector<V> faceN(mesh.triangles.size()), faceUnit(mesh.triangles.size());
    std::vector<std::vector<std::uint32_t>> around(mesh.vertexCount());
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
        faceN[f] = faceNormal(mesh.triangles[f]);
        faceUnit[f] = unit(faceN[f]);
        for (std::uint32_t v : mesh.triangles[f]) around[v].push_back(static_cast<std::uint32_t>(f));
    }
    std::map<std::pair<std::uint32_t, std::array<long long, 3>>, std::uint32_t> made;
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
        for (auto& corner : mesh.triangles[f]) {
            const std::uint32_t v = corner;
            const auto& vn = mesh.normals[v];
            if (dotv(faceUnit[f], {vn[0], vn[1], vn[2]}) >= cosLimit) continue;
            V sum{0, 0, 0};
            for (std::uint32_t g : around[v])
                if (dotv(faceUnit[f], faceUnit[g]) >= cosLimit)
                    for (int i = 0; i < 3; ++i) sum[static_cast<std::size_t>(i)] += faceN[g][static_cast<std::size_t>(i)];
            const V n = unit(sum);
            const std::array<long long, 3> key{std::llround(n[0] * 1e5), std::llround(n[1] * 1e5), std::llround(n[2] * 1e5)};
            auto [it, fresh] = made.try_emplace({v, key}, static_cast<std::uint32_t>(mesh.positions.size()));
            if (fresh) {
                const auto p = mesh.positions[v];
                mesh.positions.push_back(p);
                mesh.normals.push_back({static_cast<float>(n[0]), static_cast<float>(n[1]), static_cast<float>(n[2])});
                if (colours) {
                    const auto rgb = mesh.colours[v];
                    mesh.colours.push_back(rgb);
                }
            }
            corner = it->second;
        }
}

// --- ray tracer types ---

Result<geom::TriangleMesh> polygonMesh(const Node& n) {
    const auto coords = listOf(n, "points");
    std::vector<geom::Point3> pts;
    if (coords.size() % 3 == 0) {
        for (std::size_t i = 0; i + 2 < coords.size(); i += 3) pts.push_back({coords[i], coords[i + 1], coords[i + 2]});
    } else if (coords.size() % 2 == 0) {  // 2-D points in the plane z = 0
        for (std::size_t i = 0; i + 1 < coords.size(); i += 2) pts.push_back({coords[i], coords[i + 1], 0});
    }
    // A closing point equal to the first (POV-Ray lists it) is dropped.
    if (pts.size() > 3 && pts.front() == pts.back()) pts.pop_back();
    if (pts.size() < 3) return Result<geom::TriangleMesh>::failure("a polygon needs at least 3 points (x, y, z each)");
    // Newell's normal, then the points in a plane basis with u × v = normal (counter-clockwise).
    geom::Vector3 normal{0, 0, 0};
    for (std::size_t i = 0; i < pts.size(); ++i) {
        const geom::Point3& a = pts[i];
        const geom::Point3& b = pts[(i + 1) % pts.size()];
        normal.x += (a.y - b.y) * (a.z + b.z);
        normal.y += (a.z - b.z) * (a.x + b.x);
        normal.z += (a.x - b.x) * (a.y + b.y);
    }
    if (!(geom::length(normal) > 0)) return Result<geom::TriangleMesh>::failure("the polygon's points do not span a plane");
    normal = geom::normalized(normal);
    const geom::Vector3 helper = std::abs(normal.x) < 0.9 ? geom::Vector3{1, 0, 0} : geom::Vector3{0, 1, 0};
    const geom::Vector3 u = geom::normalized(geom::cross(helper, normal));
    const geom::Vector3 v = geom::cross(normal, u);
    std::vector<geom::Point2> flat;
    for (const auto& p : pts) {
        const geom::Vector3 d{p.x, p.y, p.z};
        flat.push_back({geom::dot(d, u), geom::dot(d, v)});
    }
    const auto triangles = geom::triangulatePolygon(flat);
    if (triangles.empty()) return Result<geom::TriangleMesh>::failure("the polygon is not simple (ear clipping found no ear)");
    geom::TriangleMesh mesh;
    for (const auto& p : pts) {
        mesh.positions.push_back(toFloat(p));
        mesh.normals.push_back({static_cast<float>(normal.x), static_cast<float>(normal.y), static_cast<float>(normal.z)});
    }
    mesh.triangles = triangles;
    return mesh;
}

}  // namespace isolab::view::detail
