// The POV-Ray subset as document nodes (PovImport.h): the POV text is translated onto the JSON
// scene (PovParser.h) and checked by the JSON reader first, so every error is the one `render`
// reports; the JSON objects then become nodes placed exactly as SceneJson.cpp places the shapes.
#include "PovImport.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "PovParser.h"
#include "SceneJson.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/geom/Primitives.h"
#include "isolab/spec/SpecTransform.h"

namespace isolab::raytracer {

using namespace plugin;
using nlohmann::json;

namespace {

constexpr const char* kImporterId = "raytracer.pov";

std::vector<double> matrixOf(const Transform& t) {
    const geom::Matrix4& m = t.matrix();
    std::vector<double> v(16);
    for (int i = 0; i < 16; ++i) v[static_cast<std::size_t>(i)] = m(i / 4, i % 4);
    return v;
}

Vec3 vec(const json& j, const char* key, Vec3 fallback) {
    if (!j.contains(key)) return fallback;
    return {j.at(key)[0].get<double>(), j.at(key)[1].get<double>(), j.at(key)[2].get<double>()};
}
Point3 point(const json& j, const char* key, Point3 fallback = {}) {
    const Vec3 v = vec(j, key, {fallback.x, fallback.y, fallback.z});
    return {v[0], v[1], v[2]};
}
double number(const json& j, const char* key, double fallback) { return j.contains(key) ? j.at(key).get<double>() : fallback; }

class Importer {
public:
    Importer(const PovTranslation& pov, std::filesystem::path base, std::string source, Context& context)
        : m_pov(pov), m_base(std::move(base)), m_source(std::move(source)), m_context(context) {}

    NodeTree run(const std::string& name) {
        const json& s = m_pov.scene;
        // POV-Ray is left-handed: mirroring z maps it onto the document's right-handed frame, and
        // the right-handed camera then sees the same picture.
        const std::size_t root = add(kNoNode, "group", name, {{"transform", std::vector<double>{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1}}});
        if (s.contains("default_material")) {
            const NodeId m = material(s.at("default_material"), "/default_material");
            m_tree.nodes[root].properties["material"] = NodeRef{m};
        }
        const json& cam = s.at("camera");
        const double h = number(cam, "angle", 60.0) * std::numbers::pi / 180;
        const double fov = 2 * std::atan(std::tan(h / 2) * 3 / 4) * 180 / std::numbers::pi;  // POV-Ray's default 4:3 image
        add(m_tree.nodes[root].id, "camera", "camera",
            {{"position", vec(cam, "location", {0, 0, 0})}, {"target", vec(cam, "look_at", {0, 0, 0})}, {"up", vec(cam, "up", {0, 1, 0})}, {"fov", fov}});
        if (s.contains("lights"))
            for (std::size_t i = 0; i < s.at("lights").size(); ++i) {
                const json& l = s.at("lights")[i];
                Vec3 c = vec(l, "colour", {1, 1, 1});
                const double peak = std::max({1.0, c[0], c[1], c[2]});  // colours in [0, 1], the rest in intensity
                for (double& x : c) x /= peak;
                add(m_tree.nodes[root].id, "light", "light " + std::to_string(i + 1),
                    {{"kind", std::string("point")}, {"position", vec(l, "location", {0, 0, 0})}, {"color", c}, {"intensity", peak}});
            }
        for (std::size_t i = 0; i < s.at("objects").size(); ++i)
            object(s.at("objects")[i], "/objects/" + std::to_string(i), m_tree.nodes[root].id);
        if (vec(s, "background", {0, 0, 0}) != Vec3{0, 0, 0})
            warn("/", "the background colour is not part of the document; give it to the renderer");
        if (vec(s, "ambient_light", {1, 1, 1}) != Vec3{1, 1, 1}) warn("/", "ambient_light is not part of the document (1 is used)");
        if (number(s, "max_trace_level", 5) != 5) warn("/", "max_trace_level is not part of the document (5 is used)");
        // The materials group last: node order is the drawing order of nothing, but keeps ids stable.
        if (!m_materialNodes.empty()) {
            const std::size_t group = add(m_tree.nodes[root].id, "group", "Materials", {});
            for (std::size_t index : m_materialNodes) {
                m_tree.nodes[index].parent = m_tree.nodes[group].id;
                m_tree.nodes[group].children.push_back(m_tree.nodes[index].id);
            }
        }
        // Materials were made before their group: list every node after its parent.
        NodeTree ordered;
        std::map<NodeId, std::size_t> at;
        for (std::size_t i = 0; i < m_tree.nodes.size(); ++i) at[m_tree.nodes[i].id] = i;
        const auto visit = [&](auto&& self, std::size_t i) -> void {
            ordered.nodes.push_back(m_tree.nodes[i]);
            for (NodeId c : m_tree.nodes[i].children) self(self, at.at(c));
        };
        visit(visit, root);
        return ordered;
    }

private:
    /// Appends a node (not yet a child when @p parent is kNoNode) and returns its index.
    std::size_t add(NodeId parent, std::string type, std::string name, std::map<std::string, Value> properties,
                    std::shared_ptr<const geom::TriangleMesh> mesh = nullptr) {
        Node n;
        n.id = m_nextId++;
        n.type = std::move(type);
        n.name = std::move(name);
        n.properties = std::move(properties);
        n.mesh = std::move(mesh);
        n.parent = parent;
        if (parent != kNoNode) m_tree.nodes[static_cast<std::size_t>(parent - 1)].children.push_back(n.id);
        m_tree.nodes.push_back(std::move(n));
        return m_tree.nodes.size() - 1;
    }

