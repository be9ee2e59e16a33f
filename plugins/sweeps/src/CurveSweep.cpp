// sweeps.curves (verb sweep-curves): a section swept along a curve node of the document (course
// notes 8.1.1, "the sweeps plugin uses NURBS paths and sections"). The path is read in scene
// coordinates (worldCurve), the section, when given, in its own z = 0 plane (curveFromNode); the
// result is libgeom's polygonal sweep (Sweep.h, through NurbsCurveAdaptor) or, with --exact, the
// skinned NURBS swept surface (NurbsShapes.h sweptSurface) added as a surface node.
#include <algorithm>
#include <cmath>

#include "SweepAlgorithms.h"
#include "SweepSupport.h"
#include "isolab/geom/NurbsCurveAdaptor.h"
#include "isolab/geom/NurbsShapes.h"
#include "isolab/geom/Sweep.h"
#include "isolab/plugin/Command.h"
#include "isolab/plugin/SceneDisplay.h"
#include "isolab/plugin/SceneQuery.h"
#include "isolab/spec/MeshOutput.h"

namespace isolab::sweeps {

using namespace plugin;

namespace {

const std::string kId = "sweeps.curves";
const std::string kRotationMinimising = "rotation-minimising";
/// A section control point off its z = 0 plane by more than this fraction of the control net's size
/// is refused (the section must be planar to become (u, v) points).
constexpr double kPlanarTolerance = 1e-9;

std::vector<ParameterSpec> curveSweepParameters() {
    return {
        param::nodeRef("path", "curve").withHelp("the curve node to sweep along, in scene coordinates (--scene DOC.json on the command line)"),
        param::nodeRef("section", "curve")
            .makeOptional()
            .withHelp("a curve node lying in its own z = 0 plane, its (x, y) the section's (u, v): closed, a tube; open, an open "
                      "surface (default: a circle of --radius)"),
        param::real("radius", 2.0).withMinimum(0, true).withUnits("mm").withHelp("the circle section's radius when no --section is given"),
        param::integer("section-samples", 48)
            .withRange(3, 100000)
            .withHelp("points along a smooth section, uniform in its parameter (a polyline or degree-1 section uses its vertices)"),
        param::integer("path-samples", 0)
            .withRange(0, 100000)
            .withHelp("minimum number of path samples (0: the curve's own, its corners and a chordal tessellation)"),
        param::real("twist", 0.0).withRange(-36000, 36000).withUnits("deg").withHelp("rotation of the section at the path's end, linear in arc length"),
        param::real("end-scale", 1.0).withRange(0, 1000, true).withHelp("section scale at the path's end, linear in arc length"),
        param::choice("frames", {kRotationMinimising, "fixed"}, kRotationMinimising)
            .withHelp("how the section turns along the path: rotation-minimising, or fixed (translated without turning)"),
        param::boolean("caps", true).withHelp("close the ends of a closed section swept along an open path"),
        param::boolean("exact", false)
            .withHelp("make an exact NURBS surface node (skinned rotation-minimising sweep, no twist, scale or caps) instead of a mesh"),
        param::integer("sections", 0)
            .withRange(0, 100000)
            .withHelp("--exact: copies of the section placed along the path (0: 4 per path span, at least 16; else at least 2)"),
        outputParameter().withHelp("where to write the mesh, or with --exact the surface's tessellation (PLY, STL, OBJ or OFF; atomically)"),
        addToSceneParameter().withHelp("also add the result to the document: a mesh node, or with --exact a surface node"),
    };
}

AlgorithmInfo curveSweepInfo() {
    AlgorithmInfo i = sweepInfo(kId, "Sweep along a curve", "sweep-curves",
                                "Sweeps a circle or a section curve node along a path curve node (polyline, Bezier, B-spline or NURBS).");
    i.details = "Examples: isolab-cli sweep-curves --scene doc.json --path 3 --radius 2 -o tube.ply\n"
                "          isolab-cli sweep-curves --scene doc.json --path 3 --section 4 --exact --add-to-scene\n"
                "JSON keys: kind (mesh or surface), output, vertices, triangles, volume_mm3, area_mm2, watertight, boundary_edges,\n"
                "scene_changed; with --exact also estimated_error_mm, control_points_u, control_points_v (the mesh keys then\n"
                "describe the surface's tessellation).";
    return i;
}

Result<RunOutput> refuse(const std::string& parameter, const std::string& what) {
    return Result<RunOutput>::failure({parameterError(parameter, what, kId)});
}

/// The curve node named by the node parameter @p name: in scene coordinates (@p world) or its own.
/// Failures name the parameter and the node.
Result<CurveDesc> curveParameter(const ParameterValues& values, const Context& context, const std::string& name, bool world) {
    using R = Result<CurveDesc>;
    const Scene* scene = context.scene();
    if (!scene) return R::failure({parameterError(name, "needs a document (--scene DOC.json)", kId)});
    const NodeId id = values.getNodeRef(name).id;
    const Node* node = scene->find(id);
    if (!node) return R::failure({parameterError(name, "is " + std::to_string(id) + ": the document has no such node", kId)});
    if (node->type != "curve") return R::failure({parameterError(name, "is " + describeNode(*node) + ", not a curve", kId)});
    auto desc = world ? worldCurve(*scene, id) : curveFromNode(*node);
    if (desc) return desc;
    std::vector<Diagnostic> located;
    for (Diagnostic d : desc.diagnostics()) {
        d.message = name + ": " + (d.location.empty() ? "" : d.location + ": ") + d.message;
        d.location = kId;
        located.push_back(std::move(d));
    }
    return R::failure(std::move(located));
}

/// The section node's curve, checked to lie in its z = 0 plane (its control points do exactly
/// when the curve does: the basis functions are independent).
Result<geom::NurbsCurve> planarSection(const ParameterValues& values, const Context& context) {
    using R = Result<geom::NurbsCurve>;
    auto desc = curveParameter(values, context, "section", false);
    if (!desc) return R::failureFrom(desc);
    geom::NurbsCurve curve = std::move(desc->curve);
    geom::Point3 lo = curve.points.front(), hi = lo;
    for (const auto& p : curve.points) {
        lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
        hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
    const double size = geom::distance(lo, hi);
    for (std::size_t i = 0; i < curve.points.size(); ++i) {
        if (std::abs(curve.points[i].z) > kPlanarTolerance * size) {
            const Node& node = context.scene()->node(desc->node);
            return R::failure("section: " + describeNode(node) + ": points: control point " + std::to_string(i) + " has z = " +
                                  std::to_string(curve.points[i].z) + ", off the section's z = 0 plane (|z| <= 1e-9 x its size " +
                                  std::to_string(size) + " mm)",
                              kId);
        }
        curve.points[i].z = 0;
    }
    return curve;
}

/// The section's (u, v) points: a degree-1 curve's own vertices, else section-samples points
/// uniform in its parameter; closed when the curve is a loop (its last point then left out).
Result<geom::CrossSection> sampledSection(const geom::NurbsCurve& curve, int samples) {
    auto adaptor = geom::NurbsCurveAdaptor::create(curve);
    if (!adaptor) return Result<geom::CrossSection>::failureFrom(adaptor);
    geom::CrossSection section;
    section.closed = adaptor->closed();
    if (curve.degree == 1) {
        for (const auto& p : curve.points) section.points.push_back({p.x, p.y});
        if (section.closed && section.points.size() > 1) section.points.pop_back();
        return section;
    }
    const double u0 = adaptor->tMin(), u1 = adaptor->tMax();
    const int steps = section.closed ? samples : samples - 1;
    for (int i = 0; i < samples; ++i) {
        const geom::Point3 p = adaptor->evaluate(u0 + (u1 - u0) * double(i) / double(steps));
        section.points.push_back({p.x, p.y});
    }
    return section;
}

std::string sweepName(const Context& context, NodeId path) {
    const Node& node = context.scene()->node(path);
    return "sweep along " + (node.name.empty() ? "curve " + std::to_string(path) : node.name);
}

Result<RunOutput> runMeshSweep(const ParameterValues& values, Context& context, const CurveDesc& path) {
    geom::CrossSection section;
    if (values.has("section")) {
        auto curve = planarSection(values, context);
        if (!curve) return Result<RunOutput>::failureFrom(curve);
        auto sampled = sampledSection(*curve, static_cast<int>(values.getInt("section-samples")));
        if (!sampled) return Result<RunOutput>::failureFrom(sampled);
        section = std::move(*sampled);
    } else {
        section = geom::circleSection(values.getDouble("radius"), static_cast<int>(values.getInt("section-samples")));
    }
    auto pathCurve = geom::NurbsCurveAdaptor::create(path.curve);
    if (!pathCurve) return Result<RunOutput>::failureFrom(pathCurve);
    geom::SweepOptions options;
    options.pathSamples = static_cast<int>(values.getInt("path-samples"));
    options.twistRadians = values.getDouble("twist") * kDegrees;
    options.endScale = values.getDouble("end-scale");
    options.frames = values.getString("frames") == kRotationMinimising ? geom::SweepFrames::RotationMinimising : geom::SweepFrames::Fixed;
    options.capped = values.getBool("caps");
    if (!context.progress(0.1, "sweeping")) return Result<RunOutput>::failure({cancelledDiagnostic(kId)});
    auto result = finishMesh(kId, geom::sweep(section, *pathCurve, options), values, context, sweepName(context, path.node));
    if (result) result->report["kind"] = std::string("mesh");
    return result;
}

Result<RunOutput> runExactSweep(const ParameterValues& values, Context& context, const CurveDesc& path) {
    // The skinned surface follows rotation-minimising frames with the section unchanged.
    if (values.getDouble("twist") != 0) return refuse("twist", "is not available with --exact (the exact sweep has no twist)");
    if (values.getDouble("end-scale") != 1) return refuse("end-scale", "is not available with --exact (the exact sweep has no scale)");
    if (values.getString("frames") != kRotationMinimising)
        return refuse("frames", "must be rotation-minimising with --exact (the exact sweep's frames)");
    auto section = values.has("section") ? planarSection(values, context) : geom::nurbsCircle({0, 0, 0}, values.getDouble("radius"));
    if (!section) return Result<RunOutput>::failureFrom(section);
    if (!context.progress(0.1, "sweeping")) return Result<RunOutput>::failure({cancelledDiagnostic(kId)});
    geom::SweepSurfaceOptions options;
    options.sections = static_cast<int>(values.getInt("sections"));
    auto swept = geom::sweptSurface(*section, path.curve, options);
    if (!swept) return Result<RunOutput>::failure(swept.errorText(), kId);
    auto properties = surfaceProperties(swept->surface);
    // The tessellation the views draw for the node (SceneDisplay.h): written with -o, measured for the report.
    Node shown;
    shown.type = "surface";
    shown.properties = properties;
    auto mesh = displayMesh(shown);
    if (!mesh) return Result<RunOutput>::failureFrom(mesh);
    if (!context.progress(0.8, "writing")) return Result<RunOutput>::failure({cancelledDiagnostic(kId)});
    RunOutput out;
    const std::filesystem::path output = values.has("output") ? values.getString("output") : std::string();
    if (auto ok = spec::writeAndReport(*mesh, output, context, out); !ok) return Result<RunOutput>::failureFrom(ok);
    out.report["kind"] = std::string("surface");
    out.report["estimated_error_mm"] = swept->estimatedErrorMm;
    out.report["control_points_u"] = std::int64_t{swept->surface.countU};
    out.report["control_points_v"] = std::int64_t{swept->surface.countV};
    if (values.getBool("add-to-scene"))
        out.command = std::make_unique<AddNodeCommand>(singleNode("surface", sweepName(context, path.node), std::move(properties)));
    context.progress(1.0, "done");
    return out;
}

Result<RunOutput> runCurveSweep(const ParameterValues& values, Context& context) {
    if (auto ok = checkSomethingToDo(values, kId); !ok) return Result<RunOutput>::failureFrom(ok);
    auto path = curveParameter(values, context, "path", true);
    if (!path) return Result<RunOutput>::failureFrom(path);
    return values.getBool("exact") ? runExactSweep(values, context, *path) : runMeshSweep(values, context, *path);
}

}  // namespace

std::unique_ptr<Algorithm> makeCurveSweepAlgorithm() { return makeAlgorithm(curveSweepInfo(), curveSweepParameters(), runCurveSweep); }

}  // namespace isolab::sweeps
