// splines.surface (verb surface): exact NURBS surfaces of revolution (sphere, torus, cylinder,
// cone; course notes 6.5), a Bezier, B-spline or NURBS patch from its control net (5.3, 6.2), and
// the surfaces made from profile curves: revolved, extruded, ruled (The NURBS Book 8.2-8.5). The
// surface is tessellated within --tolerance (SplineTessellate.h) and written as a mesh, or written
// exactly to STEP or IGES; --add-to-scene adds a "surface" node with the tessellation as its mesh.
#include <cmath>

#include "SplineAlgorithms.h"
#include "SplineSupport.h"
#include "isolab/geom/NurbsShapes.h"
#include "isolab/geom/SplineFit.h"
#include "isolab/plugin/SceneQuery.h"

namespace isolab::splines {

using namespace plugin;

namespace {

const std::string kId = "splines.surface";

std::vector<ParameterSpec> surfaceParameters() {
    const auto length = [](std::string name, double value, std::string help) {
        return param::real(std::move(name), value).withMinimum(0, true).withUnits("mm").withHelp(std::move(help));
    };
    return {
        param::choice("shape", {"sphere", "torus", "cylinder", "cone", "patch", "revolve", "extrude", "ruled"}, "sphere")
            .withHelp("exact quadrics and torus; patch: the net of --points; revolve, extrude, ruled: from --profile (and --second)"),
        length("radius", 10.0, "sphere, cylinder and cone (base) radius; torus major radius"),
        length("minor-radius", 5.0, "torus tube radius (< radius); radius of a circle profile"),
        length("height", 20.0, "cylinder and cone height along --axis"),
        param::vec3("centre", Vec3{0, 0, 0}).withUnits("mm").withHelp("centre (sphere, torus), base centre (cylinder, cone), axis point (revolve)"),
        param::vec3("axis", Vec3{0, 0, 1}).withHelp("axis of the torus, cylinder, cone and of a revolution"),
        param::real("angle", 360.0).withRange(0, 360, true).withUnits("deg").withHelp("revolution angle"),
        param::choice("kind", {"bezier", "bspline", "nurbs"}, "bspline").withHelp("what the patch's --points are"),
        param::doubleList("points").withListShape(3).withUnits("mm").makeOptional()
            .withHelp("patch control points x,y,z,..., point (i, j) at index i * count-v + j"),
        param::integer("count-u", 4).withRange(2, 100000).withHelp("patch control points along u"),
        param::integer("count-v", 4).withRange(2, 100000).withHelp("patch control points along v"),
        param::integer("degree-u", 3).withRange(1, 32).withHelp("patch degree along u"),
        param::integer("degree-v", 3).withRange(1, 32).withHelp("patch degree along v"),
        param::doubleList("knots-u").makeOptional().withHelp("patch knots along u (default: uniform clamped)"),
        param::doubleList("knots-v").makeOptional().withHelp("patch knots along v (default: uniform clamped)"),
        param::doubleList("weights").withMinimum(0, true).makeOptional().withHelp("nurbs patch weights, one per point"),
        param::choice("profile-kind", {"polyline", "bspline", "interpolate", "circle"}, "polyline")
            .withHelp("the profile (and second) curve: through --profile points, their B-spline, an interpolation, or a circle "
                      "of --minor-radius about --profile-centre"),
        param::doubleList("profile").withListShape(3).withUnits("mm").makeOptional().withHelp("profile points x,y,z,... (revolve, extrude, ruled)"),
        param::doubleList("second").withListShape(3).withUnits("mm").makeOptional().withHelp("the second curve's points (ruled)"),
        param::integer("profile-degree", 3).withRange(1, 32).withHelp("degree of a bspline or interpolated profile"),
        param::vec3("profile-centre", Vec3{20, 0, 0}).withUnits("mm").withHelp("centre of a circle profile"),
        param::vec3("direction", Vec3{0, 0, 20}).withUnits("mm").withHelp("extrusion vector"),
        param::real("tolerance", 0.01).withRange(1e-6, 100).withUnits("mm").withHelp("chordal bound of the tessellation"),
        param::path("output", PathRole::Output)
            .withExtensions({".ply", ".stl", ".obj", ".off", ".step", ".stp", ".igs", ".iges"})
            .withShortName('o')
            .makeOptional()
            .withHelp("the tessellation (PLY, STL, OBJ, OFF) or the exact surface (STEP, IGES), written atomically"),
        param::boolean("add-to-scene", false).withHelp("also add a surface node (kind nurbs, its tessellation as mesh) to the document"),
    };
}

AlgorithmInfo surfaceInfo() {
    return {.id = kId, .label = "Spline surface",
            .summary = "Makes an exact NURBS sphere, torus, cylinder or cone, a patch from its control net, or a revolved, extruded or ruled surface.",
            .category = "Splines", .verb = "surface", .positionals = {},
            .details = "Examples: isolab-cli surface --shape sphere --radius 10 --tolerance 0.01 -o s.ply\n"
                       "          isolab-cli surface --shape revolve --profile-kind circle --profile-centre 20,0,0 --minor-radius 5 -o t.step\n"
                       "JSON keys: shape, vertices, triangles, area_mm2, volume_mm3 (watertight only), watertight, manifold, boundary_edges,\n"
                       "error_bound_mm, grid, degree_u, degree_v, control_points_u, control_points_v, rational, bounds, output, scene_changed."};
}

geom::Vector3 vectorOf(const Vec3& v) { return {v[0], v[1], v[2]}; }
geom::Point3 pointOf(const Vec3& v) { return {v[0], v[1], v[2]}; }

template <class T>
Result<T> bad(const std::string& option, const std::string& what) {
    return Result<T>::failure({parameterError(option, what, kId)});
}

/// A curve node as the options describe it, read by the scene's one reading of curves.
Result<geom::NurbsCurve> curveOf(const std::string& option, const std::string& kind, const std::vector<double>& flat, int degree) {
    Node node;
    node.type = "curve";
    node.name = option;
    node.properties["kind"] = kind;
    node.properties["points"] = flat;
    node.properties["degree"] = static_cast<std::int64_t>(degree);
    auto desc = curveFromNode(node);
    if (!desc) return Result<geom::NurbsCurve>::failure(asParameterErrors(desc.diagnostics(), kId, {{"points", option}, {"degree", "profile-degree"}}));
    return desc->curve;
}

/// The --profile (or --second) curve.
Result<geom::NurbsCurve> profileCurve(const ParameterValues& values, const std::string& option, const geom::Vector3& circleNormal) {
    using R = Result<geom::NurbsCurve>;
    const std::string kind = values.getString("profile-kind");
    if (kind == "circle") {
        const geom::Vector3 n = normalized(circleNormal);
        if (!(length(circleNormal) > 1e-12)) return bad<geom::NurbsCurve>("profile-centre", "must lie off the axis for a circle profile");
        const geom::Vector3 x = normalized(anyPerpendicular(n));
        return geom::nurbsCircle(pointOf(values.getVec3("profile-centre")), values.getDouble("minor-radius"), x, cross(n, x));
    }
    if (!values.has(option) || values.getList(option).size() < 6)
        return bad<geom::NurbsCurve>(option, "needs at least two points x,y,z for --profile-kind " + kind);
    const std::vector<double>& flat = values.getList(option);
    const int degree = static_cast<int>(values.getInt("profile-degree"));
    if (kind == "polyline") return curveOf(option, "polyline", flat, 1);
    if (kind == "bspline") return curveOf(option, "bspline", flat, degree);
    const auto points = pointsFromList(flat);
    if (points.size() <= static_cast<std::size_t>(degree))
        return bad<geom::NurbsCurve>(option, "a degree-" + std::to_string(degree) + " interpolation needs at least " + std::to_string(degree + 1) + " points");
    auto fitted = geom::interpolateCurve(points, degree);
    if (!fitted) return R::failure(asParameterErrors(fitted.diagnostics(), kId, {{"points", option}}));
    return fitted;
}

Result<geom::NurbsSurface> patch(const ParameterValues& values) {
    if (!values.has("points")) return bad<geom::NurbsSurface>("points", "is required for --shape patch (count-u x count-v points x,y,z)");
    Node node;
    node.type = "surface";
    node.name = "patch";
    node.properties["kind"] = values.getString("kind");
    node.properties["points"] = values.getList("points");
    node.properties["count_u"] = values.getInt("count-u");
    node.properties["count_v"] = values.getInt("count-v");
    node.properties["degree_u"] = values.getInt("degree-u");
    node.properties["degree_v"] = values.getInt("degree-v");
    for (const char* option : {"knots-u", "knots-v", "weights"})
        if (values.has(option)) {
            std::string key = option;
            if (key != "weights") key[5] = '_';
            node.properties[key] = values.getList(option);
        }
    auto desc = surfaceFromNode(node);
    if (!desc)
        return Result<geom::NurbsSurface>::failure(asParameterErrors(desc.diagnostics(), kId,
                                                                     {{"points", "points"}, {"weights", "weights"}, {"knots_u", "knots-u"},
                                                                      {"knots_v", "knots-v"}, {"count_u", "count-u"}, {"count_v", "count-v"},
                                                                      {"degree_u", "degree-u"}, {"degree_v", "degree-v"}, {"kind", "kind"}}));
    return desc->surface;
}

Result<geom::NurbsSurface> makeSurface(const ParameterValues& values) {
    using R = Result<geom::NurbsSurface>;
    const std::string shape = values.getString("shape");
    const geom::Point3 centre = pointOf(values.getVec3("centre"));
    const geom::Vector3 axis = vectorOf(values.getVec3("axis"));
    const double r = values.getDouble("radius"), minor = values.getDouble("minor-radius"), h = values.getDouble("height");
    if ((shape == "torus" || shape == "cylinder" || shape == "cone" || shape == "revolve") && !(length(axis) > 1e-12))
        return bad<geom::NurbsSurface>("axis", "must not be zero");
    if (shape == "sphere") return geom::nurbsSphere(centre, r);
    if (shape == "torus") {
        if (!(minor < r)) return bad<geom::NurbsSurface>("minor-radius", "must be smaller than the radius (a ring torus)");
        return geom::nurbsTorus(centre, normalized(axis), r, minor);
    }
    if (shape == "cylinder") return geom::nurbsCylinder(centre, normalized(axis), r, h);
    if (shape == "cone") return geom::nurbsCone(centre, normalized(axis), r, h);
    if (shape == "patch") return patch(values);
    if (shape == "revolve") {
        const geom::Vector3 offset = pointOf(values.getVec3("profile-centre")) - centre;
        auto profile = profileCurve(values, "profile", cross(normalized(axis), offset));
        if (!profile) return R::failureFrom(profile);
        return geom::revolvedSurface(*profile, centre, normalized(axis), values.getDouble("angle") * geom::kPi / 180);
    }
    const geom::Vector3 direction = vectorOf(values.getVec3("direction"));
    if (shape == "extrude") {
        if (!(length(direction) > 1e-12)) return bad<geom::NurbsSurface>("direction", "must not be zero");
        auto profile = profileCurve(values, "profile", direction);
        if (!profile) return R::failureFrom(profile);
        return geom::extrudedSurface(*profile, direction);
    }
    if (values.getString("profile-kind") == "circle") return bad<geom::NurbsSurface>("profile-kind", "circle applies to revolve and extrude, not to a ruled surface");
    auto first = profileCurve(values, "profile", direction);
    if (!first) return R::failureFrom(first);
    auto second = profileCurve(values, "second", direction);
    if (!second) return R::failureFrom(second);
    return geom::ruledSurface(*first, *second);
}

Result<RunOutput> runSurface(const ParameterValues& values, Context& context) {
    const std::filesystem::path output = values.has("output") ? values.getString("output") : std::string();
    if (output.empty() && !values.getBool("add-to-scene"))
        return Result<RunOutput>::failure({parameterError("output", "is missing and so is --add-to-scene: nothing to do (give -o OUT.ply, -o OUT.step or --add-to-scene)", kId)});
    auto surface = makeSurface(values);
    if (!surface) return Result<RunOutput>::failureFrom(surface);
    if (!context.progress(0.2, "tessellating")) return Result<RunOutput>::failure({cancelledDiagnostic(kId)});
    RunOutput out;
    const OutputKind kind = outputKind(output);
    auto tessellation = tessellateAndReport(*surface, values.getDouble("tolerance"), kind == OutputKind::Mesh ? output : std::filesystem::path(),
                                            context, out);
    if (!tessellation) return Result<RunOutput>::failureFrom(tessellation);
    const std::string shape = values.getString("shape");
    out.report["shape"] = shape;
    if (kind == OutputKind::Step || kind == OutputKind::Iges) {
        if (auto ok = writeExchange({SplineShape{shape, *surface}}, output); !ok) return Result<RunOutput>::failureFrom(ok);
        out.files.push_back(output);
        out.report["output"] = output.string();
    }
    if (values.getBool("add-to-scene")) {
        auto properties = surfaceNodeProperties(*surface);
        recordRun(properties, kId, values);
        auto mesh = std::make_shared<const geom::TriangleMesh>(std::move(tessellation->mesh));
        out.command = std::make_unique<AddNodeCommand>(singleNode("surface", shape, std::move(properties), std::move(mesh)));
    }
    context.progress(1.0, "done");
    return out;
}

}  // namespace

std::unique_ptr<Algorithm> makeSurfaceAlgorithm() { return makeAlgorithm(surfaceInfo(), surfaceParameters(), runSurface); }

}  // namespace isolab::splines