    std::string locate(const std::string& path) const {
        std::string best = "1:1";
        std::size_t length = 0;
        for (const auto& [p, where] : m_pov.locations)
            if ((path == p || path.rfind(p + "/", 0) == 0) && p.size() >= length) {
                length = p.size();
                best = where;
            }
        return best;
    }

    void warn(const std::string& path, const std::string& message) { m_context.warn(message, m_source + ":" + locate(path)); }

    /// A material node for a JSON material (identical ones shared).
    NodeId material(const json& m, const std::string& path) {
        const std::string key = m.dump();
        if (auto it = m_materials.find(key); it != m_materials.end()) return it->second;
        Vec3 c = vec(m, "colour", {1, 1, 1});
        if (std::max({c[0], c[1], c[2]}) > 1) {
            warn(path, "a pigment brighter than 1 is clamped to 1");
            for (double& x : c) x = std::min(x, 1.0);
        }
        if (number(m, "ambient", 0.1) != 0.1 || number(m, "diffuse", 0.6) != 0.6)
            warn(path, "the document material keeps no ambient or diffuse weight (0.1 and 0.6 are used)");
        if (number(m, "filter", 0) > 0) warn(path, "the document material keeps no filter (it becomes plain transmit)");
        double phong = std::clamp(number(m, "phong", 0.0), 0.0, 1.0);
        if (phong != number(m, "phong", 0.0)) warn(path, "phong is clamped to 1");
        double shininess = number(m, "phong_size", 40.0);
        // POV-Ray's specular is a Blinn highlight (N·H)^(1/roughness); the document keeps one Phong
        // highlight (R·V)^shininess, and (N·H)^n is close to (R·V)^(n/4).
        if (const double specular = number(m, "specular", 0.0); specular > 0) {
            if (phong > 0) {
                warn(path, "the document material keeps one highlight: phong is kept, specular dropped");
            } else {
                phong = std::min(specular, 1.0);
                shininess = 1.0 / (4.0 * std::max(number(m, "roughness", 0.05), 1e-6));
                warn(path, "specular (a Blinn highlight) becomes a Phong highlight of exponent 1/(4 roughness)");
            }
        }
        const double ior = number(m, "ior", 1.0);
        if (ior < 1 || ior > 4) warn(path, "ior is clamped to [1, 4]");
        std::map<std::string, Value> p{{"diffuse", c},
                                       {"specular", Vec3{phong, phong, phong}},
                                       {"shininess", std::clamp(shininess, 0.0, 10000.0)},
                                       {"reflectivity", std::clamp(number(m, "reflection", 0.0), 0.0, 1.0)},
                                       {"transparency", std::clamp(number(m, "transmit", 0.0), 0.0, 1.0)},
                                       {"refractive_index", std::clamp(ior, 1.0, 4.0)}};
        const std::size_t index = add(kNoNode, "material", "material " + std::to_string(m_materials.size() + 1), std::move(p));
        m_materialNodes.push_back(index);
        m_materials[key] = m_tree.nodes[index].id;
        return m_tree.nodes[index].id;
    }

