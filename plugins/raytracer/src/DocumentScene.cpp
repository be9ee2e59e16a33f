// The document scene as a render scene, and the raytracer.whitted scene renderer (DocumentScene.h).
#include "DocumentScene.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <numbers>
#include <thread>

#include "Csg.h"
#include "MeshShape.h"
#include "Primitives.h"

namespace isolab::raytracer {

using namespace plugin;

namespace {

constexpr const char* kRendererId = "raytracer.whitted";

struct BuildError {
    std::string message, location;
};

[[noreturn]] void fail(std::string message, std::string location) { throw BuildError{std::move(message), std::move(location)}; }

/// "primitive 'Ball' (node 7)": how messages name a node.
std::string describe(const Node& n) {
    return n.type + (n.name.empty() ? "" : " '" + n.name + "'") + " (node " + std::to_string(n.id) + ")";
}

// Property readers: scene files loaded without a type table keep JSON's own kinds (a Vec3 may be a
// list of 3, a real may be a whole number), so each accepts the equivalent kinds.

std::optional<double> realProperty(const Node& n, const std::string& key) {
    const Value* v = n.property(key);
    if (!v) return std::nullopt;
    if (const auto* d = std::get_if<double>(v)) return *d;
    if (const auto* i = std::get_if<std::int64_t>(v)) return static_cast<double>(*i);
    fail("property '" + key + "' must be a number, not " + valueKindName(*v), describe(n));
}

double real(const Node& n, const std::string& key, double fallback) { return realProperty(n, key).value_or(fallback); }

double positiveReal(const Node& n, const std::string& key, double fallback) {
    const double x = real(n, key, fallback);
    if (!(x > 0) || !std::isfinite(x)) fail("property '" + key + "' must be a positive number", describe(n));
    return x;
}

std::optional<std::vector<double>> listProperty(const Node& n, const std::string& key) {
    const Value* v = n.property(key);
    if (!v) return std::nullopt;
    if (const auto* l = std::get_if<std::vector<double>>(v)) return *l;
    if (const auto* a = std::get_if<Vec3>(v)) return std::vector<double>(a->begin(), a->end());
    fail("property '" + key + "' must be a list of numbers, not " + valueKindName(*v), describe(n));
}

Vec3 vec3(const Node& n, const std::string& key, Vec3 fallback) {
    const auto l = listProperty(n, key);
    if (!l) return fallback;
    if (l->size() != 3) fail("property '" + key + "' must have 3 components", describe(n));
    return {(*l)[0], (*l)[1], (*l)[2]};
}

std::string text(const Node& n, const std::string& key, const std::string& fallback) {
    const Value* v = n.property(key);
    if (!v) return fallback;
    if (const auto* s = std::get_if<std::string>(v)) return *s;
    fail("property '" + key + "' must be text, not " + valueKindName(*v), describe(n));
}

bool visible(const Node& n) {
    const Value* v = n.property("visible");
    const auto* b = v ? std::get_if<bool>(v) : nullptr;
    return !b || *b;
}

Point3 toPoint(const Vec3& v) { return {v[0], v[1], v[2]}; }
Vector3 toVector(const Vec3& v) { return {v[0], v[1], v[2]}; }
Vec3 toVec3(const Point3& p) { return {p.x, p.y, p.z}; }
Vec3 toVec3(const Vector3& v) { return {v.x, v.y, v.z}; }

/// The node's parent-from-local transform (identity when absent).
Transform localTransform(const Node& n) {
    const auto l = listProperty(n, "transform");
    if (!l) return {};
    if (l->size() != 16) fail("property 'transform' must have 16 numbers (a row-major 4x4 matrix)", describe(n));
    geom::Matrix4 m;
    for (int i = 0; i < 16; ++i) {
        const double x = (*l)[static_cast<std::size_t>(i)];
        if (!std::isfinite(x)) fail("property 'transform' must be finite", describe(n));
        m(i / 4, i % 4) = x;
    }
    if (m(3, 0) != 0 || m(3, 1) != 0 || m(3, 2) != 0 || m(3, 3) != 1)
        fail("property 'transform' must be affine (last row 0 0 0 1)", describe(n));
    const auto t = Transform::fromMatrix(m);
    if (!t) fail("property 'transform' is singular", describe(n));
    return *t;
}

/// The scene-from-local transform of a node: the product of the transforms from the root down.
Transform worldTransform(const Scene& scene, NodeId id) {
    Transform t;
    for (NodeId at = id; at != kNoNode; at = scene.node(at).parent) t = localTransform(scene.node(at)) * t;
    return t;
}

std::shared_ptr<Material> materialFromNode(const Node& n, Context& context) {
    auto m = std::make_shared<Material>();  // ambient 0.1, diffuse 0.6 (the ray tracer's and POV-Ray's defaults)
    const Vec3 d = vec3(n, "diffuse", {0.8, 0.8, 0.8});
    m->colour = {d[0], d[1], d[2]};
    const Vec3 s = vec3(n, "specular", {0, 0, 0});
    m->phong = (s[0] + s[1] + s[2]) / 3;  // the Phong highlight is white: its mean strength
    m->phongSize = std::max(real(n, "shininess", 32.0), 1e-9);
    m->reflection = std::clamp(real(n, "reflectivity", 0.0), 0.0, 1.0);
    m->transmit = std::clamp(real(n, "transparency", 0.0), 0.0, 1.0);
    m->ior = std::max(real(n, "refractive_index", 1.0), 1e-9);
    const Vec3 e = vec3(n, "emission", {0, 0, 0});
    if (e[0] > 0 || e[1] > 0 || e[2] > 0) context.warn("the emission of " + describe(n) + " is for radiosity; the ray tracer ignores it", kRendererId);
    if (s[0] != s[1] || s[1] != s[2])
        context.warn("the specular colour of " + describe(n) + " is rendered as a white highlight of its mean strength", kRendererId);
    return m;
}

class Builder {
public:
    Builder(const Scene& scene, Context& context, RenderScene& out) : m_scene(scene), m_context(context), m_out(out) {}

