#pragma once
// Shared by the document-scene tests of the ray tracer (DocumentSceneTest.cpp, PovDocumentTest.cpp):
// building scene nodes, distances to a mesh, render requests, pixels, the first diagnostic.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <numbers>
#include <string>

#include "DocumentScene.h"
#include "isolab/plugin/SceneRenderer.h"

namespace isolab::test::docscene {

using namespace isolab::raytracer;
using plugin::NodeId;
using plugin::Scene;
using plugin::Value;
using plugin::Vec3;

inline std::vector<double> rowMajor(const Transform& t) {
    std::vector<double> v(16);
    for (int i = 0; i < 16; ++i) v[static_cast<std::size_t>(i)] = t.matrix()(i / 4, i % 4);
    return v;
}

inline NodeId add(Scene& scene, std::string type, std::map<std::string, Value> properties, NodeId parent = plugin::kNoNode,
           std::shared_ptr<const geom::TriangleMesh> mesh = nullptr) {
    plugin::NodeTree tree = plugin::singleNode(std::move(type), "", std::move(properties), std::move(mesh));
    scene.assignIds(tree);
    const NodeId id = tree.nodes[0].id;
    REQUIRE(scene.insertTree(std::move(tree), parent == plugin::kNoNode ? scene.rootId() : parent));
    return id;
}

inline NodeId addCamera(Scene& scene, Vec3 position, double fov = 30) {
    return add(scene, "camera", {{"position", position}, {"target", Vec3{0, 0, 0}}, {"up", Vec3{0, 1, 0}}, {"fov", fov}});
}

/// The squared distance from p to the triangle abc (Ericson, Real-Time Collision Detection, 5.1.5).
inline double distanceSquaredToTriangle(const Point3& p, const Point3& a, const Point3& b, const Point3& c) {
    const Vector3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = dot(ab, ap), d2 = dot(ac, ap);
    Point3 q;
    if (d1 <= 0 && d2 <= 0) {
        q = a;
    } else {
        const Vector3 bp = p - b;
        const double d3 = dot(ab, bp), d4 = dot(ac, bp);
        const Vector3 cp = p - c;
        const double d5 = dot(ab, cp), d6 = dot(ac, cp);
        const double vc = d1 * d4 - d3 * d2, vb = d5 * d2 - d1 * d6, va = d3 * d6 - d5 * d4;
        if (d3 >= 0 && d4 <= d3) q = b;
        else if (d6 >= 0 && d5 <= d6) q = c;
        else if (vc <= 0 && d1 >= 0 && d3 <= 0) q = a + ab * (d1 / (d1 - d3));
        else if (vb <= 0 && d2 >= 0 && d6 <= 0) q = a + ac * (d2 / (d2 - d6));
        else if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) q = b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
        else {
            const double denom = 1 / (va + vb + vc);
            q = a + ab * (vb * denom) + ac * (vc * denom);
        }
    }
    return lengthSquared(p - q);
}

inline double distanceToMesh(const Point3& p, const geom::TriangleMesh& mesh, const Transform& world) {
    double best = kInfinity;
    const auto at = [&](std::uint32_t i) { return world(Point3{mesh.positions[i][0], mesh.positions[i][1], mesh.positions[i][2]}); };
    for (const auto& t : mesh.triangles) best = std::min(best, distanceSquaredToTriangle(p, at(t[0]), at(t[1]), at(t[2])));
    return std::sqrt(best);
}

inline plugin::RenderRequest request(int w, int h) {
    plugin::RenderRequest r;
    r.width = w;
    r.height = h;
    r.threads = 2;
    return r;
}

/// The ray a right-handed pinhole camera on +z looking at the origin casts through pixel (x, y).
inline Vector3 pixelDirection(double distance, double fovDegrees, int w, int h, double x, double y) {
    const double half = std::tan(fovDegrees * std::numbers::pi / 360);
    const double sx = (2 * x / w - 1) * half * w / h, sy = (1 - 2 * y / h) * half;
    (void)distance;
    return normalized(Vector3{sx, sy, -1});
}

inline std::uint8_t alphaAt(const plugin::RenderedImage& image, int x, int y) { return image.rgba[(static_cast<std::size_t>(y) * image.width + x) * 4 + 3]; }
inline const std::uint8_t* pixel(const plugin::RenderedImage& image, int x, int y) { return &image.rgba[(static_cast<std::size_t>(y) * image.width + x) * 4]; }

inline std::string firstError(const std::vector<Diagnostic>& d) { return d.empty() ? "" : d.front().message + " @ " + d.front().location; }

}  // namespace isolab::test::docscene
