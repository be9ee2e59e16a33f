// The JSON scene reader (docs/raytracer-scene.md), strict, with JSON-path diagnostics.
#include "SceneJson.h"

#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "Csg.h"
#include "MeshShape.h"
#include "Primitives.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/spec/SpecReader.h"
#include "isolab/spec/SpecTransform.h"

namespace isolab::raytracer {

using nlohmann::json;

namespace {

struct SceneError {
    std::string path, message;
};

[[noreturn]] void fail(const std::string& path, const std::string& message) { throw SceneError{path, message}; }

class Reader {
public:
    explicit Reader(std::filesystem::path base) : m_base(std::move(base)) {}

    void keys(const json& j, const std::string& path, const std::set<std::string>& allowed) {
        if (!j.is_object()) fail(path, "must be an object");
        for (const auto& [k, v] : j.items())
            if (!allowed.count(k)) fail(path + "/" + k, "unknown key");
    }
    double number(const json& j, const std::string& path, const std::string& key, std::optional<double> def = {},
                  double lo = -kInfinity, bool exclusiveLo = false) {
        if (!j.contains(key)) {
            if (def) return *def;
            fail(path + "/" + key, "is required");
        }
        const json& v = j.at(key);
        if (!v.is_number()) fail(path + "/" + key, "must be a number");
        const double x = v.get<double>();
        if (!std::isfinite(x)) fail(path + "/" + key, "must be finite");
        if (exclusiveLo ? !(x > lo) : !(x >= lo)) fail(path + "/" + key, std::string("must be ") + (exclusiveLo ? "> " : ">= ") + std::to_string(lo));
        return x;
    }
    bool boolean(const json& j, const std::string& path, const std::string& key, bool def) {
        if (!j.contains(key)) return def;
        if (!j.at(key).is_boolean()) fail(path + "/" + key, "must be true or false");
        return j.at(key).get<bool>();
    }
    std::array<double, 3> triple(const json& v, const std::string& path) {
        if (!v.is_array() || v.size() != 3) fail(path, "must be an array of 3 numbers");
        std::array<double, 3> a{};
        for (int i = 0; i < 3; ++i) {
            if (!v[static_cast<std::size_t>(i)].is_number()) fail(path + "/" + std::to_string(i), "must be a number");
            a[static_cast<std::size_t>(i)] = v[static_cast<std::size_t>(i)].get<double>();
            if (!std::isfinite(a[static_cast<std::size_t>(i)])) fail(path + "/" + std::to_string(i), "must be finite");
        }
        return a;
    }
    std::optional<std::array<double, 3>> optTriple(const json& j, const std::string& path, const std::string& key, bool required) {
        if (!j.contains(key)) {
            if (required) fail(path + "/" + key, "is required");
            return std::nullopt;
        }
        return triple(j.at(key), path + "/" + key);
    }
    Point3 point(const json& j, const std::string& path, const std::string& key, std::optional<Point3> def = {}) {
        const auto t = optTriple(j, path, key, !def);
        return t ? Point3{(*t)[0], (*t)[1], (*t)[2]} : *def;
    }
    Vector3 vector(const json& j, const std::string& path, const std::string& key, std::optional<Vector3> def = {}, bool nonZero = true) {
        const auto t = optTriple(j, path, key, !def);
        const Vector3 v = t ? Vector3{(*t)[0], (*t)[1], (*t)[2]} : *def;
        if (nonZero && lengthSquared(v) == 0) fail(path + "/" + key, "must not be the zero vector");
        return v;
    }
    Rgb colour(const json& j, const std::string& path, const std::string& key, Rgb def) {
        const auto t = optTriple(j, path, key, false);
        if (!t) return def;
        for (int i = 0; i < 3; ++i)
            if ((*t)[static_cast<std::size_t>(i)] < 0) fail(path + "/" + key + "/" + std::to_string(i), "must be >= 0");
        return {(*t)[0], (*t)[1], (*t)[2]};
    }

