#pragma once
/// @file SceneQuery.h
/// @brief The one reading of the scene tree. Every consumer of a Scene (the ray tracer, isolab-view,
/// the app's 3-D view and CSG editor, every panel) asks these functions what a node means, so a bad
/// transform, a dangling material or a malformed CSG node is decided once and reported the same way
/// everywhere: as a failure whose location names the node ("csg 'Cut' (node 7)") and whose message
/// names the property. Qt- and VTK-free.
///
/// The rules:
/// - "transform" (parent-from-local, 16 numbers row-major): absent is the identity; otherwise it must
///   hold exactly 16 finite numbers, its last row must be 0 0 0 1 (affine) and it must be invertible.
///   The world (scene-from-local) transform is the product from the root down.
/// - "visible" false hides the node and its subtree from what is drawn (walkScene); operands of a
///   csg or sweep node are used through it whatever their own flag says.
/// - "material" is absent, a reference to no node (none), or a reference to a "material" node; a
///   node without one takes its nearest ancestor's.
/// - A csg node's operation is union, merge, intersection or difference, folded left over its
///   operands: its children in order, less material, light, camera and animation nodes; it needs at
///   least one operand. Union and merge are the same solid (geom::CsgOperation::Union); drawn, a
///   union shows every operand's surface (POV-Ray's union: inner ones seen through transparent
///   operands), a merge only the outer boundary.
/// - csg and sweep nodes own their children (operands, section and path): walkScene does not list
///   them as drawables of their own.
/// - Properties are read typed or as a scene file without a type table keeps them (a 3-vector may
///   be a list of three numbers, a real a whole number); a property of another kind is an error.
///
/// - "animation" nodes animate one numeric property of their parent (SceneTime.h): checkScene checks
///   every track against its parent; a consumer that shows the scene at a time t reads
///   sceneAtTime(scene, t) through these same functions. An animation node is never a CSG operand.
///
/// - "curve" and "surface" nodes are splines (curveFromNode, surfaceFromNode): their kind, degree,
///   knots, points and weights are read into geom::NurbsCurve / NurbsSurface and checked once by
///   geom::checkNurbsCurve / checkNurbsSurface, the failure naming the node and the field.
///
/// Time: sceneAtTime (SceneTime.h) is the scene at t; the functions here read a static scene.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "isolab/geom/MeshCsg.h"
#include "isolab/geom/Nurbs.h"
#include "isolab/geom/Result.h"
#include "isolab/geom/Transform.h"
#include "isolab/geom/TriangleMesh.h"
#include "isolab/plugin/Scene.h"
#include "isolab/plugin/SceneRenderer.h"

