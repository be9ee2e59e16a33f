// The document scene as a render scene, and the raytracer.whitted scene renderer (DocumentScene.h).
#include "DocumentScene.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numbers>

#include "Csg.h"
#include "MeshShape.h"
#include "NurbsShape.h"
#include "Primitives.h"
#include "isolab/geom/Parallel.h"
#include "isolab/plugin/SceneQuery.h"
#include "isolab/plugin/SceneTime.h"

namespace isolab::raytracer {

using namespace plugin;

namespace {

constexpr const char* kRendererId = "raytracer.whitted";

struct BuildError {
    std::string message, location;
};

[[noreturn]] void fail(std::string message, std::string location) { throw BuildError{std::move(message), std::move(location)}; }

/// The value of a scene query, or the query's failure thrown as a BuildError (caught by
/// buildDocumentScene): the node is named as every consumer names it (SceneQuery.h).
template <class T>
T take(Result<T> r) {
    if (!r) {
        for (const auto& d : r.diagnostics())
            if (d.severity == Severity::Error) throw BuildError{d.message, d.location};
        throw BuildError{r.errorText(), {}};
    }
    return std::move(*r);
}

double real(const Node& n, const std::string& key, double fallback) { return take(realProperty(n, key, fallback)); }

double positiveReal(const Node& n, const std::string& key, double fallback) {
    const double x = real(n, key, fallback);
    if (!(x > 0) || !std::isfinite(x)) fail("property '" + key + "' must be a positive number", describeNode(n));
    return x;
}

std::vector<double> list(const Node& n, const std::string& key) { return take(listProperty(n, key)); }
Vec3 vec3(const Node& n, const std::string& key, Vec3 fallback) { return take(vec3Property(n, key, fallback)); }
std::string text(const Node& n, const std::string& key, const std::string& fallback) { return take(textProperty(n, key, fallback)); }

Point3 toPoint(const Vec3& v) { return {v[0], v[1], v[2]}; }
Vector3 toVector(const Vec3& v) { return {v[0], v[1], v[2]}; }

std::shared_ptr<Material> materialFromDesc(const Node& n, Context& context) {
    const MaterialDesc d = take(materialFromNode(n));
    auto m = std::make_shared<Material>();  // ambient 0.1, diffuse 0.6 (the ray tracer's and POV-Ray's defaults)
    m->colour = {d.diffuse[0], d.diffuse[1], d.diffuse[2]};
    m->phong = (d.specular[0] + d.specular[1] + d.specular[2]) / 3;  // the Phong highlight is white: its mean strength
    m->phongSize = std::max(d.shininess, 1e-9);
    m->reflection = d.reflectivity;
    m->transmit = d.transparency;
    m->ior = d.refractiveIndex;
    if (d.emission[0] > 0 || d.emission[1] > 0 || d.emission[2] > 0)
        context.warn("the emission of " + describeNode(n) + " is for radiosity; the ray tracer ignores it", kRendererId);
    if (d.specular[0] != d.specular[1] || d.specular[1] != d.specular[2])
        context.warn("the specular colour of " + describeNode(n) + " is rendered as a white highlight of its mean strength", kRendererId);
    return m;
}

class Builder {
public:
    Builder(const Scene& scene, Context& context, RenderScene& out) : m_scene(scene), m_context(context), m_out(out) {}

