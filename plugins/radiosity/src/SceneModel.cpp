// The document scene as a radiosity model: its visible surfaces with their materials, its lights
// as point sources (RadiosityModel.h, modelFromScene).
#include <cmath>

#include "RadiosityModel.h"
#include "isolab/geom/MeshTransform.h"
#include "isolab/plugin/Algorithm.h"
#include "isolab/plugin/SceneDisplay.h"
#include "isolab/plugin/SceneQuery.h"

namespace isolab::radiosity {

using namespace plugin;

namespace {

Rgb rgbOf(const Vec3& v) { return {v[0], v[1], v[2]}; }
Point3 pointOf(const Vec3& v) { return {v[0], v[1], v[2]}; }
Vector3 vectorOf(const Vec3& v) { return {v[0], v[1], v[2]}; }

/// Nodes that stand for no surface: skipped without a word.
bool silent(const std::string& type) {
    return type == "group" || type == "material" || type == "camera" || type == "animation" || type == "overlay" || type == "labelmap" || type == "light" ||
           type == "curve";
}

}  // namespace

Result<Model> modelFromScene(const Scene& scene, const MeshingOptions& options, Context& context) {
    using R = Result<Model>;
    if (auto ok = checkScene(scene); !ok) return R::failureFrom(ok);
    std::vector<Surface> surfaces;
    std::vector<PointSource> sources;
    auto walked = walkScene(scene, [&](const SceneItem& item) -> Status {
        const Node& n = item.node;
        const std::string where = describeNode(n);
        if (n.type == "light") {
            auto light = lightFromNode(n, item.world);
            if (!light) return Status::failureFrom(light);
            PointSource p;
            p.node = n.id;
            p.irradiance = rgbOf(light->colour);
            p.position = pointOf(light->position);
            p.direction = vectorOf(light->direction);
            if (light->kind == "directional") {
                p.kind = PointSource::Kind::Directional;
            } else if (light->kind == "spot") {
                p.kind = PointSource::Kind::Spot;
                p.cosCone = std::cos(light->spotAngleDegrees * 3.14159265358979323846 / 180.0);
            } else if (light->kind == "area") {
                context.warn("an area light is lit as a point source at its position; for a true area emitter give a surface a material with emission", where);
            }
            sources.push_back(p);
            return Ok{};
        }
        if (silent(n.type)) return Ok{};
        geom::TriangleMesh mesh;
        const bool payload = n.mesh && n.mesh->triangleCount() > 0 && payloadMatchesShape(n);
        if (payload) {
            mesh = *n.mesh;
        } else if (hasDisplayMesh(n.type)) {
            auto made = displayMesh(n);
            if (!made) return Status::failureFrom(made);
            mesh = std::move(*made);
        } else {
            if (n.type == "volume") {
                if (n.children.empty()) context.warn("a volume is not a surface: extract an isosurface to light it", where);
            } else if (n.type == "csg" || n.type == "sweep") {
                context.warn("has no mesh yet (run its algorithm to make one): not lit", where);
            } else {
                context.warn("radiosity lights triangle meshes; this node has none: skipped", where);
            }
            return Ok{};
        }
        if (!(item.world == geom::Transform{})) geom::transformMesh(mesh, item.world);
        Surface s;
        s.node = n.id;
        s.name = n.name;
        if (item.material) {
            auto m = materialFromNode(*item.material);
            if (!m) return Status::failureFrom(m);
            s.reflectance = rgbOf(m->diffuse);
            s.emission = rgbOf(m->emission);
        }
        s.mesh = std::move(mesh);
        surfaces.push_back(std::move(s));
        return Ok{};
    });
    if (!walked) return R::failureFrom(walked);
    if (surfaces.empty()) return R::failure("the scene has no visible surface to light (meshes, primitives, CSG results, spline surfaces)");
    auto model = buildModel(std::move(surfaces), std::move(sources), options);
    if (!model) return model;
    for (const auto& d : model.diagnostics()) context.warn(d.message, d.location);
    return model;
}

}  // namespace isolab::radiosity