    std::shared_ptr<Material> material(const json& j, const std::string& path) {
        keys(j, path, {"colour", "ambient", "diffuse", "phong", "phong_size", "specular", "roughness", "reflection", "transmit", "filter", "ior"});
        auto m = std::make_shared<Material>();
        m->colour = colour(j, path, "colour", m->colour);
        m->ambient = number(j, path, "ambient", m->ambient, 0);
        m->diffuse = number(j, path, "diffuse", m->diffuse, 0);
        m->phong = number(j, path, "phong", m->phong, 0);
        m->phongSize = number(j, path, "phong_size", m->phongSize, 0, true);
        m->specular = number(j, path, "specular", m->specular, 0);
        m->roughness = number(j, path, "roughness", m->roughness, 0, true);
        m->reflection = number(j, path, "reflection", m->reflection, 0);
        m->transmit = number(j, path, "transmit", m->transmit, 0);
        if (m->transmit > 1) fail(path + "/transmit", "must be <= 1");
        m->filter = number(j, path, "filter", m->filter, 0);
        if (m->filter > m->transmit) fail(path + "/filter", "must be <= transmit");
        m->ior = number(j, path, "ior", m->ior, 0, true);
        return m;
    }

    /// An object's placement in the one transform dialect of the spec files (SpecTransform.h).
    static Transform transform(const json& j, const std::string& path) {
        try {
            return isolab::spec::readTransform(j, path);
        } catch (const isolab::spec::SpecError& e) {
            fail(e.path, e.message);
        }
    }

    /// The frame taking +z of an axis primitive onto base → cap.
    static Transform axisFrame(const Point3& base, const Vector3& axisUnit) {
        const Vector3 u = anyPerpendicular(axisUnit), v = cross(axisUnit, u);
        return *Transform::fromFrame(base, u, v, axisUnit);
    }

