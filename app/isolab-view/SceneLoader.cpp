// isolab-view's scene loading: a document scene walked through SceneQuery into meshes, CSG, planes, lights and the camera.
#include "SceneLoader.h"
#include "SceneShapes.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "isolab/geom/CsgTree.h"
#include "isolab/geom/MeshTransform.h"
#include "isolab/geom/Primitives.h"
#include "isolab/geom/Sweep.h"
#include "isolab/geom/Transform.h"
#include "isolab/plugin/Algorithm.h"
#include "isolab/plugin/IO.h"
#include "isolab/plugin/PluginHost.h"
#include "isolab/plugin/Scene.h"
#include "isolab/plugin/SceneDisplay.h"
#include "isolab/plugin/SceneFile.h"
#include "isolab/plugin/SceneQuery.h"
#include "isolab/plugin/SceneTime.h"

namespace isolab::view {
namespace {

using plugin::Node;
using plugin::NodeId;
using plugin::Value;
using Colour = std::array<float, 3>;
using detail::listOf;
using detail::polygonMesh;
using detail::QueryError;
using detail::real;
using detail::splitCreases;
using detail::take;
using detail::text;
using detail::vec3;

geom::Vector3 vector(const plugin::Vec3& v) { return {v[0], v[1], v[2]}; }

struct PlaneToDraw {
    geom::Vector3 normal;  ///< unit, world
    double distance = 0;   ///< normal · p = distance, world
    std::optional<Colour> colour;
    std::string name;
};

class Walker {
public:
    Walker(const plugin::Scene& scene, std::string location, const std::vector<std::pair<std::uint64_t, std::string>>& pointers,
           SceneOptions options)
        : m_scene(scene), m_location(std::move(location)), m_options(options) {
        for (const auto& [id, pointer] : pointers) m_pointers[id] = pointer;
    }

    Result<LoadedScene> run() {
        try {
            if (auto ok = plugin::checkScene(m_scene); !ok) return located(ok.diagnostics());
            if (const NodeId cam = plugin::firstVisibleCamera(m_scene); cam != plugin::kNoNode)
                setCamera(m_scene.node(cam), take(plugin::worldTransform(m_scene, cam)));
            if (auto ok = plugin::walkScene(m_scene, [this](const plugin::SceneItem& item) { return visit(item); }); !ok)
                return located(ok.diagnostics());
        } catch (const QueryError& e) {
            return located({e.diagnostic});
        }
        addPlanes();
        return std::move(m_out);
    }

private:
    /// A scene query's failure, its location prefixed with the file's: "doc.json: csg 'Cut' (node 7)".
    Result<LoadedScene> located(std::vector<Diagnostic> diagnostics) const {
        for (auto& d : diagnostics) d.location = d.location.empty() ? m_location : m_location + ": " + d.location;
        return Result<LoadedScene>::failure(std::move(diagnostics));
    }

    /// "doc.json: /nodes/3" or "scene.pov: node 7".
    std::string where(const Node& n) const {
        auto it = m_pointers.find(n.id);
        return m_location + ": " + (it != m_pointers.end() ? it->second : "node " + std::to_string(n.id));
    }
    std::string describe(const Node& n) const {
        return where(n) + " ('" + n.name + "', " + n.type + ")";
    }
    void warn(const Node& n, const std::string& message) { m_out.warnings.push_back(describe(n) + ": " + message); }

    static geom::Transform localTransform(const Node& n) { return take(plugin::localTransform(n)); }

    static Colour diffuseOf(const Node& material) {
        const auto d = take(plugin::materialFromNode(material)).diffuse;
        return Colour{static_cast<float>(std::clamp(d[0], 0.0, 1.0)), static_cast<float>(std::clamp(d[1], 0.0, 1.0)),
                      static_cast<float>(std::clamp(d[2], 0.0, 1.0))};
    }
    /// The material its "material" property refers to (else none: the caller inherits the parent's).
    std::optional<Colour> materialColour(const Node& n) const {
        if (const Node* m = take(plugin::ownMaterial(m_scene, n))) return diffuseOf(*m);
        return std::nullopt;
    }

