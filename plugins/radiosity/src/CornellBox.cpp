// The Cornell box: published geometry and reflectances (CornellBox.h).
#include "CornellBox.h"

#include "isolab/plugin/Value.h"

#include <array>
#include <initializer_list>
#include <map>
#include <memory>
#include <string>

namespace isolab::radiosity {

namespace {

using Quad = std::array<Point3, 4>;

/// A surface of quads, each wound so that its normal points towards @p towards (inside the box)
/// or away from it (outward, for the blocks).
Surface quads(const char* name, Rgb rho, std::initializer_list<Quad> faces, const Point3& reference, bool facingReference) {
    Surface s;
    s.name = name;
    s.reflectance = rho;
    for (const Quad& q : faces) {
        const Vector3 n = cross(q[1] - q[0], q[2] - q[0]);
        const Point3 c = lerp(q[0], q[2], 0.5);
        const bool towards = dot(n, reference - c) > 0;
        const auto base = static_cast<std::uint32_t>(s.mesh.positions.size());
        for (const Point3& p : q) s.mesh.positions.push_back({static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
        if (towards == facingReference) {
            s.mesh.triangles.push_back({base, base + 1, base + 2});
            s.mesh.triangles.push_back({base, base + 2, base + 3});
        } else {
            s.mesh.triangles.push_back({base, base + 2, base + 1});
            s.mesh.triangles.push_back({base, base + 3, base + 2});
        }
    }
    return s;
}

}  // namespace

std::vector<Surface> cornellBox(const CornellBoxOptions& options) {
    const Rgb white{0.725, 0.71, 0.68}, red{0.63, 0.065, 0.05}, green{0.14, 0.45, 0.091};
    const Point3 inside{278, 274.4, 279.6};
    std::vector<Surface> out;
    out.push_back(quads("floor", white, {{{{552.8, 0, 0}, {0, 0, 0}, {0, 0, 559.2}, {549.6, 0, 559.2}}}}, inside, true));
    out.push_back(quads("ceiling", white, {{{{556.0, 548.8, 0}, {556.0, 548.8, 559.2}, {0, 548.8, 559.2}, {0, 548.8, 0}}}}, inside, true));
    out.push_back(quads("back wall", white, {{{{549.6, 0, 559.2}, {0, 0, 559.2}, {0, 548.8, 559.2}, {556.0, 548.8, 559.2}}}}, inside, true));
    out.push_back(quads("right wall (green)", green, {{{{0, 0, 559.2}, {0, 0, 0}, {0, 548.8, 0}, {0, 548.8, 559.2}}}}, inside, true));
    out.push_back(quads("left wall (red)", red, {{{{552.8, 0, 0}, {549.6, 0, 559.2}, {556.0, 548.8, 559.2}, {556.0, 548.8, 0}}}}, inside, true));
    if (options.blocks) {
        const Point3 shortCentre{186, 82.5, 168.5}, tallCentre{368.5, 165, 351.25};
        out.push_back(quads("short block", white,
                            {{{{130.0, 165.0, 65.0}, {82.0, 165.0, 225.0}, {240.0, 165.0, 272.0}, {290.0, 165.0, 114.0}}},
                             {{{290.0, 0, 114.0}, {290.0, 165.0, 114.0}, {240.0, 165.0, 272.0}, {240.0, 0, 272.0}}},
                             {{{130.0, 0, 65.0}, {130.0, 165.0, 65.0}, {290.0, 165.0, 114.0}, {290.0, 0, 114.0}}},
                             {{{82.0, 0, 225.0}, {82.0, 165.0, 225.0}, {130.0, 165.0, 65.0}, {130.0, 0, 65.0}}},
                             {{{240.0, 0, 272.0}, {240.0, 165.0, 272.0}, {82.0, 165.0, 225.0}, {82.0, 0, 225.0}}}},
                            shortCentre, false));
        out.push_back(quads("tall block", white,
                            {{{{423.0, 330.0, 247.0}, {265.0, 330.0, 296.0}, {314.0, 330.0, 456.0}, {472.0, 330.0, 406.0}}},
                             {{{423.0, 0, 247.0}, {423.0, 330.0, 247.0}, {472.0, 330.0, 406.0}, {472.0, 0, 406.0}}},
                             {{{472.0, 0, 406.0}, {472.0, 330.0, 406.0}, {314.0, 330.0, 456.0}, {314.0, 0, 456.0}}},
                             {{{314.0, 0, 456.0}, {314.0, 330.0, 456.0}, {265.0, 330.0, 296.0}, {265.0, 0, 296.0}}},
                             {{{265.0, 0, 296.0}, {265.0, 330.0, 296.0}, {423.0, 330.0, 247.0}, {423.0, 0, 247.0}}}},
                            tallCentre, false));
    }
    Surface light = quads("light", {0.78, 0.78, 0.78}, {{{{343.0, 548.3, 227.0}, {343.0, 548.3, 332.0}, {213.0, 548.3, 332.0}, {213.0, 548.3, 227.0}}}},
                          inside, true);
    light.emission = {1.0, 12.0 / 17.0, 4.0 / 17.0};
    out.push_back(std::move(light));
    if (options.closedFront)
        out.push_back(quads("front (black)", {0, 0, 0}, {{{{556.0, 0, 0}, {0, 0, 0}, {0, 548.8, 0}, {556.0, 548.8, 0}}}}, inside, true));
    return out;
}

plugin::Scene cornellBoxScene(const CornellBoxOptions& options) {
    using namespace plugin;
    Scene scene;
    const auto insert = [&](NodeTree tree, NodeId parent) {
        scene.assignIds(tree);
        const NodeId id = tree.nodes.front().id;
        const bool inserted = static_cast<bool>(scene.insertTree(std::move(tree), parent));
        ISOLAB_CHECK(inserted);  // fresh ids under an existing parent
        return id;
    };
    const NodeId group = insert(singleNode("group", "Cornell box"), scene.rootId());
    const auto vec = [](const Rgb& c) { return Vec3{c.r, c.g, c.b}; };
    std::map<std::string, NodeId> byKey;
    for (const Surface& s : cornellBox(options)) {
        const std::string key = std::to_string(s.reflectance.r) + "," + std::to_string(s.reflectance.g) + "," + std::to_string(s.reflectance.b) + "," +
                                std::to_string(s.emission.r);
        auto it = byKey.find(key);
        if (it == byKey.end()) {
            const std::string name = s.emission.maxComponent() > 0 ? "light"
                                     : s.name.find("red") != std::string::npos ? "red"
                                     : s.name.find("green") != std::string::npos ? "green"
                                     : s.name.find("black") != std::string::npos ? "black" : "white";
            const NodeId m = insert(singleNode("material", name, {{"diffuse", vec(s.reflectance)}, {"emission", vec(s.emission)}}), group);
            it = byKey.emplace(key, m).first;
        }
        insert(singleNode("mesh", s.name, {{"source", std::string("Cornell box data")}, {"material", NodeRef{it->second}}},
                          std::make_shared<const geom::TriangleMesh>(s.mesh)),
               group);
    }
    const CornellCamera c;
    insert(singleNode("camera", "Cornell camera",
                      {{"position", Vec3{c.position.x, c.position.y, c.position.z}}, {"target", Vec3{c.target.x, c.target.y, c.target.z}},
                       {"up", Vec3{c.up.x, c.up.y, c.up.z}}, {"fov", c.verticalFovDegrees}}),
           group);
    return scene;
}

}  // namespace isolab::radiosity