    void walk(NodeId id, const Transform& parentWorld, const Material* inherited) {
        const Node& n = m_scene.node(id);
        if (!visible(n)) return;
        const Transform world = parentWorld * localTransform(n);
        const Material* own = materialOf(n);
        const Material* material = own ? own : inherited;
        const std::string& type = n.type;
        if (type == "group") {
        } else if (type == "primitive" || type == "raytracer.plane" || type == "raytracer.polygon" || type == "raytracer.quadric") {
            addObject(std::make_shared<Transformed>(exactShape(n), world, material));
        } else if (type == "csg") {
            if (auto shape = csgShape(n)) addObject(std::make_shared<Transformed>(shape, world, material));
            return;  // the children are its operands
        } else if (type == "light") {
            light(n, world);
        } else if (type == "camera" || type == "material") {
        } else if (n.mesh) {  // mesh, sweep, isosurfaces and plugin types with a mesh payload
            if (n.mesh->triangleCount() == 0) {
                m_context.warn(describe(n) + " has an empty mesh; skipped", kRendererId);
            } else {
                addObject(std::make_shared<Transformed>(std::make_shared<MeshShape>(*n.mesh), world, material));
            }
        } else if (type == "mesh") {
            m_context.warn(describe(n) + " has no mesh payload; skipped", kRendererId);
        } else if (type == "volume" && !n.children.empty()) {
            // Drawn through its children (the app saves a volume's isosurfaces as its mesh children).
        } else {
            m_context.warn(describe(n) + " is not drawn by the ray tracer (" + (type == "volume" ? "a volume" : type == "curve" ? "a curve" : "unknown type") + "); skipped", kRendererId);
        }
        for (NodeId child : n.children) walk(child, world, material);
    }

    /// Directional lights need the scene's extent: placed once every object is in.
    void finishLights() {
        const Aabb& box = m_bounds;
        const Point3 centre = box.empty() ? Point3{} : box.centre();
        const double radius = box.empty() ? 1.0 : std::max(1.0, 0.5 * length(box.max - box.min));
        for (const auto& [direction, colour] : m_directional) m_out.lights.push_back({centre - direction * (1e5 * radius), colour});
    }