namespace isolab::plugin {

/// How messages name a node: "primitive 'Ball' (node 7)", "csg (node 3)" when it has no name.
std::string describeNode(const Node& node);

// --- properties (absent: the fallback; another kind: a failure naming the node and key) ---

Result<double> realProperty(const Node& node, const std::string& key, double fallback);
Result<std::vector<double>> listProperty(const Node& node, const std::string& key, std::vector<double> fallback = {});
Result<Vec3> vec3Property(const Node& node, const std::string& key, Vec3 fallback);
Result<std::string> textProperty(const Node& node, const std::string& key, std::string fallback);
Result<bool> boolProperty(const Node& node, const std::string& key, bool fallback);
/// A whole number (a real without a fraction is taken, as untyped scene files keep it).
Result<std::int64_t> integerProperty(const Node& node, const std::string& key, std::int64_t fallback);

// --- transforms ---

/// Why @p value is not a valid "transform" (empty: it is one). Used by commands to refuse bad edits.
std::string transformProblem(const Value& value);
/// The node's parent-from-local transform.
Result<geom::Transform> localTransform(const Node& node);
/// The node's scene-from-local transform (the first bad transform from the root down fails).
Result<geom::Transform> worldTransform(const Scene& scene, NodeId id);
/// Row-major 16 numbers of a transform (what the "transform" property holds).
std::vector<double> transformValue(const geom::Transform& transform);

/// The node and all its ancestors are visible.
bool shownInScene(const Scene& scene, NodeId id);

// --- materials ---

/// A material node's properties, with the core type's defaults.
struct MaterialDesc {
    NodeId node = kNoNode;
    Vec3 diffuse{0.8, 0.8, 0.8};  ///< linear RGB
    Vec3 specular{0, 0, 0};
    double shininess = 32;
    double reflectivity = 0;     ///< in [0, 1]
    double transparency = 0;     ///< in [0, 1]
    double refractiveIndex = 1;  ///< > 0
    Vec3 emission{0, 0, 0};
};
/// The material node @p node's own "material" property refers to (nullptr: none).
Result<const Node*> ownMaterial(const Scene& scene, const Node& node);
/// Its own material, else its nearest ancestor's (nullptr: none up to the root).
Result<const Node*> effectiveMaterial(const Scene& scene, NodeId id);
/// Reads a material node (fails for another type or out-of-range values).
Result<MaterialDesc> materialFromNode(const Node& material);

// --- lights and cameras ---

struct LightDesc {
    NodeId node = kNoNode;
    std::string kind = "point";  ///< point, directional, spot, area
    Vec3 colour{1, 1, 1};        ///< linear RGB times intensity
    Vec3 position{0, 0, 0};      ///< world (point, spot, area)
    Vec3 direction{0, 0, -1};    ///< world, unit (directional, spot)
    double spotAngleDegrees = 30;
};
/// A light node placed by @p world (fails for a zero direction or an unknown kind).
Result<LightDesc> lightFromNode(const Node& light, const geom::Transform& world);
/// A camera node placed by @p world (fails for a degenerate view or a field of view outside (0, 180)).
Result<RenderView> cameraFromNode(const Node& camera, const geom::Transform& world);
/// The first visible camera node, depth first, outside csg and sweep operands (kNoNode: none).
NodeId firstVisibleCamera(const Scene& scene);

// --- CSG ---

/// Whether a node of this type owns its children as operands (csg, sweep).
bool ownsOperands(const std::string& type);
/// Whether a child of a csg node is an operand (not a material, light, camera or animation).
bool isCsgOperand(const Node& child);
struct CsgOperands {
    geom::CsgOperation operation = geom::CsgOperation::Union;
    std::vector<NodeId> operands;  ///< in order: the result is ((o0 op o1) op o2) ...
};
/// A csg node's operation and operands.
Result<CsgOperands> csgOperands(const Scene& scene, NodeId csg);
std::string csgOperationName(geom::CsgOperation operation);
std::optional<geom::CsgOperation> parseCsgOperation(const std::string& name);
/// A csg node whose operation is "union": POV-Ray's union keeps every operand's surface, inner
/// ones included (a transparent union shows them), where "merge" is the one boundary of the solid.
/// Both are the same solid, so its mesh payload (what exports write) is the boolean union; the
/// views draw its operands instead (shownInViews).
bool isCsgUnion(const Node& node);
/// Whether the views draw this node's mesh: it is shown in the scene (shownInScene), or it is an
/// operand of a csg union that is itself drawn or an operand of a drawn union (the CSG editor
/// hides operands, and that flag is ignored there, as the renderers ignore it). Never a csg union
/// itself (its operands stand for it) nor an operand of another csg (its owner's mesh
/// stands for it).
bool shownInViews(const Scene& scene, NodeId id);

// --- walking and checking ---

/// A visible node to draw, with its placement and the material it is drawn with.
struct SceneItem {
    const Node& node;
    geom::Transform world;
    const Node* material = nullptr;  ///< its effective material node (nullptr: none)
};
/// Visits every visible node, parents first, below (and with) @p from (kNoNode: the root), skipping
/// the children of csg and sweep nodes. Fails with the first bad transform or material on the way,
/// or the first failure of @p visit.
Status walkScene(const Scene& scene, const std::function<Status(const SceneItem&)>& visit, NodeId from = kNoNode);

/// Checks every node, visible or not, by the rules above: transforms, material references,
/// material, light and camera properties, csg operations and operands. The first problem fails,
/// naming the node. Every consumer calls this before it uses a scene.
Status checkScene(const Scene& scene);

// --- curves and surfaces (splines) ---

/// A curve node as one NURBS curve, in the node's own coordinates, and whether it is a loop.
/// Every kind becomes the one form:
/// - polyline: degree 1 through the points, parameter i at point i (knots 0, 0, 1, ..., n-1, n-1);
///   closed appends the first point. No weights or degree of its own.
/// - bezier: "degree" p; k·p + 1 points are k Bezier segments joined end to end (piecewise
///   Bezier knots); closed: k·p points, the first closes the loop. No knots or weights.
/// - bspline: "degree", "knots" (empty: uniform clamped on [0, 1]); no weights. Closed: periodic,
///   the first p points (and weights) are appended and the knots are uniform 0, 1, 2, ...
///   (explicit knots then number points + 2p + 1).
/// - nurbs: as bspline, with "weights" (empty: all 1).
struct CurveDesc {
    NodeId node = kNoNode;
    std::string kind;
    geom::NurbsCurve curve;
    bool closed = false;  ///< C(uMax) is C(uMin)
};
Result<CurveDesc> curveFromNode(const Node& curve);
/// The same with the control points in scene coordinates (NURBS are affinely invariant: the
/// curve of the moved points is the moved curve).
Result<CurveDesc> worldCurve(const Scene& scene, NodeId id);

/// A surface node as one NURBS surface in its own coordinates: "count_u" x "count_v" points;
/// bezier: degree_u/degree_v, counts k·p + 1 along each direction (a grid of patches), no knots or
/// weights; bspline: knots_u/knots_v (empty: uniform clamped), no weights; nurbs: with weights
/// (empty: all 1).
struct SurfaceDesc {
    NodeId node = kNoNode;
    std::string kind;
    geom::NurbsSurface surface;
};
Result<SurfaceDesc> surfaceFromNode(const Node& surface);
Result<SurfaceDesc> worldSurface(const Scene& scene, NodeId id);

/// The properties of a "curve" / "surface" node of kind nurbs holding @p curve / @p surface
/// exactly (the inverse of curveFromNode / surfaceFromNode; a curve's "closed" stays false: its
/// points and knots are given in full).
std::map<std::string, Value> curveProperties(const geom::NurbsCurve& curve);
std::map<std::string, Value> surfaceProperties(const geom::NurbsSurface& surface);

/// A node's mesh payload in world coordinates (fails when it has none or its transform is bad).
Result<geom::TriangleMesh> worldMesh(const Scene& scene, NodeId id);

}  // namespace isolab::plugin