    /// One JSON object as a node (or subtree) under @p parent.
    void object(const json& j, const std::string& path, NodeId parent) {
        const std::string type = j.at("type").get<std::string>();
        Transform user;
        if (j.contains("transform")) {
            auto t = isolab::spec::parseTransform(j.at("transform"), path + "/transform");
            user = t ? *t : Transform{};  // checked by the JSON reader already
        }
        Transform place;  // the canonical frame of the node's shape → the object's declared coordinates
        std::string nodeType = "primitive";
        std::map<std::string, Value> p;
        std::shared_ptr<const geom::TriangleMesh> mesh;
        const int segments = 48;
        const auto share = [](geom::TriangleMesh m) { return std::make_shared<const geom::TriangleMesh>(std::move(m)); };
        const auto axis = [&](const char* from, const char* to, Point3& base, Vector3& dir, double& height) {
            base = point(j, from);
            const Vector3 a = point(j, to) - base;
            height = length(a);
            dir = a / height;
        };
        if (type == "sphere") {
            const double r = j.at("radius").get<double>();
            p = {{"shape", std::string("sphere")}, {"radius", r}};
            place = Transform::translate(point(j, "centre").fromOrigin());
            mesh = share(geom::uvSphere({.radius = r, .rings = segments / 2, .segments = segments}));
        } else if (type == "box") {
            const Point3 lo = point(j, "min"), hi = point(j, "max");
            const Vec3 size{hi.x - lo.x, hi.y - lo.y, hi.z - lo.z};
            p = {{"shape", std::string("box")}, {"size", size}};
            place = Transform::translate(lerp(lo, hi, 0.5).fromOrigin());
            mesh = share(geom::box({.halfX = size[0] / 2, .halfY = size[1] / 2, .halfZ = size[2] / 2}));
        } else if (type == "cylinder") {
            Point3 base;
            Vector3 dir;
            double height = 0;
            axis("base", "cap", base, dir, height);
            const double r = j.at("radius").get<double>();
            place = sceneJsonAxisFrame(base, dir);
            if (j.value("infinite", false)) {  // x² + y² − r² = 0 about the axis: a quadric
                nodeType = "raytracer.quadric";
                p = {{"coefficients", std::vector<double>{1, 1, 0, 0, 0, 0, 0, 0, 0, -r * r}}};
            } else {
                const bool open = j.value("open", false);
                p = {{"shape", std::string("cylinder")}, {"radius", r}, {"height", height}, {"caps", std::string(open ? "open" : "closed")}};
                mesh = share(geom::cylinder({.radius = r, .height = height, .segments = segments, .capped = !open}));
            }
        } else if (type == "cone") {
            Point3 base;
            Vector3 dir;
            double height = 0;
            axis("base", "cap", base, dir, height);
            const double r0 = j.at("base_radius").get<double>(), r1 = j.at("cap_radius").get<double>();
            const bool open = j.value("open", false);
            if (r0 > 0 && r1 > 0) {  // the document's cone is pointed: a frustum is a mesh
                nodeType = "mesh";
                place = sceneJsonAxisFrame(base, dir);
                p = {{"source", std::string(kImporterId)}};
                mesh = share(geom::cone({.bottomRadius = r0, .topRadius = r1, .height = height, .segments = 4 * segments, .stacks = 1, .capped = !open}));
                warn(path, "a truncated cone becomes a tessellated mesh (the document's primitive cone is pointed)");
            } else {
                const bool flip = r0 == 0;  // pointed at the base: the same cone from the cap down
                place = flip ? sceneJsonAxisFrame(point(j, "cap"), -dir) : sceneJsonAxisFrame(base, dir);
                const double r = flip ? r1 : r0;
                p = {{"shape", std::string("cone")}, {"radius", r}, {"height", height}, {"caps", std::string(open ? "open" : "pointed")}};
                mesh = share(geom::cone({.bottomRadius = r, .topRadius = 0, .height = height, .segments = segments, .capped = !open}));
            }
        } else if (type == "torus") {
            const double major = j.at("major_radius").get<double>(), minor = j.at("minor_radius").get<double>();
            p = {{"shape", std::string("torus")}, {"radius", major}, {"minor_radius", minor}};
            place = Transform::rotateX(-std::numbers::pi / 2);  // as SceneJson: POV-Ray's torus lies in xz about +y
            if (minor < major) mesh = share(geom::torus({.majorRadius = major, .minorRadius = minor, .majorSegments = segments, .minorSegments = segments / 2}));
        } else if (type == "disc") {
            const double r = j.at("radius").get<double>();
            p = {{"shape", std::string("disc")}, {"radius", r}};
            place = sceneJsonAxisFrame(point(j, "centre"), normalized(point(j, "normal", {0, 1, 0}).fromOrigin()));
            mesh = share(geom::disc({.radius = r, .segments = segments}));
            if (number(j, "hole_radius", 0) > 0) warn(path, "the document's disc has no hole: the hole is filled");
        } else if (type == "superquadric") {
            const Vec3 radii = vec(j, "radii", {1, 1, 1});
            const double n = number(j, "north_south", 1), e = number(j, "east_west", 1);
            p = {{"shape", std::string("superquadric")}, {"size", radii}, {"exponents", Vec3{n, e, 1}}};
            if (n <= 2 && e <= 2)
                mesh = share(geom::superquadric({.radiusX = radii[0], .radiusY = radii[1], .radiusZ = radii[2], .northSouthExponent = n,
                                                 .eastWestExponent = e, .rings = segments / 2, .segments = segments}));
        } else if (type == "plane") {
            nodeType = "raytracer.plane";
            p = {{"normal", vec(j, "normal", {0, 1, 0})}, {"distance", number(j, "distance", 0)}};
        } else if (type == "polygon") {
            nodeType = "raytracer.polygon";
            std::vector<double> pts;
            for (const json& q : j.at("points"))
                for (int i = 0; i < 3; ++i) pts.push_back(q[static_cast<std::size_t>(i)].get<double>());
            p = {{"points", pts}};
        } else if (type == "quadric") {
            nodeType = "raytracer.quadric";
            p = {{"coefficients", j.at("coefficients").get<std::vector<double>>()}};
        } else if (type == "mesh") {
            nodeType = "mesh";
            const std::filesystem::path file = m_base / j.at("file").get<std::string>();
            auto read = geom::readMesh(file);  // read by the JSON reader already
            p = {{"source", file.string()}};
            if (read) mesh = share(std::move(*read));
        } else {  // union, intersection, difference, reverse_difference
            const json& children = j.at("children");
            std::vector<std::pair<const json*, std::string>> operands;
            for (std::size_t i = 0; i < children.size(); ++i) operands.push_back({&children[i], path + "/children/" + std::to_string(i)});
            csg(type, operands, j, path, user, parent);
            return;
        }
        if (nodeType == "primitive") p["resolution"] = std::int64_t{segments};
        p["transform"] = matrixOf(user * place);
        if (j.contains("material")) p["material"] = NodeRef{material(j.at("material"), path + "/material")};
        add(parent, nodeType, type, std::move(p), std::move(mesh));
    }