    RenderView viewOf(const Node& n, const Transform& world) const {
        RenderView v;
        v.position = toVec3(world(toPoint(vec3(n, "position", {0, 0, 500}))));
        v.target = toVec3(world(toPoint(vec3(n, "target", {0, 0, 0}))));
        v.up = toVec3(world(toVector(vec3(n, "up", {0, 1, 0}))));
        v.verticalFovDegrees = real(n, "fov", 30.0);
        return v;
    }

private:
    void addObject(ShapePtr shape) {
        if (const Aabb b = shape->bounds(); !b.empty() && b.finite()) m_bounds.extend(b);
        m_out.add(std::move(shape), nullptr);
    }

    const Material* materialOf(const Node& n) {
        const Value* v = n.property("material");
        if (!v) return nullptr;
        const auto* ref = std::get_if<NodeRef>(v);
        if (!ref) fail("property 'material' must refer to a material node, not be " + std::string(valueKindName(*v)), describe(n));
        if (ref->id == kNoNode) return nullptr;
        if (auto it = m_materials.find(ref->id); it != m_materials.end()) return it->second;
        const Node* target = m_scene.find(ref->id);
        if (!target) fail("its material refers to node " + std::to_string(ref->id) + ", which is not in the scene", describe(n));
        if (target->type != "material")
            fail("its material refers to " + describe(*target) + ", which is not a material node", describe(n));
        const Material* m = m_out.keep(materialFromNode(*target, m_context));
        m_materials[ref->id] = m;
        return m;
    }

    /// The exact shape of a primitive or raytracer.* node in its local frame: the canonical frame of
    /// libgeom's tessellation of the same node (geom/Primitives.h).
    ShapePtr exactShape(const Node& n) {
        ShapePtr s;
        if (n.type == "raytracer.plane") {
            const Vector3 normal = toVector(vec3(n, "normal", {0, 1, 0}));
            if (lengthSquared(normal) == 0) fail("property 'normal' must not be the zero vector", describe(n));
            s = std::make_shared<Plane>(normal, real(n, "distance", 0.0));
        } else if (n.type == "raytracer.polygon") {
            const auto l = listProperty(n, "points").value_or(std::vector<double>{});
            if (l.size() % 3 != 0 || l.size() < 9) fail("property 'points' must hold at least 3 points (x,y,z,...)", describe(n));
            std::vector<Point3> pts;
            for (std::size_t i = 0; i < l.size(); i += 3) pts.push_back({l[i], l[i + 1], l[i + 2]});
            Vector3 normal;
            for (std::size_t i = 0; i < pts.size(); ++i) normal += cross(pts[i] - pts[0], pts[(i + 1) % pts.size()] - pts[0]);
            if (length(normal) == 0) fail("its points do not span a plane", describe(n));
            s = std::make_shared<Polygon>(std::move(pts));
        } else if (n.type == "raytracer.quadric") {
            const auto l = listProperty(n, "coefficients").value_or(std::vector<double>{});
            if (l.size() != 10) fail("property 'coefficients' must hold the 10 numbers A..J", describe(n));
            std::array<double, 10> k{};
            std::copy(l.begin(), l.end(), k.begin());
            s = std::make_shared<Quadric>(k);
        } else {
            const std::string shape = text(n, "shape", "sphere");
            const std::string caps = text(n, "caps", "closed");
            if (shape == "sphere") {
                s = std::make_shared<Sphere>(positiveReal(n, "radius", 1.0));
            } else if (shape == "cylinder") {
                s = std::make_shared<Cylinder>(positiveReal(n, "radius", 1.0), positiveReal(n, "height", 1.0),
                                               caps == "open" ? Cylinder::Kind::Open : Cylinder::Kind::Closed);
            } else if (shape == "cone") {  // the node's cone is pointed (libgeom: topRadius 0)
                s = std::make_shared<Cone>(positiveReal(n, "radius", 1.0), 0.0, positiveReal(n, "height", 1.0), caps != "open");
            } else if (shape == "box") {
                const Vec3 size = vec3(n, "size", {1, 1, 1});
                if (!(size[0] > 0 && size[1] > 0 && size[2] > 0)) fail("property 'size' must be positive", describe(n));
                s = std::make_shared<Box>(Point3{-size[0] / 2, -size[1] / 2, -size[2] / 2}, Point3{size[0] / 2, size[1] / 2, size[2] / 2});
            } else if (shape == "disc") {
                s = std::make_shared<Disc>(positiveReal(n, "radius", 1.0));
            } else if (shape == "torus") {
                const double major = positiveReal(n, "radius", 1.0), minor = positiveReal(n, "minor_radius", 0.25);
                if (!(minor < major)) fail("property 'minor_radius' must be smaller than 'radius' (a ring torus)", describe(n));
                s = std::make_shared<Torus>(major, minor);
            } else if (shape == "superquadric") {
                const Vec3 size = vec3(n, "size", {1, 1, 1}), e = vec3(n, "exponents", {1, 1, 1});
                if (!(size[0] > 0 && size[1] > 0 && size[2] > 0)) fail("property 'size' must be positive", describe(n));
                if (!(e[0] > 0 && e[1] > 0)) fail("property 'exponents' must be positive", describe(n));
                s = std::make_shared<Superquadric>(toVector(size), e[0], e[1]);  // (north-south n, east-west e, unused)
            } else {
                fail("unknown primitive shape '" + shape + "'", describe(n));
            }
        }
        return s;
    }