    /// An object (primitive, mesh or CSG node) as a shape in its parent's space.
    ShapePtr object(const json& j, const std::string& path, RenderScene& scene, bool mustBeSolid) {
        if (!j.is_object()) fail(path, "must be an object");
        if (!j.contains("type") || !j.at("type").is_string()) fail(path + "/type", "is required (a string)");
        const std::string type = j.at("type").get<std::string>();
        static const std::set<std::string> common{"type", "material", "transform"};
        auto allow = [&](std::set<std::string> extra) {
            extra.insert(common.begin(), common.end());
            keys(j, path, extra);
        };
        ShapePtr shape;
        Transform place;  // object frame → the object's declared coordinates
        if (type == "sphere") {
            allow({"centre", "radius"});
            shape = std::make_shared<Sphere>(number(j, path, "radius", {}, 0, true));
            place = Transform::translate(point(j, path, "centre", Point3{}).fromOrigin());
        } else if (type == "plane") {
            allow({"normal", "distance"});
            shape = std::make_shared<Plane>(vector(j, path, "normal"), number(j, path, "distance", 0.0));
        } else if (type == "polygon") {
            allow({"points"});
            if (!j.contains("points") || !j.at("points").is_array() || j.at("points").size() < 3) fail(path + "/points", "must be an array of at least 3 points");
            std::vector<Point3> pts;
            for (std::size_t i = 0; i < j.at("points").size(); ++i) {
                const auto t = triple(j.at("points")[i], path + "/points/" + std::to_string(i));
                pts.push_back({t[0], t[1], t[2]});
            }
            Vector3 n;
            for (std::size_t i = 0; i < pts.size(); ++i) n += cross(pts[i] - pts[0], pts[(i + 1) % pts.size()] - pts[0]);
            if (length(n) == 0) fail(path + "/points", "do not span a plane");
            shape = std::make_shared<Polygon>(std::move(pts));
        } else if (type == "disc") {
            allow({"centre", "normal", "radius", "hole_radius"});
            const double r = number(j, path, "radius", {}, 0, true);
            const double hole = number(j, path, "hole_radius", 0.0, 0);
            if (hole >= r) fail(path + "/hole_radius", "must be less than radius");
            shape = std::make_shared<Disc>(r, hole);
            place = axisFrame(point(j, path, "centre", Point3{}), normalized(vector(j, path, "normal", Vector3{0, 1, 0})));
        } else if (type == "box") {
            allow({"min", "max"});
            const Point3 lo = point(j, path, "min"), hi = point(j, path, "max");
            if (!(lo.x < hi.x && lo.y < hi.y && lo.z < hi.z)) fail(path + "/max", "must exceed min in every coordinate");
            shape = std::make_shared<Box>(lo, hi);
        } else if (type == "cylinder") {
            allow({"base", "cap", "radius", "open", "infinite"});
            const Point3 base = point(j, path, "base"), cap = point(j, path, "cap");
            const Vector3 axis = cap - base;
            if (length(axis) == 0) fail(path + "/cap", "must differ from base");
            const bool infinite = boolean(j, path, "infinite", false), open = boolean(j, path, "open", false);
            const auto kind = infinite ? Cylinder::Kind::Infinite : open ? Cylinder::Kind::Open : Cylinder::Kind::Closed;
            shape = std::make_shared<Cylinder>(number(j, path, "radius", {}, 0, true), length(axis), kind);
            place = axisFrame(base, normalized(axis));
        } else if (type == "cone") {
            allow({"base", "base_radius", "cap", "cap_radius", "open"});
            const Point3 base = point(j, path, "base"), cap = point(j, path, "cap");
            const Vector3 axis = cap - base;
            if (length(axis) == 0) fail(path + "/cap", "must differ from base");
            const double r0 = number(j, path, "base_radius", {}, 0), r1 = number(j, path, "cap_radius", {}, 0);
            if (r0 + r1 <= 0) fail(path + "/base_radius", "base_radius and cap_radius must not both be 0");
            shape = std::make_shared<Cone>(r0, r1, length(axis), !boolean(j, path, "open", false));
            place = axisFrame(base, normalized(axis));
        } else if (type == "torus") {
            allow({"major_radius", "minor_radius"});
            const double major = number(j, path, "major_radius", {}, 0, true), minor = number(j, path, "minor_radius", {}, 0, true);
            shape = std::make_shared<Torus>(major, minor);
            place = Transform::rotateX(-std::numbers::pi / 2);  // POV-Ray's torus lies in the xz plane about +y
        } else if (type == "quadric") {
            allow({"coefficients"});
            const json& c = j.contains("coefficients") ? j.at("coefficients") : json();
            if (!c.is_array() || c.size() != 10) fail(path + "/coefficients", "must be 10 numbers A..J");
            std::array<double, 10> k{};
            for (std::size_t i = 0; i < 10; ++i) {
                if (!c[i].is_number()) fail(path + "/coefficients/" + std::to_string(i), "must be a number");
                k[i] = c[i].get<double>();
            }
            shape = std::make_shared<Quadric>(k);
        } else if (type == "superquadric") {
            allow({"radii", "east_west", "north_south"});
            const Vector3 radii = vector(j, path, "radii", Vector3{1, 1, 1});
            if (radii.x <= 0 || radii.y <= 0 || radii.z <= 0) fail(path + "/radii", "must be > 0");
            shape = std::make_shared<Superquadric>(radii, number(j, path, "north_south", 1.0, 0, true), number(j, path, "east_west", 1.0, 0, true));
        } else if (type == "mesh") {
            allow({"file"});
            if (!j.contains("file") || !j.at("file").is_string()) fail(path + "/file", "is required (a path)");
            const std::filesystem::path file = m_base / j.at("file").get<std::string>();
            auto mesh = geom::readMesh(file);
            if (!mesh) fail(path + "/file", mesh.errorText());
            if (mesh->triangleCount() == 0) fail(path + "/file", "the mesh has no triangles");
            shape = std::make_shared<MeshShape>(*mesh);
        } else if (type == "union" || type == "merge" || type == "intersection" || type == "difference" || type == "reverse_difference") {
            allow({"children"});
            const json& ch = j.contains("children") ? j.at("children") : json();
            if (!ch.is_array() || ch.size() < 2) fail(path + "/children", "must be an array of at least 2 objects");
            const CsgOp op = type == "union" || type == "merge" ? CsgOp::Union : type == "intersection" ? CsgOp::Intersection
                           : type == "difference" ? CsgOp::Difference : CsgOp::ReverseDifference;
            if (type == "union" && !mustBeSolid) {  // drawn as a whole: POV-Ray's union, every operand's surface
                std::vector<ShapePtr> operands;
                for (std::size_t i = 0; i < ch.size(); ++i) operands.push_back(object(ch[i], path + "/children/" + std::to_string(i), scene, true));
                shape = std::make_shared<SurfaceUnion>(std::move(operands));
            } else {
                shape = object(ch[0], path + "/children/0", scene, true);
                for (std::size_t i = 1; i < ch.size(); ++i)
                    shape = std::make_shared<CsgShape>(op, shape, object(ch[i], path + "/children/" + std::to_string(i), scene, true));
            }
        } else {
            fail(path + "/type", "unknown object type '" + type + "'");
        }
        if (mustBeSolid && !shape->isSolid()) fail(path + "/type", "a CSG operand must be a solid (not a disc, polygon or open surface)");
        const Material* m = j.contains("material") ? scene.keep(material(j.at("material"), path + "/material")) : nullptr;
        if (j.contains("transform")) place = transform(j.at("transform"), path + "/transform") * place;
        return std::make_shared<Transformed>(shape, place, m);
    }