    /// The material of the first operand that has one, depth first (nullopt: none has).
    std::optional<Colour> firstOperandColour(const Node& n) const {
        for (NodeId child : n.children) {
            const Node& c = m_scene.node(child);
            if (!plugin::isCsgOperand(c)) continue;
            if (auto own = materialColour(c)) return own;
            if (auto below = firstOperandColour(c)) return below;
            return std::nullopt;  // the first operand decides
        }
        return std::nullopt;
    }

    void addMesh(const Node& n, geom::TriangleMesh mesh, const geom::Transform& world, const std::optional<Colour>& colour,
                 bool framed = true) {
        if (mesh.triangles.empty()) {
            warn(n, "no triangles to draw");
            return;
        }
        if (!(world == geom::Transform{})) geom::transformMesh(mesh, world);
        // Vertex colours that are baked radiosity (a mesh node's baked_lighting) are drawn unlit.
        const bool unlit = mesh.hasColours() && take(plugin::boolProperty(n, "baked_lighting", false));
        m_out.meshes.push_back({"'" + n.name + "' (" + n.type + ", node " + std::to_string(n.id) + ")", std::move(mesh), colour, framed, unlit,
                                m_opacity});
        ++m_out.objects;
    }

    /// A csg union is drawn as its operands, each with its own placement and material (POV-Ray's
    /// union keeps the inner surfaces; merge is the one boundary): the ray tracer's picture. Their
    /// visible flags are the CSG editor's hiding and are ignored, as the renderers ignore them.
    Status visitUnionOperands(const plugin::SceneItem& item) {
        for (NodeId child : item.node.children) {
            const Node& c = m_scene.node(child);
            if (!plugin::isCsgOperand(c)) continue;
            auto local = plugin::localTransform(c);
            if (!local) return Status::failureFrom(local);
            auto own = plugin::ownMaterial(m_scene, c);
            if (!own) return Status::failureFrom(own);
            if (auto ok = visit(plugin::SceneItem{c, item.world * *local, *own ? *own : item.material}); !ok) return ok;
            if (c.type != "group") continue;
            for (NodeId member : c.children)  // a group operand: the union of its (visible) members
                if (auto ok = plugin::walkScene(m_scene, [this](const plugin::SceneItem& i) { return visit(i); }, member); !ok) return ok;
        }
        return Ok{};
    }

    /// Draws one visible node (walkScene places it, gives its material and skips the operands of
    /// csg and sweep nodes).
    Status visit(const plugin::SceneItem& item) {
        const Node& n = item.node;
        if (plugin::isCsgUnion(n)) return visitUnionOperands(item);
        // Its material's transparency (as the 3-D view draws it): 1 − transparency of opacity.
        m_opacity = 1.0f;
        if (item.material)
            if (auto desc = plugin::materialFromNode(*item.material)) m_opacity = static_cast<float>(std::clamp(1.0 - desc->transparency, 0.0, 1.0));
        const geom::Transform& world = item.world;
        const std::optional<Colour> colour = item.material ? std::optional<Colour>(diffuseOf(*item.material)) : std::nullopt;

        const bool payload = n.mesh && !n.mesh->triangles.empty();
        const bool payloadFits = payload && (n.type != "primitive" || plugin::payloadMatchesShape(n));
        if (payload && !payloadFits)
            warn(n, "its mesh payload does not lie where its shape does (a preview in the wrong frame?): "
                    "tessellated from the shape's properties instead");
        if (payloadFits) {
            addMesh(n, *n.mesh, world, colour);
        } else if (n.type == "primitive") {
            auto mesh = plugin::displayMesh(n);  // libgeom's tessellation (SceneDisplay.h)
            if (mesh && !mesh->hasCornerNormals()) splitCreases(*mesh);
            if (mesh) addMesh(n, std::move(*mesh), world, colour);
            else warn(n, mesh.diagnostics().empty() ? mesh.errorText() : mesh.diagnostics().front().message);
        } else if (n.type == "csg") {
            // One mesh, one colour: the ray tracer colours each surface by its leaf's material (a
            // child's wins over its parent's), so the first operand's material wins here.
            const std::optional<Colour> operand = firstOperandColour(n);
            drawCsg(n, world, operand ? operand : colour);
        } else if (n.type == "raytracer.plane") {
            addPlane(n, world, colour);
        } else if (n.type == "raytracer.polygon") {
            auto mesh = polygonMesh(n);
            if (mesh) addMesh(n, std::move(*mesh), world, colour);
            else warn(n, mesh.errorText());
        } else if (n.type == "raytracer.quadric") {
            warn(n, "quadric surfaces are unbounded and not tessellated: skipped");
        } else if (n.type == "light") {
            addLight(n, world);
        } else if (n.type == "sweep") {
            warn(n, "a sweep without a mesh payload is not drawn (run the sweep algorithm to make its mesh)");
        } else if (plugin::hasDisplayMesh(n.type)) {  // curves as thin tubes, surfaces tessellated (SceneDisplay.h)
            auto mesh = plugin::displayMesh(n);
            if (mesh) addMesh(n, std::move(*mesh), world, colour);
            else warn(n, mesh.errorText());
        } else if (n.type == "volume") {
            // Its children (the app saves a volume's isosurfaces as its mesh children) are drawn.
            if (n.children.empty()) warn(n, "volumes are not drawn by isolab-view (extract an isosurface first)");
        } else if (n.type == "mesh") {
            warn(n, "a mesh node without triangles");
        } else if (n.type != "group" && n.type != "light" && n.type != "camera" && n.type != "material" && n.type != "animation" &&
                   n.type != "overlay" && n.type != "labelmap") {  // (overlays and label maps are drawn on slices: nothing in 3-D)
            warn(n, "isolab-view cannot draw nodes of type '" + n.type + "': skipped");
        }
        return Ok{};
    }