    /// A CSG operand in its parent's (the CSG node's) frame, with its own material only (the
    /// inherited one is applied by the enclosing object, so the material nearest the leaf wins).
    ShapePtr operand(NodeId id) {
        const Node& n = m_scene.node(id);
        ShapePtr s;
        if (n.type == "primitive" || n.type == "raytracer.plane" || n.type == "raytracer.quadric" || n.type == "raytracer.polygon") {
            s = exactShape(n);
        } else if (n.type == "csg") {
            s = csgShape(n);
        } else if (n.type == "group") {
            s = foldOperands(n, CsgOp::Union);
        } else if (n.mesh && n.mesh->triangleCount() > 0) {
            s = std::make_shared<MeshShape>(*n.mesh);
        } else {
            fail("cannot be a CSG operand (a primitive, csg, group or mesh node is needed)", describe(n));
        }
        if (!s) fail("an empty CSG operand", describe(n));
        if (!s->isSolid()) fail("a CSG operand must be a solid (not a disc, polygon or open surface)", describe(n));
        return std::make_shared<Transformed>(s, localTransform(n), materialOf(n));
    }

    ShapePtr foldOperands(const Node& n, CsgOp op) {
        ShapePtr result;
        for (NodeId child : n.children) {
            const Node& c = m_scene.node(child);
            if (c.type == "material" || c.type == "light" || c.type == "camera") continue;
            ShapePtr s = operand(child);
            result = result ? std::make_shared<CsgShape>(op, result, s) : s;
        }
        return result;
    }

    ShapePtr csgShape(const Node& n) {
        const std::string op = text(n, "operation", "union");
        const CsgOp csgOp = op == "union" ? CsgOp::Union : op == "intersection" ? CsgOp::Intersection
                          : op == "difference" ? CsgOp::Difference : throw BuildError{"unknown CSG operation '" + op + "'", describe(n)};
        ShapePtr s = foldOperands(n, csgOp);
        if (!s) m_context.warn(describe(n) + " has no operands; skipped", kRendererId);
        return s;
    }