    /// A CSG object: union, intersection and difference keep their children in order (the csg
    /// node folds left like the JSON reader); reverse_difference, folded left, is
    /// c(n−1) − (c(n−2) − (... (c1 − c0))): nested differences.
    void csg(const std::string& type, std::vector<std::pair<const json*, std::string>> operands, const json& j, const std::string& path,
             const Transform& user, NodeId parent) {
        std::map<std::string, Value> p{{"transform", matrixOf(user)}};
        if (j.contains("material")) p["material"] = NodeRef{material(j.at("material"), path + "/material")};
        if (type != "reverse_difference") {
            p["operation"] = type;
            const std::size_t index = add(parent, "csg", type, std::move(p));
            const NodeId id = m_tree.nodes[index].id;
            for (const auto& [child, where] : operands) object(*child, where, id);
            return;
        }
        p["operation"] = std::string("difference");
        const std::size_t index = add(parent, "csg", type, std::move(p));
        NodeId id = m_tree.nodes[index].id;
        while (operands.size() > 2) {
            object(*operands.back().first, operands.back().second, id);
            operands.pop_back();
            id = m_tree.nodes[add(id, "csg", "reverse_difference", {{"operation", std::string("difference")}})].id;
        }
        object(*operands[1].first, operands[1].second, id);
        object(*operands[0].first, operands[0].second, id);
    }

    const PovTranslation& m_pov;
    std::filesystem::path m_base;
    std::string m_source;  ///< the file, for warnings
    Context& m_context;
    NodeTree m_tree;
    NodeId m_nextId = 1;
    std::map<std::string, NodeId> m_materials;
    std::vector<std::size_t> m_materialNodes;
};

}  // namespace

namespace {

Result<NodeTree> importPov(const std::string& text, const std::filesystem::path& baseDirectory, const std::string& name,
                           const std::string& source, Context& context) {
    // The render path's checks first (same messages, at the POV statement), then the translation.
    if (auto checked = parseScenePov(text, baseDirectory); !checked) return Result<NodeTree>::failureFrom(checked);
    auto pov = translatePov(text);
    if (!pov) return Result<NodeTree>::failureFrom(pov);
    return Importer(*pov, baseDirectory, source, context).run(name);
}

}  // namespace

Result<NodeTree> importPovText(const std::string& text, const std::filesystem::path& baseDirectory, const std::string& name, Context& context) {
    return importPov(text, baseDirectory, name, kImporterId, context);
}

Result<NodeTree> importPovFile(const std::filesystem::path& path, Context& context) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return Result<NodeTree>::failure("cannot open the scene file", path.string());
    std::stringstream buffer;
    buffer << in.rdbuf();
    auto tree = importPov(buffer.str(), path.parent_path(), path.stem().string(), path.string(), context);
    if (!tree) {
        std::vector<Diagnostic> d = tree.diagnostics();
        for (auto& x : d) x.location = path.string() + ":" + x.location;
        return Result<NodeTree>::failure(d);
    }
    return tree;
}

SceneImporter makePovImporter() {
    SceneImporter importer;
    importer.id = kImporterId;
    importer.label = "POV-Ray scene (the ray tracer's subset)";
    importer.extensions = {".pov"};
    importer.read = [](const std::filesystem::path& path, Context& context) { return importPovFile(path, context); };
    return importer;
}

}  // namespace isolab::raytracer