    // --- CSG: the children as a libgeom CsgTree, meshed through level sets ---

    Result<geom::CsgNodePtr> csgOperand(const Node& n, const geom::Transform& csgFromParent) const {
        const geom::Transform t = csgFromParent * localTransform(n);
        const auto fail = [&](const std::string& why) { return Result<geom::CsgNodePtr>::failure(describe(n) + ": " + why); };
        if (n.type == "primitive") {
            const std::string shape = text(n, "shape", "sphere");
            const double r = real(n, "radius", 1), h = real(n, "height", 1), minor = real(n, "minor_radius", 0.25);
            const auto size = vec3(n, "size", {1, 1, 1}), exps = vec3(n, "exponents", {1, 1, 1});
            const bool capped = text(n, "caps", "closed") != "open";
            if (shape == "sphere") return geom::CsgNode::leaf(geom::CsgSphere{r}, t);
            if (shape == "box") return geom::CsgNode::leaf(geom::CsgBox{size[0] / 2, size[1] / 2, size[2] / 2}, t);
            if (shape == "cylinder" && capped) return geom::CsgNode::leaf(geom::CsgCylinder{r, h}, t);
            if (shape == "cone" && capped) return geom::CsgNode::leaf(geom::CsgCone{r, 0, h}, t);
            if (shape == "torus") return geom::CsgNode::leaf(geom::CsgTorus{r, minor}, t);
            if (shape == "superquadric")
                return geom::CsgNode::leaf(geom::CsgSuperquadric{size[0], size[1], size[2], exps[0], exps[1]}, t);
            return fail("a " + shape + (capped ? "" : " with open caps") + " is not a solid CSG operand");
        }
        if (n.type == "csg") return csgTree(n, t);
        if (n.mesh && !n.mesh->triangles.empty()) return geom::CsgNode::leaf(geom::CsgMeshShape{n.mesh}, t);
        if (n.type == "group") {
            // A group operand is the union of its children.
            geom::CsgNodePtr acc;
            for (NodeId child : n.children) {
                const Node& c = m_scene.node(child);
                if (!plugin::isCsgOperand(c)) continue;
                auto operand = csgOperand(c, t);
                if (!operand) return operand;
                acc = acc ? geom::CsgNode::combine(geom::CsgOperation::Union, acc, *operand) : *operand;
            }
            if (!acc) return fail("an empty group is not a CSG operand");
            return acc;
        }
        return fail("not a solid CSG operand");
    }

    /// Points of the leaves of @p node in its frame (coarse tessellations, for bounds).
    static void leafPoints(const geom::CsgNode& node, std::vector<geom::Point3>& out) {
        if (const auto* op = node.asOperation()) {
            leafPoints(*op->left, out);
            leafPoints(*op->right, out);
            return;
        }
        const geom::TriangleMesh mesh = geom::tessellateLeaf(*node.asLeaf(), 0.5);
        for (const auto& p : mesh.positions) out.push_back({p[0], p[1], p[2]});
    }

