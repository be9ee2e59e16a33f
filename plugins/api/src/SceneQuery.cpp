// The one reading of the scene tree (SceneQuery.h).
#include "isolab/plugin/SceneQuery.h"

#include <cmath>

#include "isolab/geom/MeshTransform.h"
#include "isolab/plugin/SceneTime.h"

namespace isolab::plugin {

namespace {

template <class T>
Result<T> bad(const Node& node, std::string message) {
    return Result<T>::failure(std::move(message), describeNode(node));
}

bool finite(const Vec3& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

geom::Point3 toPoint(const Vec3& v) { return {v[0], v[1], v[2]}; }
geom::Vector3 toVector(const Vec3& v) { return {v[0], v[1], v[2]}; }
Vec3 toVec3(const geom::Point3& p) { return {p.x, p.y, p.z}; }
Vec3 toVec3(const geom::Vector3& v) { return {v.x, v.y, v.z}; }

/// Checks what readers of the material rely on (ranges as the core type states them).
Status checkMaterial(const Node& node) {
    auto m = materialFromNode(node);
    return m ? Status(Ok{}) : Status::failureFrom(m);
}

}  // namespace

std::string describeNode(const Node& node) {
    return node.type + (node.name.empty() ? "" : " '" + node.name + "'") + " (node " + std::to_string(node.id) + ")";
}

Result<double> realProperty(const Node& node, const std::string& key, double fallback) {
    const Value* v = node.property(key);
    if (!v) return fallback;
    if (const auto* d = std::get_if<double>(v)) return *d;
    if (const auto* i = std::get_if<std::int64_t>(v)) return static_cast<double>(*i);
    return bad<double>(node, "property '" + key + "' must be a number, not " + valueKindName(*v));
}

Result<std::vector<double>> listProperty(const Node& node, const std::string& key, std::vector<double> fallback) {
    const Value* v = node.property(key);
    if (!v) return fallback;
    if (const auto* l = std::get_if<std::vector<double>>(v)) return *l;
    if (const auto* a = std::get_if<Vec3>(v)) return std::vector<double>(a->begin(), a->end());
    return bad<std::vector<double>>(node, "property '" + key + "' must be a list of numbers, not " + valueKindName(*v));
}

Result<Vec3> vec3Property(const Node& node, const std::string& key, Vec3 fallback) {
    const Value* v = node.property(key);
    if (!v) return fallback;
    auto l = listProperty(node, key);
    if (!l) return Result<Vec3>::failureFrom(l);
    if (l->size() != 3) return bad<Vec3>(node, "property '" + key + "' must have 3 components, not " + std::to_string(l->size()));
    return Vec3{(*l)[0], (*l)[1], (*l)[2]};
}

Result<std::string> textProperty(const Node& node, const std::string& key, std::string fallback) {
    const Value* v = node.property(key);
    if (!v) return fallback;
    if (const auto* s = std::get_if<std::string>(v)) return *s;
    return bad<std::string>(node, "property '" + key + "' must be text, not " + valueKindName(*v));
}

Result<bool> boolProperty(const Node& node, const std::string& key, bool fallback) {
    const Value* v = node.property(key);
    if (!v) return fallback;
    if (const auto* b = std::get_if<bool>(v)) return *b;
    return bad<bool>(node, "property '" + key + "' must be true or false, not " + valueKindName(*v));
}

Result<std::int64_t> integerProperty(const Node& node, const std::string& key, std::int64_t fallback) {
    const Value* v = node.property(key);
    if (!v) return fallback;
    if (const auto* i = std::get_if<std::int64_t>(v)) return *i;
    if (const auto* d = std::get_if<double>(v); d && std::isfinite(*d) && std::floor(*d) == *d && std::fabs(*d) < 9e15)
        return static_cast<std::int64_t>(*d);
    return bad<std::int64_t>(node, "property '" + key + "' must be a whole number, not " + valueKindName(*v));
}

std::string transformProblem(const Value& value) {
    const auto* list = std::get_if<std::vector<double>>(&value);
    if (!list) return std::string("property 'transform' must be a list of 16 numbers, not ") + valueKindName(value);
    if (list->size() != 16)
        return "property 'transform' must have 16 numbers (a row-major 4x4 matrix), not " + std::to_string(list->size());
    for (double x : *list)
        if (!std::isfinite(x)) return "property 'transform' must be finite";
    const auto& m = *list;
    if (m[12] != 0 || m[13] != 0 || m[14] != 0 || m[15] != 1) return "property 'transform' must be affine (last row 0 0 0 1)";
    geom::Matrix4 matrix;
    std::copy(m.begin(), m.end(), matrix.a.begin());
    if (!matrix.inverse()) return "property 'transform' is singular";
    return {};
}

Result<geom::Transform> localTransform(const Node& node) {
    const Value* v = node.property("transform");
    if (!v) return geom::Transform{};
    if (std::string problem = transformProblem(*v); !problem.empty()) return bad<geom::Transform>(node, problem);
    geom::Matrix4 matrix;
    const auto& list = std::get<std::vector<double>>(*v);
    std::copy(list.begin(), list.end(), matrix.a.begin());
    return *geom::Transform::fromMatrix(matrix);
}

Result<geom::Transform> worldTransform(const Scene& scene, NodeId id) {
    std::vector<const Node*> chain;
    for (const Node* n = scene.find(id); n; n = n->parent == kNoNode ? nullptr : scene.find(n->parent)) chain.push_back(n);
    if (chain.empty()) return Result<geom::Transform>::failure("there is no node " + std::to_string(id), "scene");
    geom::Transform world;
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
        auto local = localTransform(**it);
        if (!local) return local;
        world = world * *local;
    }
    return world;
}

std::vector<double> transformValue(const geom::Transform& transform) {
    const geom::Matrix4& m = transform.matrix();
    return std::vector<double>(m.a.begin(), m.a.end());
}

bool shownInScene(const Scene& scene, NodeId id) {
    for (const Node* n = scene.find(id); n; n = n->parent == kNoNode ? nullptr : scene.find(n->parent)) {
        const Value* v = n->property("visible");
        if (const auto* b = v ? std::get_if<bool>(v) : nullptr; b && !*b) return false;
    }
    return scene.contains(id);
}

Result<const Node*> ownMaterial(const Scene& scene, const Node& node) {
    const Value* v = node.property("material");
    if (!v) return static_cast<const Node*>(nullptr);
    const auto* ref = std::get_if<NodeRef>(v);
    if (!ref) return bad<const Node*>(node, std::string("property 'material' must refer to a material node, not be ") + valueKindName(*v));
    if (ref->id == kNoNode) return static_cast<const Node*>(nullptr);
    const Node* target = scene.find(ref->id);
    if (!target) return bad<const Node*>(node, "its material refers to node " + std::to_string(ref->id) + ", which is not in the scene");
    if (target->type != "material")
        return bad<const Node*>(node, "its material refers to " + describeNode(*target) + ", which is not a material node");
    return target;
}

Result<const Node*> effectiveMaterial(const Scene& scene, NodeId id) {
    for (const Node* n = scene.find(id); n; n = n->parent == kNoNode ? nullptr : scene.find(n->parent)) {
        auto own = ownMaterial(scene, *n);
        if (!own || *own) return own;
    }
    return static_cast<const Node*>(nullptr);
}

Result<MaterialDesc> materialFromNode(const Node& node) {
    using R = Result<MaterialDesc>;
    if (node.type != "material") return bad<MaterialDesc>(node, "is not a material node");
    MaterialDesc m;
    m.node = node.id;
    const auto colour = [&](const char* key, Vec3& out) -> Status {
        auto c = vec3Property(node, key, out);
        if (!c) return Status::failureFrom(c);
        if (!finite(*c) || (*c)[0] < 0 || (*c)[1] < 0 || (*c)[2] < 0)
            return Status::failure(std::string("property '") + key + "' must be a colour of finite, non-negative components", describeNode(node));
        out = *c;
        return Ok{};
    };
    const auto number = [&](const char* key, double& out, double lo, double hi) -> Status {
        auto x = realProperty(node, key, out);
        if (!x) return Status::failureFrom(x);
        if (!(*x >= lo && *x <= hi))
            return Status::failure(std::string("property '") + key + "' must lie in [" + formatValue(Value(lo)) + ", " + formatValue(Value(hi)) + "]",
                                   describeNode(node));
        out = *x;
        return Ok{};
    };
    if (auto ok = colour("diffuse", m.diffuse); !ok) return R::failureFrom(ok);
    if (auto ok = colour("specular", m.specular); !ok) return R::failureFrom(ok);
    if (auto ok = colour("emission", m.emission); !ok) return R::failureFrom(ok);
    if (auto ok = number("shininess", m.shininess, 0, 10000); !ok) return R::failureFrom(ok);
    if (auto ok = number("reflectivity", m.reflectivity, 0, 1); !ok) return R::failureFrom(ok);
    if (auto ok = number("transparency", m.transparency, 0, 1); !ok) return R::failureFrom(ok);
    if (auto ok = number("refractive_index", m.refractiveIndex, 1e-9, 1e9); !ok) return R::failureFrom(ok);
    return m;
}

Result<LightDesc> lightFromNode(const Node& node, const geom::Transform& world) {
    using R = Result<LightDesc>;
    LightDesc l;
    l.node = node.id;
    auto kind = textProperty(node, "kind", "point");
    auto colour = vec3Property(node, "color", {1, 1, 1});
    auto intensity = realProperty(node, "intensity", 1.0);
    auto position = vec3Property(node, "position", {0, 0, 0});
    auto direction = vec3Property(node, "direction", {0, 0, -1});
    auto cone = realProperty(node, "cone_angle", 30.0);
    if (!kind) return R::failureFrom(kind);
    if (!colour) return R::failureFrom(colour);
    if (!intensity) return R::failureFrom(intensity);
    if (!position) return R::failureFrom(position);
    if (!direction) return R::failureFrom(direction);
    if (!cone) return R::failureFrom(cone);
    if (*kind != "point" && *kind != "directional" && *kind != "spot" && *kind != "area")
        return bad<LightDesc>(node, "unknown light kind '" + *kind + "' (point, directional, spot or area)");
    if (!finite(*colour) || !(*intensity >= 0) || !std::isfinite(*intensity))
        return bad<LightDesc>(node, "a light needs a finite colour and a finite, non-negative intensity");
    if (!finite(*position)) return bad<LightDesc>(node, "property 'position' must be finite");
    l.kind = *kind;
    l.colour = {(*colour)[0] * *intensity, (*colour)[1] * *intensity, (*colour)[2] * *intensity};
    l.position = toVec3(world(toPoint(*position)));
    l.spotAngleDegrees = *cone;
    if (l.kind == "directional" || l.kind == "spot") {
        const geom::Vector3 d = world(toVector(*direction));
        if (!(geom::length(d) > 0) || !std::isfinite(geom::length(d))) return bad<LightDesc>(node, "property 'direction' must not be the zero vector");
        l.direction = toVec3(geom::normalized(d));
    }
    return l;
}

Result<RenderView> cameraFromNode(const Node& node, const geom::Transform& world) {
    using R = Result<RenderView>;
    auto position = vec3Property(node, "position", {0, 0, 500});
    auto target = vec3Property(node, "target", {0, 0, 0});
    auto up = vec3Property(node, "up", {0, 1, 0});
    auto fov = realProperty(node, "fov", 30.0);
    if (!position) return R::failureFrom(position);
    if (!target) return R::failureFrom(target);
    if (!up) return R::failureFrom(up);
    if (!fov) return R::failureFrom(fov);
    RenderView v;
    v.position = toVec3(world(toPoint(*position)));
    v.target = toVec3(world(toPoint(*target)));
    v.up = toVec3(world(toVector(*up)));
    v.verticalFovDegrees = *fov;
    if (!finite(v.position) || !finite(v.target) || !finite(v.up)) return bad<RenderView>(node, "the camera's position, target and up must be finite");
    const geom::Vector3 view = toPoint(v.target) - toPoint(v.position);
    if (!(geom::length(view) > 0)) return bad<RenderView>(node, "the camera's target must differ from its position");
    const geom::Vector3 u = toVector(v.up);
    if (!(geom::length(u) > 0) || geom::length(geom::cross(geom::normalized(view), geom::normalized(u))) < 1e-9)
        return bad<RenderView>(node, "the camera's up must not be zero or parallel to the view direction");
    if (!(*fov > 0 && *fov < 180)) return bad<RenderView>(node, "the camera's fov must lie in (0, 180) degrees");
    return v;
}

namespace {

NodeId firstCameraBelow(const Scene& scene, NodeId id) {
    const Node& n = scene.node(id);
    const Value* v = n.property("visible");
    if (const auto* b = v ? std::get_if<bool>(v) : nullptr; b && !*b) return kNoNode;
    if (n.type == "camera") return id;
    if (ownsOperands(n.type)) return kNoNode;
    for (NodeId c : n.children)
        if (NodeId found = firstCameraBelow(scene, c); found != kNoNode) return found;
    return kNoNode;
}

}  // namespace

NodeId firstVisibleCamera(const Scene& scene) { return firstCameraBelow(scene, scene.rootId()); }

bool ownsOperands(const std::string& type) { return type == "csg" || type == "sweep"; }

bool isCsgOperand(const Node& child) {
    return child.type != "material" && child.type != "light" && child.type != "camera" && child.type != "animation";
}

std::string csgOperationName(geom::CsgOperation operation) {
    switch (operation) {
    case geom::CsgOperation::Union: return "union";
    case geom::CsgOperation::Intersection: return "intersection";
    case geom::CsgOperation::Difference: return "difference";
    }
    return "union";
}

std::optional<geom::CsgOperation> parseCsgOperation(const std::string& name) {
    if (name == "union" || name == "merge") return geom::CsgOperation::Union;  // the same solid
    if (name == "intersection") return geom::CsgOperation::Intersection;
    if (name == "difference") return geom::CsgOperation::Difference;
    return std::nullopt;
}

bool isCsgUnion(const Node& node) {
    if (node.type != "csg") return false;
    const auto op = textProperty(node, "operation", "union");
    return op && *op == "union";
}

namespace {

/// Shown with its ancestors, where an operand of a union is shown with its union.
bool visibleForViews(const Scene& scene, const Node& n) {
    const Node* parent = n.parent == kNoNode ? nullptr : scene.find(n.parent);
    if (parent && isCsgUnion(*parent) && isCsgOperand(n)) return visibleForViews(scene, *parent);
    if (parent && parent->type == "csg" && isCsgOperand(n)) return false;
    const Value* v = n.property("visible");
    if (const auto* b = v ? std::get_if<bool>(v) : nullptr; b && !*b) return false;
    return !parent || visibleForViews(scene, *parent);
}

}  // namespace

bool shownInViews(const Scene& scene, NodeId id) {
    const Node* n = scene.find(id);
    return n && !isCsgUnion(*n) && visibleForViews(scene, *n);
}

Result<CsgOperands> csgOperands(const Scene& scene, NodeId id) {
    using R = Result<CsgOperands>;
    const Node* n = scene.find(id);
    if (!n) return R::failure("there is no node " + std::to_string(id), "scene");
    if (n->type != "csg") return bad<CsgOperands>(*n, "is not a csg node");
    auto op = textProperty(*n, "operation", "union");
    if (!op) return R::failureFrom(op);
    const auto operation = parseCsgOperation(*op);
    if (!operation) return bad<CsgOperands>(*n, "unknown CSG operation '" + *op + "' (union, merge, intersection or difference)");
    CsgOperands out;
    out.operation = *operation;
    for (NodeId c : n->children)
        if (isCsgOperand(scene.node(c))) out.operands.push_back(c);
    if (out.operands.empty()) return bad<CsgOperands>(*n, "a CSG node needs operands (children)");
    return out;
}

namespace {

Status walkFrom(const Scene& scene, NodeId id, const geom::Transform& parentWorld, const Node* inherited,
                const std::function<Status(const SceneItem&)>& visit) {
    const Node& n = scene.node(id);
    auto shown = boolProperty(n, "visible", true);
    if (!shown) return Status::failureFrom(shown);
    if (!*shown) return Ok{};
    auto local = localTransform(n);
    if (!local) return Status::failureFrom(local);
    auto own = ownMaterial(scene, n);
    if (!own) return Status::failureFrom(own);
    const SceneItem item{n, parentWorld * *local, *own ? *own : inherited};
    if (auto ok = visit(item); !ok) return ok;
    if (ownsOperands(n.type)) return Ok{};
    for (NodeId c : n.children)
        if (auto ok = walkFrom(scene, c, item.world, item.material, visit); !ok) return ok;
    return Ok{};
}

}  // namespace

Status walkScene(const Scene& scene, const std::function<Status(const SceneItem&)>& visit, NodeId from) {
    const NodeId start = from == kNoNode ? scene.rootId() : from;
    if (!scene.contains(start)) return Status::failure("there is no node " + std::to_string(start), "scene");
    geom::Transform parentWorld;
    const Node* inherited = nullptr;
    if (const Node& n = scene.node(start); n.parent != kNoNode) {
        auto world = worldTransform(scene, n.parent);
        if (!world) return Status::failureFrom(world);
        parentWorld = *world;
        auto material = effectiveMaterial(scene, n.parent);
        if (!material) return Status::failureFrom(material);
        inherited = *material;
    }
    return walkFrom(scene, start, parentWorld, inherited, visit);
}

Status checkScene(const Scene& scene) {
    for (NodeId id : scene.nodeIds()) {
        const Node& n = scene.node(id);
        if (auto v = boolProperty(n, "visible", true); !v) return Status::failureFrom(v);
        if (auto t = localTransform(n); !t) return Status::failureFrom(t);
        if (auto m = ownMaterial(scene, n); !m) return Status::failureFrom(m);
        if (n.type == "material") {
            if (auto ok = checkMaterial(n); !ok) return ok;
        } else if (n.type == "csg") {
            if (auto c = csgOperands(scene, id); !c) return Status::failureFrom(c);
        } else if (n.type == "curve") {
            if (auto c = curveFromNode(n); !c) return Status::failureFrom(c);
        } else if (n.type == "surface") {
            if (auto c = surfaceFromNode(n); !c) return Status::failureFrom(c);
        } else if (n.type == "light") {
            if (auto l = lightFromNode(n, geom::Transform{}); !l) return Status::failureFrom(l);
        } else if (n.type == "camera") {
            auto world = worldTransform(scene, id);
            if (!world) return Status::failureFrom(world);
            if (auto c = cameraFromNode(n, *world); !c) return Status::failureFrom(c);
        } else if (n.type == "animation") {
            auto track = trackFromNode(scene, n);
            if (!track) return Status::failureFrom(track);
            // One track per property: a second would silently override the first.
            for (NodeId sibling : scene.node(n.parent).children) {
                if (sibling == id) break;
                const Node& other = scene.node(sibling);
                if (auto p = textProperty(other, "property", ""); other.type == "animation" && p && *p == track->property)
                    return Status::failure("property '" + track->property + "' of its parent is animated by " + describeNode(other) + " already",
                                           describeNode(n));
            }
        }
    }
    return Ok{};
}

Result<geom::TriangleMesh> worldMesh(const Scene& scene, NodeId id) {
    const Node* n = scene.find(id);
    if (!n) return Result<geom::TriangleMesh>::failure("there is no node " + std::to_string(id), "scene");
    if (!n->mesh) return bad<geom::TriangleMesh>(*n, "has no mesh");
    auto world = worldTransform(scene, id);
    if (!world) return Result<geom::TriangleMesh>::failureFrom(world);
    geom::TriangleMesh mesh = *n->mesh;
    if (!(*world == geom::Transform{})) geom::transformMesh(mesh, *world);
    return mesh;
}

}  // namespace isolab::plugin