    void light(const Node& n, const Transform& world) {
        const Vec3 c = vec3(n, "color", {1, 1, 1});
        const double intensity = real(n, "intensity", 1.0);
        const Rgb colour{c[0] * intensity, c[1] * intensity, c[2] * intensity};
        const std::string kind = text(n, "kind", "point");
        const Point3 position = world(toPoint(vec3(n, "position", {0, 0, 0})));
        if (kind == "directional") {
            const Vector3 d = world(toVector(vec3(n, "direction", {0, 0, -1})));
            if (lengthSquared(d) == 0) fail("property 'direction' must not be the zero vector", describe(n));
            m_context.warn(describe(n) + ": a directional light is rendered as a point light far away against its direction", kRendererId);
            m_directional.push_back({normalized(d), colour});
            return;
        }
        if (kind == "spot") m_context.warn(describe(n) + ": a spot light is rendered as a point light (its cone is ignored)", kRendererId);
        if (kind == "area") m_context.warn(describe(n) + ": an area light is rendered as a point light at its position (hard shadows)", kRendererId);
        m_out.lights.push_back({position, colour});
    }

    const Scene& m_scene;
    Context& m_context;
    RenderScene& m_out;
    std::map<NodeId, const Material*> m_materials;
    std::vector<std::pair<Vector3, Rgb>> m_directional;
    Aabb m_bounds;  ///< of the bounded objects, for directional lights
};

/// The first visible camera node in depth-first order, with its scene-from-local transform.
std::optional<NodeId> firstVisibleCamera(const Scene& scene, NodeId id) {
    const Node& n = scene.node(id);
    if (!visible(n)) return std::nullopt;
    if (n.type == "camera") return id;
    if (n.type == "csg") return std::nullopt;
    for (NodeId c : n.children)
        if (auto found = firstVisibleCamera(scene, c)) return found;
    return std::nullopt;
}

}  // namespace

Result<DocumentScene> buildDocumentScene(const Scene& scene, Context& context, NodeId cameraNode) {
    DocumentScene out;
    out.scene = std::make_shared<RenderScene>();
    try {
        Builder builder(scene, context, *out.scene);
        builder.walk(scene.rootId(), Transform{}, nullptr);
        builder.finishLights();
        out.scene->prepare();
        NodeId cam = cameraNode;
        if (cam != kNoNode) {
            const Node* n = scene.find(cam);
            if (!n) fail("there is no node " + std::to_string(cam) + " to use as the camera", "camera");
            if (n->type != "camera") fail(describe(*n) + " is not a camera node", "camera");
        } else if (auto first = firstVisibleCamera(scene, scene.rootId())) {
            cam = *first;
        }
        if (cam != kNoNode) out.camera = builder.viewOf(scene.node(cam), worldTransform(scene, cam));
    } catch (const BuildError& e) {
        return Result<DocumentScene>::failure(e.message, e.location);
    }
    return out;
}

Result<Camera> cameraForView(const RenderView& view, int width, int height) {
    Camera c;
    c.location = toPoint(view.position);
    c.lookAt = toPoint(view.target);
    c.up = toVector(view.up);
    c.rightHanded = true;
    const auto bad = [](const std::string& m) { return Result<Camera>::failure(m, "camera"); };
    for (double x : {view.position[0], view.position[1], view.position[2], view.target[0], view.target[1], view.target[2], view.up[0], view.up[1], view.up[2]})
        if (!std::isfinite(x)) return bad("the camera's position, target and up must be finite");
    if (c.lookAt == c.location) return bad("the camera's target must differ from its position");
    if (lengthSquared(c.up) == 0 || length(cross(normalized(c.lookAt - c.location), normalized(c.up))) < 1e-9)
        return bad("the camera's up must not be zero or parallel to the view direction");
    if (!(view.verticalFovDegrees > 0 && view.verticalFovDegrees < 180)) return bad("the camera's vertical field of view must lie in (0, 180) degrees");
    if (width < 1 || height < 1) return bad("the image needs a positive width and height");
    const double k = std::numbers::pi / 180;
    c.angleDegrees = 2 * std::atan(std::tan(0.5 * view.verticalFovDegrees * k) * width / height) / k;
    return c;
}

namespace {

/// Per-pixel coverage (alpha): the fraction of the N×N sub-pixel centres whose primary ray hits
/// something, on @p threads threads; false when cancelled.
bool coverage(const RenderScene& scene, int width, int height, int n, int threads, Context& context, std::vector<std::uint8_t>& alpha) {
    alpha.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0);
    std::atomic<int> nextRow{0}, doneRows{0};
    std::atomic<bool> stop{false};
    auto row = [&](int y) {
        for (int x = 0; x < width; ++x) {
            int hits = 0;
            for (int sy = 0; sy < n; ++sy)
                for (int sx = 0; sx < n; ++sx) {
                    const double px = x + (sx + 0.5) / n, py = y + (sy + 0.5) / n;  // n = 1: the pixel centre, as render()
                    if (scene.intersect(primaryRay(scene.camera, width, height, px, py), 0)) ++hits;
                }
            alpha[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)] =
                static_cast<std::uint8_t>(std::lround(255.0 * hits / (n * n)));
        }
        doneRows.fetch_add(1);
    };
    auto worker = [&] {
        for (int y; !stop.load(std::memory_order_relaxed) && (y = nextRow.fetch_add(1)) < height;) row(y);
    };
    std::vector<std::thread> pool;
    for (int i = 1; i < std::min(threads, height); ++i) pool.emplace_back(worker);
    // The calling thread works too, checking for cancel between its rows.
    for (int y; !stop.load();) {
        if (!context.progress(0.05 * doneRows.load() / height, "coverage")) {
            stop.store(true);
            break;
        }
        if ((y = nextRow.fetch_add(1)) >= height) break;
        row(y);
    }
    for (auto& t : pool) t.join();
    return !stop.load() && !context.cancelled();
}

}  // namespace