    std::shared_ptr<RenderScene> scene(const json& j) {
        keys(j, "", {"camera", "lights", "objects", "background", "ambient_light", "max_trace_level", "default_material"});
        auto s = std::make_shared<RenderScene>();
        if (!j.contains("camera")) fail("/camera", "is required");
        const json& cam = j.at("camera");
        keys(cam, "/camera", {"location", "look_at", "angle", "up"});
        s->camera.location = point(cam, "/camera", "location");
        s->camera.lookAt = point(cam, "/camera", "look_at", Point3{});
        if (s->camera.lookAt == s->camera.location) fail("/camera/look_at", "must differ from location");
        s->camera.angleDegrees = number(cam, "/camera", "angle", 60.0, 0, true);
        if (s->camera.angleDegrees >= 180) fail("/camera/angle", "must be < 180");
        s->camera.up = vector(cam, "/camera", "up", Vector3{0, 1, 0});
        if (length(cross(normalized(s->camera.lookAt - s->camera.location), normalized(s->camera.up))) < 1e-9)
            fail("/camera/up", "must not be parallel to the view direction");
        s->background = colour(j, "", "background", s->background);
        s->ambientLight = colour(j, "", "ambient_light", s->ambientLight);
        s->maxTraceLevel = static_cast<int>(number(j, "", "max_trace_level", 5.0, 1));
        if (j.contains("default_material")) s->defaultMaterial = *material(j.at("default_material"), "/default_material");
        if (j.contains("lights")) {
            if (!j.at("lights").is_array()) fail("/lights", "must be an array");
            for (std::size_t i = 0; i < j.at("lights").size(); ++i) {
                const std::string p = "/lights/" + std::to_string(i);
                const json& l = j.at("lights")[i];
                keys(l, p, {"location", "colour"});
                s->lights.push_back({point(l, p, "location"), colour(l, p, "colour", Rgb{1, 1, 1})});
            }
        }
        if (!j.contains("objects") || !j.at("objects").is_array()) fail("/objects", "is required (an array)");
        for (std::size_t i = 0; i < j.at("objects").size(); ++i) s->add(object(j.at("objects")[i], "/objects/" + std::to_string(i), *s, false), nullptr);
        s->prepare();
        return s;
    }

private:
    std::filesystem::path m_base;
};

}  // namespace

Result<std::shared_ptr<RenderScene>> parseSceneJson(const std::string& text, const std::filesystem::path& baseDirectory) {
    json j;
    try {
        j = json::parse(text);
    } catch (const json::parse_error& e) {
        return Result<std::shared_ptr<RenderScene>>::failure(std::string("not valid JSON: ") + e.what(), "byte " + std::to_string(e.byte));
    }
    try {
        return Reader(baseDirectory).scene(j);
    } catch (const SceneError& e) {
        return Result<std::shared_ptr<RenderScene>>::failure(e.message, e.path.empty() ? "/" : e.path);
    }
}

Transform sceneJsonAxisFrame(const Point3& base, const Vector3& axisUnit) { return Reader::axisFrame(base, axisUnit); }

Result<std::shared_ptr<RenderScene>> readSceneJson(const std::filesystem::path& path) { return readSceneFile(path, parseSceneJson); }

Result<std::shared_ptr<RenderScene>> readSceneFile(const std::filesystem::path& path, SceneParser parse) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return Result<std::shared_ptr<RenderScene>>::failure("cannot open the scene file", path.string());
    std::stringstream buffer;
    buffer << in.rdbuf();
    auto scene = parse(buffer.str(), path.parent_path());
    if (!scene) {
        std::vector<Diagnostic> d = scene.diagnostics();
        for (auto& x : d) x.location = path.string() + ":" + x.location;
        return Result<std::shared_ptr<RenderScene>>::failure(d);
    }
    return scene;
}

}  // namespace isolab::raytracer