    /// Adds what one visible node draws (walkScene gives its placement and material, and skips the
    /// operands of csg and sweep nodes).
    Status visit(const SceneItem& item) {
        const Node& n = item.node;
        const Transform& world = item.world;
        const Material* material = item.material ? materialOf(*item.material) : nullptr;
        const std::string& type = n.type;
        if (type == "group" || type == "camera" || type == "material" || type == "animation" || type == "overlay" ||
            type == "labelmap") {
        } else if (type == "primitive" || type == "raytracer.plane" || type == "raytracer.polygon" || type == "raytracer.quadric") {
            addObject(std::make_shared<Transformed>(exactShape(n), world, material));
        } else if (type == "csg") {
            addObject(std::make_shared<Transformed>(csgSurfaces(n), world, material));
        } else if (type == "surface") {
            // Exact: the control points in scene coordinates (worldSurface, the same placement as
            // item.world), intersected by Newton's method (NurbsShape.h); a mesh payload is ignored.
            const SurfaceDesc desc = take(worldSurface(m_scene, n.id));
            addObject(std::make_shared<Transformed>(take(NurbsShape::create(desc.surface, describeNode(n))), Transform{}, material));
        } else if (type == "light") {
            light(take(lightFromNode(n, world)));
        } else if (n.mesh) {  // mesh, sweep, isosurfaces and plugin types with a mesh payload
            if (n.mesh->triangleCount() == 0) {
                m_context.warn(describeNode(n) + " has an empty mesh; skipped", kRendererId);
            } else {
                addObject(std::make_shared<Transformed>(std::make_shared<MeshShape>(*n.mesh), world, material));
            }
        } else if (type == "mesh") {
            m_context.warn(describeNode(n) + " has no mesh payload; skipped", kRendererId);
        } else if (type == "volume" && !n.children.empty()) {
            // Drawn through its children (the app saves a volume's isosurfaces as its mesh children).
        } else {
            m_context.warn(describeNode(n) + " is not drawn by the ray tracer (" + (type == "volume" ? "a volume" : type == "curve" ? "a curve" : type == "sweep" ? "a sweep without a mesh" : "unknown type") + "); skipped", kRendererId);
        }
        return Ok{};
    }

    /// Directional lights need the scene's extent: placed once every object is in.
    void finishLights() {
        const Aabb& box = m_bounds;
        const Point3 centre = box.empty() ? Point3{} : box.centre();
        const double radius = box.empty() ? 1.0 : std::max(1.0, 0.5 * length(box.max - box.min));
        for (const auto& [direction, colour] : m_directional) m_out.lights.push_back({centre - direction * (1e5 * radius), colour});
    }

private:
    void addObject(ShapePtr shape) {
        if (const Aabb b = shape->bounds(); !b.empty() && b.finite()) m_bounds.extend(b);
        m_out.add(std::move(shape), nullptr);
    }

    /// The render material of a material node (made once per node).
    const Material* materialOf(const Node& materialNode) {
        if (auto it = m_materials.find(materialNode.id); it != m_materials.end()) return it->second;
        const Material* m = m_out.keep(materialFromDesc(materialNode, m_context));
        m_materials[materialNode.id] = m;
        return m;
    }

    /// A node's own material (the inherited one is applied by the enclosing object).
    const Material* ownMaterialOf(const Node& n) {
        const Node* m = take(ownMaterial(m_scene, n));
        return m ? materialOf(*m) : nullptr;
    }