Result<DocumentRender> renderDocument(const Scene& scene, const RenderRequest& request, Context& context,
                                      const std::function<void(const RenderTile&)>& onTile, NodeId cameraNode) {
    const auto start = std::chrono::steady_clock::now();
    if (request.width < 1 || request.height < 1 || request.width > 65536 || request.height > 65536)
        return Result<DocumentRender>::failure("the image size must be 1 to 65536 pixels each way", kRendererId);
    if (request.samplesPerAxis < 1 || request.samplesPerAxis > 64)
        return Result<DocumentRender>::failure("samples per axis must be 1 to 64", kRendererId);
    auto built = buildDocumentScene(scene, context, cameraNode);
    if (!built) return Result<DocumentRender>::failureFrom(built);
    RenderScene& rs = *built->scene;
    std::optional<RenderView> view = request.view ? request.view : built->camera;
    if (!view) {
        // No camera: frame the bounded objects from the front (−y in LPS, the anterior view) with
        // +z up, as the app's 3-D view starts.
        const Aabb box = rs.boundedExtent();
        if (box.empty())
            return Result<DocumentRender>::failure("the scene has no visible camera node and nothing bounded to frame: add a camera", kRendererId);
        const Point3 centre{(box.min.x + box.max.x) / 2, (box.min.y + box.max.y) / 2, (box.min.z + box.max.z) / 2};
        const double radius = std::max(geom::length(box.max - box.min) / 2, 1e-6);
        RenderView framed;
        framed.verticalFovDegrees = 30;
        const double aspect = static_cast<double>(request.width) / request.height;
        const double halfAngle = std::atan(std::tan(framed.verticalFovDegrees * geom::kPi / 360) * std::min(1.0, aspect));
        const double distance = 1.05 * radius / std::sin(halfAngle);
        framed.position = {centre.x, centre.y - distance, centre.z};
        framed.target = {centre.x, centre.y, centre.z};
        framed.up = {0, 0, 1};
        context.warn("the scene has no visible camera node: a default camera frames it from the front (-y, +z up)", kRendererId);
        view = framed;
    }
    auto camera = cameraForView(*view, request.width, request.height);
    if (!camera) return Result<DocumentRender>::failureFrom(camera);
    rs.camera = *camera;
    rs.background = {request.background[0], request.background[1], request.background[2]};
    if (rs.lights.empty() && request.headlightWhenUnlit) rs.lights.push_back({rs.camera.location, {1, 1, 1}});

    const unsigned hardware = std::max(1u, std::thread::hardware_concurrency());
    const int threads = request.threads > 0 ? request.threads : static_cast<int>(hardware);
    std::vector<std::uint8_t> alpha;
    if (!coverage(rs, request.width, request.height, request.samplesPerAxis, threads, context, alpha))
        return Result<DocumentRender>::failure({cancelledDiagnostic(kRendererId)});

    DocumentRender out;
    RenderedImage& image = out.image;
    image.width = request.width;
    image.height = request.height;
    image.rgba.assign(static_cast<std::size_t>(request.width) * static_cast<std::size_t>(request.height) * 4, 0);
    RenderOptions options;
    options.width = request.width;
    options.height = request.height;
    options.samplesPerAxis = request.samplesPerAxis;
    options.adaptive = request.adaptive;
    options.adaptiveThreshold = request.adaptiveThreshold;
    options.threads = threads;
    options.progress = [&context](double f) { return context.progress(0.05 + 0.95 * f, "rendering"); };
    std::vector<std::uint8_t> tile;
    options.onTile = [&](const Image& linear, int x0, int y0, int x1, int y1) {
        // Tiles are handed over one at a time (Renderer.h), so one buffer serves them all.
        tile.resize(static_cast<std::size_t>(x1 - x0) * static_cast<std::size_t>(y1 - y0) * 4);
        std::size_t k = 0;
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) {
                const Rgb& p = linear.at(x, y);
                const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(request.width) + static_cast<std::size_t>(x);
                const std::uint8_t px[4] = {linearToSrgb8(p.r), linearToSrgb8(p.g), linearToSrgb8(p.b), alpha[i]};
                for (int c = 0; c < 4; ++c) {
                    tile[k++] = px[c];
                    image.rgba[i * 4 + static_cast<std::size_t>(c)] = px[c];
                }
            }
        if (onTile) onTile(RenderTile{x0, y0, x1 - x0, y1 - y0, tile.data()});
    };
    RenderStats stats;
    render(rs, options, stats);
    if (stats.cancelled || context.cancelled()) return Result<DocumentRender>::failure({cancelledDiagnostic(kRendererId)});
    image.rays = stats.rays;
    image.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    out.objects = rs.objectCount();
    out.lights = rs.lights.size();
    return out;
}