    /// The operation folded left over the geometric children: difference is c0 − c1 − c2 ...
    /// A raytracer.plane operand (the half-space normal·P <= distance) becomes a box on the inner
    /// side of its plane that holds the other operands with room to spare, so intersections and
    /// differences with it are exact within the bounds; the box stands for the rest of the
    /// half-space (a union with a plane is bounded by it).
    Result<geom::CsgNodePtr> csgTree(const Node& n, const geom::Transform& t) const {
        const plugin::CsgOperands csg = take(plugin::csgOperands(m_scene, n.id));
        const geom::CsgOperation operation = csg.operation;
        std::vector<geom::CsgNodePtr> operands;
        std::vector<const Node*> planes;  // by operand slot; nullptr for bounded operands
        for (NodeId child : csg.operands) {
            const Node& c = m_scene.node(child);
            if (c.type == "raytracer.plane") {
                operands.push_back(nullptr);
                planes.push_back(&c);
                continue;
            }
            auto operand = csgOperand(c, t);
            if (!operand) return operand;
            operands.push_back(*operand);
            planes.push_back(nullptr);
        }
        if (std::any_of(planes.begin(), planes.end(), [](const Node* p) { return p != nullptr; })) {
            std::vector<geom::Point3> points;
            for (const auto& o : operands)
                if (o) leafPoints(*o, points);
            if (points.empty()) return Result<geom::CsgNodePtr>::failure(describe(n) + ": a CSG of planes alone is unbounded");
            geom::Vector3 centre{0, 0, 0};
            for (const auto& p : points) centre += geom::Vector3{p.x, p.y, p.z};
            centre /= static_cast<double>(points.size());
            double radius = 0;
            for (const auto& p : points) radius = std::max(radius, geom::length(geom::Vector3{p.x, p.y, p.z} - centre));
            radius = 1.2 * radius + 4 * voxelSizeOf(n);
            for (std::size_t i = 0; i < operands.size(); ++i) {
                if (!planes[i]) continue;
                const Node& pn = *planes[i];
                const geom::Transform pt = t * localTransform(pn);
                const geom::Vector3 ln = vector(vec3(pn, "normal", {0, 1, 0}));
                const double len = geom::length(ln), d = real(pn, "distance", 0);
                if (!(len > 0)) return Result<geom::CsgNodePtr>::failure(describe(pn) + ": a plane needs a non-zero normal");
                const geom::Point3 on = pt(geom::Point3{0, 0, 0} + ln * (d / (len * len)));
                const geom::Normal3 wn = pt(geom::Normal3{ln.x, ln.y, ln.z});
                const geom::Vector3 w = geom::normalized(geom::Vector3{wn.x, wn.y, wn.z});
                const double offset = geom::dot(w, centre - geom::Vector3{on.x, on.y, on.z});  // < 0: the centre is inside
                const double half = radius + std::abs(offset);
                const geom::Vector3 helper = std::abs(w.x) < 0.9 ? geom::Vector3{1, 0, 0} : geom::Vector3{0, 1, 0};
                const geom::Vector3 u = geom::normalized(geom::cross(helper, w)), v = geom::cross(w, u);
                // The box's +w face on the plane, over the foot of the centre.
                const geom::Vector3 foot = centre - w * offset;
                const geom::Vector3 boxCentre = foot - w * half;
                const auto frame = geom::Transform::fromFrame({boxCentre.x, boxCentre.y, boxCentre.z}, u, v, w);
                if (!frame) return Result<geom::CsgNodePtr>::failure(describe(pn) + ": a degenerate plane");
                operands[i] = geom::CsgNode::leaf(geom::CsgBox{half, half, half}, *frame);
            }
        }
        geom::CsgNodePtr acc;
        for (const auto& o : operands) acc = acc ? geom::CsgNode::combine(operation, acc, o) : o;
        return acc;
    }

    double voxelSizeOf(const Node& n) const { return m_options.voxelSize ? *m_options.voxelSize : real(n, "voxel_size", 0.5); }