    /// The exact shape of a primitive or raytracer.* node in its local frame: the canonical frame of
    /// libgeom's tessellation of the same node (geom/Primitives.h).
    ShapePtr exactShape(const Node& n) {
        ShapePtr s;
        if (n.type == "raytracer.plane") {
            const Vector3 normal = toVector(vec3(n, "normal", {0, 1, 0}));
            if (lengthSquared(normal) == 0) fail("property 'normal' must not be the zero vector", describeNode(n));
            s = std::make_shared<Plane>(normal, real(n, "distance", 0.0));
        } else if (n.type == "raytracer.polygon") {
            const auto l = list(n, "points");
            if (l.size() % 3 != 0 || l.size() < 9) fail("property 'points' must hold at least 3 points (x,y,z,...)", describeNode(n));
            std::vector<Point3> pts;
            for (std::size_t i = 0; i < l.size(); i += 3) pts.push_back({l[i], l[i + 1], l[i + 2]});
            Vector3 normal;
            for (std::size_t i = 0; i < pts.size(); ++i) normal += cross(pts[i] - pts[0], pts[(i + 1) % pts.size()] - pts[0]);
            if (length(normal) == 0) fail("its points do not span a plane", describeNode(n));
            s = std::make_shared<Polygon>(std::move(pts));
        } else if (n.type == "raytracer.quadric") {
            const auto l = list(n, "coefficients");
            if (l.size() != 10) fail("property 'coefficients' must hold the 10 numbers A..J", describeNode(n));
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
                if (!(size[0] > 0 && size[1] > 0 && size[2] > 0)) fail("property 'size' must be positive", describeNode(n));
                s = std::make_shared<Box>(Point3{-size[0] / 2, -size[1] / 2, -size[2] / 2}, Point3{size[0] / 2, size[1] / 2, size[2] / 2});
            } else if (shape == "disc") {
                s = std::make_shared<Disc>(positiveReal(n, "radius", 1.0));
            } else if (shape == "torus") {
                const double major = positiveReal(n, "radius", 1.0), minor = positiveReal(n, "minor_radius", 0.25);
                if (!(minor < major)) fail("property 'minor_radius' must be smaller than 'radius' (a ring torus)", describeNode(n));
                s = std::make_shared<Torus>(major, minor);
            } else if (shape == "superquadric") {
                const Vec3 size = vec3(n, "size", {1, 1, 1}), e = vec3(n, "exponents", {1, 1, 1});
                if (!(size[0] > 0 && size[1] > 0 && size[2] > 0)) fail("property 'size' must be positive", describeNode(n));
                if (!(e[0] > 0 && e[1] > 0)) fail("property 'exponents' must be positive", describeNode(n));
                s = std::make_shared<Superquadric>(toVector(size), e[0], e[1]);  // (north-south n, east-west e, unused)
            } else {
                fail("unknown primitive shape '" + shape + "'", describeNode(n));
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
            s = groupShape(n);
        } else if (n.type == "surface") {
            fail("a surface cannot be a CSG operand: the ray tracer intersects it as a surface, without an inside "
                 "(make its tessellation a mesh node to use it in CSG)", describeNode(n));
        } else if (n.mesh && n.mesh->triangleCount() > 0) {
            s = std::make_shared<MeshShape>(*n.mesh);
        } else {
            fail("cannot be a CSG operand (a primitive, csg, group or mesh node is needed)", describeNode(n));
        }
        if (!s) fail("an empty CSG operand", describeNode(n));
        if (!s->isSolid()) fail("a CSG operand must be a solid (not a disc, polygon or open surface)", describeNode(n));
        return std::make_shared<Transformed>(s, take(localTransform(n)), ownMaterialOf(n));
    }

    static CsgOp toCsgOp(geom::CsgOperation op) {
        return op == geom::CsgOperation::Intersection ? CsgOp::Intersection : op == geom::CsgOperation::Difference ? CsgOp::Difference : CsgOp::Union;
    }

    ShapePtr fold(const std::vector<NodeId>& operands, CsgOp op) {
        ShapePtr result;
        for (NodeId child : operands) {
            ShapePtr s = operand(child);
            result = result ? std::make_shared<CsgShape>(op, result, s) : s;
        }
        return result;
    }

    /// A group operand is the union of its children that are operands.
    ShapePtr groupShape(const Node& n) {
        std::vector<NodeId> operands;
        for (NodeId c : n.children)
            if (isCsgOperand(m_scene.node(c))) operands.push_back(c);
        return fold(operands, CsgOp::Union);
    }

    ShapePtr csgShape(const Node& n) {
        const CsgOperands csg = take(csgOperands(m_scene, n.id));
        return fold(csg.operands, toCsgOp(csg.operation));
    }

    /// A csg node drawn as a whole: a union (not a merge) is POV-Ray's, every operand's surface
    /// (SurfaceUnion), unions among its operands too; as an operand it is the merge (csgShape).
    ShapePtr csgSurfaces(const Node& n) {
        const CsgOperands csg = take(csgOperands(m_scene, n.id));
        if (text(n, "operation", "union") != "union" || csg.operands.size() < 2) return csgShape(n);
        std::vector<ShapePtr> surfaces;
        for (NodeId child : csg.operands) {
            const Node& c = m_scene.node(child);
            surfaces.push_back(c.type == "csg" ? std::make_shared<Transformed>(csgSurfaces(c), take(localTransform(c)), ownMaterialOf(c))
                                               : operand(child));
        }
        return std::make_shared<SurfaceUnion>(std::move(surfaces));
    }