SceneRenderer makeWhittedRenderer() {
    SceneRenderer r;
    r.id = kRendererId;
    r.label = "Ray tracer (Whitted)";
    r.render = [](const Scene& scene, const RenderRequest& request, Context& context,
                  const std::function<void(const RenderTile&)>& onTile) -> Result<RenderedImage> {
        auto done = renderDocument(scene, request, context, onTile);
        if (!done) return Result<RenderedImage>::failureFrom(done);
        return std::move(done->image);
    };
    return r;
}

std::vector<NodeTypeSpec> raytracerNodeTypes() {
    const auto material = [] { return param::nodeRef("material", "material").makeOptional().withHelp("its material (else the nearest ancestor's)"); };
    std::vector<NodeTypeSpec> types;
    types.push_back({"raytracer.plane", "Plane", "The half-space normal·P <= distance (POV-Ray's plane), unbounded",
                     {param::vec3("normal", Vec3{0, 1, 0}).withHelp("outward normal of the boundary plane (not zero)"),
                      param::real("distance", 0.0).withUnits("mm").withHelp("the plane is normal·P = distance (|normal| units)"), material()},
                     NodePayload::None, false});
    types.push_back({"raytracer.polygon", "Polygon", "A planar polygon (odd/even rule), a surface",
                     {param::doubleList("points", std::vector<double>{0, 0, 0, 1, 0, 0, 0, 1, 0}).withListShape(3).withUnits("mm").withHelp("vertices x,y,z,... (at least 3, coplanar)"),
                      material()},
                     NodePayload::None, false});
    types.push_back({"raytracer.quadric", "Quadric", "A x² + B y² + C z² + D xy + E xz + F yz + G x + H y + I z + J = 0, solid where <= 0",
                     {param::doubleList("coefficients", std::vector<double>{1, 1, 1, 0, 0, 0, 0, 0, 0, -1}).withListShape(1, 10).withHelp("A..J in POV-Ray's order"),
                      material()},
                     NodePayload::None, false});
    return types;
}

}  // namespace isolab::raytracer
