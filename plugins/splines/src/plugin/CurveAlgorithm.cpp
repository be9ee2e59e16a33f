// splines.curve (verb curve): a curve from control points (polyline, Bezier, B-spline, NURBS), an
// exact NURBS conic (circle, arc, ellipse; course notes 6.3) or a fit through points (interpolation
// or least squares; The NURBS Book 9.2.1, 9.4.1). It is written to STEP or IGES, added to the scene
// as a "curve" node holding the exact NURBS, or both.
#include <cmath>

#include "SplineAlgorithms.h"
#include "SplineSupport.h"
#include "isolab/geom/NurbsShapes.h"
#include "isolab/geom/SplineFit.h"
#include "isolab/plugin/SceneQuery.h"

namespace isolab::splines {

using namespace plugin;

namespace {

const std::string kId = "splines.curve";

std::vector<ParameterSpec> curveParameters() {
    return {
        param::choice("shape", {"points", "circle", "arc", "ellipse"}, "points")
            .withHelp("points: the curve of --points (--kind, --degree, --knots, --weights) or a fit through them (--fit); "
                      "circle, arc, ellipse: exact rational conics"),
        param::choice("kind", {"polyline", "bezier", "bspline", "nurbs"}, "bspline").withHelp("what --points are (shape points, no fit)"),
        param::doubleList("points").withListShape(3).withUnits("mm").makeOptional()
            .withHelp("control points (or the points to fit) x,y,z,x,y,z,..."),
        param::integer("degree", 3).withRange(1, 32).withHelp("degree of a bezier, bspline or nurbs curve, or of the fit"),
        param::doubleList("knots").makeOptional().withHelp("knot vector, points + degree + 1 values (default: uniform clamped)"),
        param::doubleList("weights").withMinimum(0, true).makeOptional().withHelp("nurbs weights, one per point (default: all 1)"),
        param::boolean("closed", false).withHelp("a loop: a closed bspline or nurbs is periodic (its first degree points wrap)"),
        param::choice("fit", {"none", "interpolate", "approximate"}, "none")
            .withHelp("interpolate: through every point; approximate: least squares with --control-points"),
        param::choice("parameterisation", {"chord", "centripetal", "uniform"}, "chord").withHelp("parameters of the fitted points"),
        param::integer("control-points", 0).withRange(0, 100000).withHelp("control points of an approximation (0: half the points)"),
        param::real("radius", 10.0).withMinimum(0, true).withUnits("mm").withHelp("circle and arc radius; ellipse semi-axis along x"),
        param::real("minor-radius", 5.0).withMinimum(0, true).withUnits("mm").withHelp("ellipse semi-axis along y"),
        param::real("start-angle", 0.0).withRange(-360, 360).withUnits("deg").withHelp("arc start"),
        param::real("end-angle", 90.0).withRange(-360, 360).withUnits("deg").withHelp("arc end (at most 360 after the start)"),
        param::vec3("centre", Vec3{0, 0, 0}).withUnits("mm").withHelp("centre of the circle, arc or ellipse"),
        param::vec3("normal", Vec3{0, 0, 1}).withHelp("normal of the conic's plane (its x axis is the projection of x, or y)"),
        param::path("output", PathRole::Output)
            .withExtensions({".step", ".stp", ".igs", ".iges", ".ply", ".stl", ".obj", ".off"})
            .withShortName('o')
            .makeOptional()
            .withHelp("where to write the curve: STEP or IGES (written atomically)"),
        param::boolean("add-to-scene", false).withHelp("also add a curve node (kind nurbs, the exact definition) to the document"),
    };
}

AlgorithmInfo curveInfo() {
    return {.id = kId, .label = "Spline curve",
            .summary = "Makes a polyline, Bezier, B-spline or NURBS curve, an exact circle, arc or ellipse, or a fit through points.",
            .category = "Splines", .verb = "curve", .positionals = {},
            .details = "Examples: isolab-cli curve --shape circle --radius 10 -o c.step\n"
                       "          isolab-cli curve --points 0,0,0,10,5,0,20,0,0,30,5,0 --fit interpolate --add-to-scene --scene s.json\n"
                       "JSON keys: shape, kind, degree, control_points, knots, domain, length_mm, bounds, closed, rational, output,\n"
                       "scene_changed."};
}

/// The plane of a conic: x, y orthonormal, normal to @p n.
Result<std::pair<geom::Vector3, geom::Vector3>> conicFrame(const Vec3& n) {
    const geom::Vector3 normal{n[0], n[1], n[2]};
    if (!(length(normal) > 1e-12))
        return Result<std::pair<geom::Vector3, geom::Vector3>>::failure({parameterError("normal", "must not be zero", kId)});
    const geom::Vector3 z = normalized(normal);
    const geom::Vector3 a = std::abs(z.x) < 0.9 ? geom::Vector3{1, 0, 0} : geom::Vector3{0, 1, 0};
    const geom::Vector3 x = normalized(a - z * dot(a, z));
    return std::pair{x, cross(z, x)};
}

Result<geom::NurbsCurve> conic(const ParameterValues& values) {
    using R = Result<geom::NurbsCurve>;
    auto frame = conicFrame(values.getVec3("normal"));
    if (!frame) return R::failureFrom(frame);
    const auto [x, y] = *frame;
    const Vec3 c = values.getVec3("centre");
    const geom::Point3 centre{c[0], c[1], c[2]};
    const double r = values.getDouble("radius");
    const std::string shape = values.getString("shape");
    if (shape == "arc") {
        const double a0 = values.getDouble("start-angle"), a1 = values.getDouble("end-angle");
        if (!(a1 > a0) || a1 - a0 > 360)
            return R::failure({parameterError("end-angle", "must lie above the start angle, by at most 360 degrees", kId)});
        return geom::nurbsArc(centre, r, a0 * geom::kPi / 180, a1 * geom::kPi / 180, x, y);
    }
    auto circle = geom::nurbsCircle(centre, r, x, y);
    if (!circle || shape == "circle") return circle;
    // The ellipse is the circle's image under the affine map stretching y by b / a: NURBS are
    // affinely invariant, so moving the control points (weights kept) is exact.
    const double stretch = values.getDouble("minor-radius") / r;
    for (auto& p : circle->points) p = p + y * ((stretch - 1) * dot(p - centre, y));
    return circle;
}

geom::Parameterisation parameterisationOf(const std::string& name) {
    if (name == "centripetal") return geom::Parameterisation::Centripetal;
    if (name == "uniform") return geom::Parameterisation::Uniform;
    return geom::Parameterisation::ChordLength;
}

/// The fields of libgeom's and the scene query's messages, as this table's options.
const std::map<std::string, std::string> kFields{{"points", "points"}, {"knots", "knots"}, {"weights", "weights"},
                                                 {"degree", "degree"}, {"kind", "kind"},     {"closed", "closed"}};

Result<geom::NurbsCurve> fromPoints(const ParameterValues& values) {
    using R = Result<geom::NurbsCurve>;
    if (!values.has("points") || values.getList("points").empty())
        return R::failure({parameterError("points", "is required for --shape points (x,y,z per point)", kId)});
    const std::vector<double>& flat = values.getList("points");
    const std::string fit = values.getString("fit");
    const int degree = static_cast<int>(values.getInt("degree"));
    if (fit != "none") {
        for (const char* unused : {"knots", "weights"})
            if (values.has(unused)) return R::failure({parameterError(unused, "does not apply to a fit (--fit " + fit + ")", kId)});
        if (values.getBool("closed")) return R::failure({parameterError("closed", "does not apply to a fit (--fit " + fit + ")", kId)});
        const auto points = pointsFromList(flat);
        if (points.size() < static_cast<std::size_t>(degree) + 1)
            return R::failure({parameterError("points", "a degree-" + std::to_string(degree) + " fit needs at least " +
                                                            std::to_string(degree + 1) + " points (it has " + std::to_string(points.size()) + ")",
                                              kId)});
        const auto parameterisation = parameterisationOf(values.getString("parameterisation"));
        R fitted = R::failure("no fit");
        if (fit == "interpolate") {
            fitted = geom::interpolateCurve(points, degree, parameterisation);
        } else {
            int n = static_cast<int>(values.getInt("control-points"));
            if (n == 0) n = std::max(degree + 1, static_cast<int>(points.size()) / 2);
            if (n < degree + 1 || n > static_cast<int>(points.size()))
                return R::failure({parameterError("control-points", "must lie in [degree + 1, points] = [" + std::to_string(degree + 1) + ", " +
                                                                        std::to_string(points.size()) + "]", kId)});
            fitted = geom::approximateCurve(points, degree, n, parameterisation);
        }
        if (!fitted) return R::failure(asParameterErrors(fitted.diagnostics(), kId, kFields));
        return fitted;
    }
    // The scene's reading of a curve node (SceneSplines.cpp) is the one definition of kinds,
    // default knots and loops: build the node the options describe and read it.
    Node node;
    node.type = "curve";
    node.name = "curve";
    node.properties["kind"] = values.getString("kind");
    node.properties["points"] = flat;
    node.properties["degree"] = values.getInt("degree");
    node.properties["closed"] = values.getBool("closed");
    if (values.has("knots")) node.properties["knots"] = values.getList("knots");
    if (values.has("weights")) node.properties["weights"] = values.getList("weights");
    auto desc = curveFromNode(node);
    if (!desc) return R::failure(asParameterErrors(desc.diagnostics(), kId, kFields));
    return desc->curve;
}

Result<RunOutput> runCurve(const ParameterValues& values, Context& context) {
    const std::filesystem::path output = values.has("output") ? values.getString("output") : std::string();
    if (output.empty() && !values.getBool("add-to-scene"))
        return Result<RunOutput>::failure({parameterError("output", "is missing and so is --add-to-scene: nothing to do (give -o OUT.step or --add-to-scene)", kId)});
    if (outputKind(output) == OutputKind::Mesh)
        return Result<RunOutput>::failure({parameterError("output", "is a mesh file: a curve has no triangles, and PLY, STL, OBJ and OFF are "
                                                                    "written as triangle meshes only; write .step, .stp, .igs or .iges", kId)});
    const std::string shape = values.getString("shape");
    auto curve = shape == "points" ? fromPoints(values) : conic(values);
    if (!curve) return Result<RunOutput>::failure(asParameterErrors(curve.diagnostics(), kId, kFields));
    if (!context.progress(0.5, "measuring")) return Result<RunOutput>::failure({cancelledDiagnostic(kId)});

    RunOutput out;
    if (auto ok = reportCurve(*curve, out); !ok) return Result<RunOutput>::failureFrom(ok);
    out.report["shape"] = shape;
    out.report["kind"] = shape == "points" && values.getString("fit") == "none" ? values.getString("kind") : std::string("nurbs");
    const std::string name = shape == "points" ? values.getString("fit") == "none" ? values.getString("kind") : "fitted curve" : shape;
    if (!output.empty()) {
        if (auto ok = writeExchange({SplineShape{name, *curve}}, output); !ok) return Result<RunOutput>::failureFrom(ok);
        out.files.push_back(output);
        out.report["output"] = output.string();
    }
    if (values.getBool("add-to-scene")) {
        auto properties = curveNodeProperties(*curve);
        recordRun(properties, kId, values);
        out.command = std::make_unique<AddNodeCommand>(singleNode("curve", name, std::move(properties)));
    }
    context.progress(1.0, "done");
    return out;
}

}  // namespace

std::unique_ptr<Algorithm> makeCurveAlgorithm() { return makeAlgorithm(curveInfo(), curveParameters(), runCurve); }

}  // namespace isolab::splines