    void drawCsg(const Node& n, const geom::Transform& world, const std::optional<Colour>& colour) {
        auto tree = csgTree(n, geom::Transform{});
        if (!tree) {
            m_out.warnings.push_back(tree.errorText() + (tree.errorText().find(describe(n)) == 0 ? "" : " (in " + describe(n) + ")"));
            return;
        }
        geom::CsgTreeOptions options;
        options.csg.voxelSizeMm = voxelSizeOf(n);
        auto mesh = geom::meshFromCsgTree(**tree, options);
        if (!mesh) {
            warn(n, "polygon CSG failed: " + mesh.errorText());
            return;
        }
        if (mesh->mesh.triangles.empty()) {
            warn(n, "the CSG result is empty");
            return;
        }
        if (!m_options.voxelSize) {
            // A hint where the level sets are coarse for the object (POV scenes in small units).
            std::array<float, 3> lo{1e30f, 1e30f, 1e30f}, hi{-1e30f, -1e30f, -1e30f};
            for (const auto& p : mesh->mesh.positions)
                for (std::size_t i = 0; i < 3; ++i) {
                    lo[i] = std::min(lo[i], p[i]);
                    hi[i] = std::max(hi[i], p[i]);
                }
            const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
            if (options.csg.voxelSizeMm > extent / 25) {
                char hint[160];
                std::snprintf(hint, sizeof hint, "voxel_size %g mm is coarse for its %.3g mm extent (--voxel-size MM overrides it)",
                              options.csg.voxelSizeMm, extent);
                warn(n, hint);
            }
        }
        addMesh(n, std::move(mesh->mesh), world, colour);
    }

    // --- ray tracer types ---

    void addPlane(const Node& n, const geom::Transform& world, const std::optional<Colour>& colour) {
        const auto nl = vec3(n, "normal", {0, 1, 0});
        const double d = real(n, "distance", 0);
        const geom::Vector3 localNormal = vector(nl);
        const double len = geom::length(localNormal);
        if (!(len > 0) || !std::isfinite(d)) {
            warn(n, "a plane needs a non-zero normal and a finite distance");
            return;
        }
        // The plane N·P = d (N as given, as the ray tracer reads it), moved to world coordinates.
        const geom::Vector3 unit = localNormal / len;
        const geom::Point3 onPlane = world(geom::Point3{unit.x * d / len, unit.y * d / len, unit.z * d / len});
        const geom::Normal3 wn = world(geom::Normal3{unit.x, unit.y, unit.z});
        const geom::Vector3 normal = geom::normalized(geom::Vector3{wn.x, wn.y, wn.z});
        m_planes.push_back({normal, geom::dot(normal, geom::Vector3{onPlane.x, onPlane.y, onPlane.z}), colour,
                            "'" + n.name + "' (" + n.type + ", node " + std::to_string(n.id) + ")"});
        ++m_out.objects;
    }