    void light(const LightDesc& l) {
        const Rgb colour{l.colour[0], l.colour[1], l.colour[2]};
        const std::string where = describeNode(m_scene.node(l.node));
        if (l.kind == "directional") {
            m_context.warn(where + ": a directional light is rendered as a point light far away against its direction", kRendererId);
            m_directional.push_back({toVector(l.direction), colour});
            return;
        }
        if (l.kind == "spot") m_context.warn(where + ": a spot light is rendered as a point light (its cone is ignored)", kRendererId);
        if (l.kind == "area") m_context.warn(where + ": an area light is rendered as a point light at its position (hard shadows)", kRendererId);
        m_out.lights.push_back({toPoint(l.position), colour});
    }

    const Scene& m_scene;
    Context& m_context;
    RenderScene& m_out;
    std::map<NodeId, const Material*> m_materials;
    std::vector<std::pair<Vector3, Rgb>> m_directional;
    Aabb m_bounds;  ///< of the bounded objects, for directional lights
};

}  // namespace

Result<DocumentScene> buildDocumentScene(const Scene& scene, Context& context, NodeId cameraNode) {
    if (auto ok = checkScene(scene); !ok) return Result<DocumentScene>::failureFrom(ok);
    DocumentScene out;
    out.scene = std::make_shared<RenderScene>();
    try {
        Builder builder(scene, context, *out.scene);
        if (auto ok = walkScene(scene, [&](const SceneItem& item) { return builder.visit(item); }); !ok)
            return Result<DocumentScene>::failureFrom(ok);
        builder.finishLights();
        out.scene->prepare();
        NodeId cam = cameraNode;
        if (cam != kNoNode) {
            const Node* n = scene.find(cam);
            if (!n) fail("there is no node " + std::to_string(cam) + " to use as the camera", "camera");
            if (n->type != "camera") fail(describeNode(*n) + " is not a camera node", "camera");
        } else {
            cam = firstVisibleCamera(scene);
        }
        if (cam != kNoNode) out.camera = take(cameraFromNode(scene.node(cam), take(worldTransform(scene, cam))));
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
/// something, one row per chunk on @p threads workers (geom::parallelFor); false when cancelled.
bool coverage(const RenderScene& scene, int width, int height, int n, int threads, Context& context, std::vector<std::uint8_t>& alpha) {
    alpha.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0);
    const auto rows = [&](std::int64_t begin, std::int64_t end) {
        for (auto y = static_cast<int>(begin); y < end; ++y)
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
        return true;
    };
    geom::ParallelOptions options;
    options.threads = threads;
    options.progress = [&context](double f) { return context.progress(0.05 * f, "coverage"); };
    return geom::parallelFor(height, rows, options) && !context.cancelled();
}

}  // namespace

Result<DocumentRender> renderDocument(const Scene& scene, const RenderRequest& request, Context& context,
                                      const std::function<void(const RenderTile&)>& onTile, NodeId cameraNode) {
    const auto start = std::chrono::steady_clock::now();
    if (request.width < 1 || request.height < 1 || request.width > 65536 || request.height > 65536)
        return Result<DocumentRender>::failure("the image size must be 1 to 65536 pixels each way", kRendererId);
    if (request.samplesPerAxis < 1 || request.samplesPerAxis > 64)
        return Result<DocumentRender>::failure("samples per axis must be 1 to 64", kRendererId);
    // The scene at the request's time: every consumer evaluates animation the one way (SceneTime.h).
    auto atTime = sceneAtTime(scene, request.time);
    if (!atTime) return Result<DocumentRender>::failureFrom(atTime);
    auto built = buildDocumentScene(*atTime, context, cameraNode);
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

    const int threads = geom::workerCount(request.threads);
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