    void addPlanes() {
        if (m_planes.empty()) return;
        // The cube the planes are clipped to: three times the bounding radius of the finite objects
        // and the camera, about their centre.
        constexpr double inf = std::numeric_limits<double>::infinity();
        geom::Point3 lo{inf, inf, inf}, hi{-inf, -inf, -inf};
        const auto include = [&](double x, double y, double z) {
            lo = {std::min(lo.x, x), std::min(lo.y, y), std::min(lo.z, z)};
            hi = {std::max(hi.x, x), std::max(hi.y, y), std::max(hi.z, z)};
        };
        for (const auto& m : m_out.meshes)
            for (const auto& p : m.mesh.positions) include(p[0], p[1], p[2]);
        if (m_out.camera) include(m_out.camera->position[0], m_out.camera->position[1], m_out.camera->position[2]);
        if (lo.x > hi.x) lo = hi = {0, 0, 0};
        const geom::Point3 c{(lo.x + hi.x) / 2, (lo.y + hi.y) / 2, (lo.z + hi.z) / 2};
        const double radius = std::max(0.5 * std::sqrt((hi.x - lo.x) * (hi.x - lo.x) + (hi.y - lo.y) * (hi.y - lo.y) +
                                                       (hi.z - lo.z) * (hi.z - lo.z)),
                                       1.0);
        const double half = 3 * radius;
        for (const auto& plane : m_planes) {
            const geom::Vector3& nrm = plane.normal;
            const geom::Vector3 cv{c.x, c.y, c.z};
            const geom::Vector3 foot = cv + nrm * (plane.distance - geom::dot(nrm, cv));
            const geom::Vector3 helper = std::abs(nrm.x) < 0.9 ? geom::Vector3{1, 0, 0} : geom::Vector3{0, 1, 0};
            const geom::Vector3 u = geom::normalized(geom::cross(helper, nrm));
            const geom::Vector3 v = geom::cross(nrm, u);
            const double big = 4 * half;
            std::vector<geom::Vector3> poly{foot + (u * -big) + (v * -big), foot + (u * big) + (v * -big), foot + (u * big) + (v * big),
                                            foot + (u * -big) + (v * big)};
            // Sutherland–Hodgman against the six faces of the cube.
            for (int axis = 0; axis < 3; ++axis)
                for (double side : {-1.0, 1.0}) {
                    const double limit = (axis == 0 ? c.x : axis == 1 ? c.y : c.z) + side * half;
                    const auto inside = [&](const geom::Vector3& p) { return side * (p[axis] - limit) <= 0; };
                    std::vector<geom::Vector3> out;
                    for (std::size_t i = 0; i < poly.size(); ++i) {
                        const geom::Vector3& a = poly[i];
                        const geom::Vector3& b = poly[(i + 1) % poly.size()];
                        const bool ia = inside(a), ib = inside(b);
                        if (ia) out.push_back(a);
                        if (ia != ib) {
                            const double s = (a[axis] - limit) / (a[axis] - b[axis]);
                            out.push_back(a + (b - a) * s);
                        }
                    }
                    poly = std::move(out);
                    if (poly.size() < 3) break;
                }
            if (poly.size() < 3) {
                m_out.warnings.push_back(m_location + ": plane " + plane.name + ": outside the scene's bounds, not drawn");
                continue;
            }
            geom::TriangleMesh mesh;
            for (const auto& p : poly) {
                mesh.positions.push_back({static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
                mesh.normals.push_back({static_cast<float>(nrm.x), static_cast<float>(nrm.y), static_cast<float>(nrm.z)});
            }
            for (std::uint32_t i = 1; i + 1 < poly.size(); ++i) mesh.triangles.push_back({0, i, i + 1});
            m_out.meshes.push_back({plane.name, std::move(mesh), plane.colour, false});
        }
    }

    void addLight(const Node& n, const geom::Transform& world) {
        const plugin::LightDesc l = take(plugin::lightFromNode(n, world));
        SceneLight light;
        for (std::size_t i = 0; i < 3; ++i) light.colour[i] = static_cast<float>(l.colour[i]);
        if (l.kind == "directional") {
            light.position = {static_cast<float>(-l.direction[0]), static_cast<float>(-l.direction[1]), static_cast<float>(-l.direction[2]), 0};
        } else {
            if (l.kind != "point") warn(n, "a " + l.kind + " light is shaded as a point light at its position");
            light.position = {static_cast<float>(l.position[0]), static_cast<float>(l.position[1]), static_cast<float>(l.position[2]), 1};
        }
        if (static_cast<int>(m_out.lights.size()) == kMaxLights)
            warn(n, "more than " + std::to_string(kMaxLights) + " lights: only the first " + std::to_string(kMaxLights) + " shade the view");
        m_out.lights.push_back(light);
    }

    void setCamera(const Node& n, const geom::Transform& world) {
        const plugin::RenderView v = take(plugin::cameraFromNode(n, world));
        SceneCamera cam;
        const auto f = [](const plugin::Vec3& p) { return std::array<float, 3>{static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2])}; };
        cam.position = f(v.position);
        cam.target = f(v.target);
        cam.up = f(v.up);
        cam.fovYDeg = static_cast<float>(v.verticalFovDegrees);
        cam.node = describe(n);
        m_out.camera = cam;
    }

    const plugin::Scene& m_scene;
    std::string m_location;
    SceneOptions m_options;
    std::map<std::uint64_t, std::string> m_pointers;
    std::vector<PlaneToDraw> m_planes;
    LoadedScene m_out;
    float m_opacity = 1.0f;  ///< the opacity of the node visit() draws now (its material's)
};

bool isMeshExtension(const std::string& ext) { return ext == ".ply" || ext == ".stl" || ext == ".obj" || ext == ".off"; }

}  // namespace

bool isSceneFile(const std::filesystem::path& path, const plugin::PluginHost& host) {
    const std::string ext = plugin::lowerExtension(path);
    if (isMeshExtension(ext)) return false;
    if (ext == ".json") return true;
    return host.registry().sceneImporterFor(path) != nullptr;
}

Result<LoadedScene> drawableScene(const plugin::Scene& scene, const std::string& location,
                                  const std::vector<std::pair<std::uint64_t, std::string>>& nodePointer, const SceneOptions& options) {
    // The scene at the requested time, evaluated as every consumer evaluates it (SceneTime.h).
    auto atTime = plugin::sceneAtTime(scene, options.time);
    if (!atTime) {
        std::vector<Diagnostic> d = atTime.diagnostics();
        for (auto& x : d) x.location = x.location.empty() ? location : location + ": " + x.location;
        return Result<LoadedScene>::failure(std::move(d));
    }
    return Walker(*atTime, location, nodePointer, options).run();
}

Result<LoadedScene> loadSceneFile(const std::filesystem::path& path, plugin::PluginHost& host, const SceneOptions& options) {
    const std::string location = path.string();
    const std::string ext = plugin::lowerExtension(path);
    std::vector<std::string> importWarnings;
    plugin::Scene scene;
    std::vector<std::pair<std::uint64_t, std::string>> pointers;
    if (ext == ".json") {
        auto loaded = plugin::loadScene(path, &host.registry().nodeTypes());
        if (!loaded) return Result<LoadedScene>::failureFrom(loaded);
        for (const auto& d : loaded.diagnostics())
            if (d.severity == Severity::Warning) importWarnings.push_back(d.text());
        scene = std::move(*loaded);
        // The file's own node order gives each node's JSON pointer for messages.
        std::ifstream in(path, std::ios::binary);
        std::ostringstream textStream;
        textStream << in.rdbuf();
        const auto j = nlohmann::json::parse(textStream.str(), nullptr, false);
        if (j.is_object() && j.contains("nodes") && j["nodes"].is_array())
            for (std::size_t i = 0; i < j["nodes"].size(); ++i) {
                const auto& node = j["nodes"][i];
                if (node.is_object() && node.contains("id") && node["id"].is_number_unsigned())
                    pointers.emplace_back(node["id"].get<std::uint64_t>(), "/nodes/" + std::to_string(i));
            }
    } else {
        const plugin::SceneImporter* importer = host.registry().sceneImporterFor(path);
        if (!importer) {
            std::string folders;
            for (const auto& f : host.searchedFolders()) {
                if (!folders.empty()) folders += ':';
                folders += f.string();
            }
            return Result<LoadedScene>::failure("no loaded plugin imports " + (ext.empty() ? std::string("files without an extension") : ext + " scenes") +
                                                    " (plugin folders searched: " + (folders.empty() ? "none" : folders) + ")",
                                                location);
        }
        plugin::Context context({}, nullptr, &host.registry());
        auto tree = importer->read(path, context);
        if (!tree) {
            std::string text = tree.errorText();
            if (text.find(path.filename().string()) == std::string::npos) text = location + ": " + text;
            return Result<LoadedScene>::failure(text);
        }
        for (const auto& w : context.warnings()) importWarnings.push_back(w.text());
        for (const auto& d : tree.diagnostics())
            if (d.severity == Severity::Warning) importWarnings.push_back(d.text());
        scene.setNodeTypes(&host.registry().nodeTypes());
        plugin::NodeTree nodes = std::move(*tree);
        scene.assignIds(nodes);
        if (auto ok = scene.insertTree(std::move(nodes), scene.rootId()); !ok)
            return Result<LoadedScene>::failure("the importer '" + importer->id + "' made an invalid scene: " + ok.errorText(), location);
    }
    auto out = drawableScene(scene, location, pointers, options);
    if (out) out->warnings.insert(out->warnings.begin(), importWarnings.begin(), importWarnings.end());
    return out;
}

}  // namespace isolab::view
