// The editing operations of the splines plugin (The NURBS Book, chapter 5; course notes 6.4):
// knot insertion (A5.1), degree elevation (A5.9) and knot refinement (A5.4) of a curve or surface,
// on a document node (one undo step replacing its definition) or on a shape of a STEP/IGES file
// (written to -o). They change the representation, not the shape: the report's max_deviation_mm
// is the largest distance between the old and the new spline at a grid of parameters.
#include <algorithm>
#include <cmath>
#include <functional>

#include "SplineAlgorithms.h"
#include "SplineSource.h"
#include "SplineSupport.h"
#include "isolab/geom/NurbsCurveOps.h"
#include "isolab/geom/NurbsEval.h"
#include "isolab/geom/NurbsSurfaceOps.h"

namespace isolab::splines {

using namespace plugin;

namespace {

/// One operation on a curve and on a surface (along @p direction).
struct Edit {
    std::function<Result<geom::NurbsCurve>(const geom::NurbsCurve&, const ParameterValues&)> curve;
    std::function<Result<geom::NurbsSurface>(const geom::NurbsSurface&, geom::SurfaceDirection, const ParameterValues&)> surface;
};

/// The largest distance between the two curves (surfaces) at 201 (41 x 41) parameters spread
/// over the domain, which the edits keep.
double deviation(const geom::NurbsCurve& a, const geom::NurbsCurve& b) {
    auto ea = geom::CurveEvaluator::create(a), eb = geom::CurveEvaluator::create(b);
    if (!ea || !eb) return INFINITY;
    double worst = 0;
    for (int k = 0; k <= 200; ++k) {
        const double u = ea->uMin() + (ea->uMax() - ea->uMin()) * k / 200;
        worst = std::max(worst, length(ea->point(u) - eb->point(u)));
    }
    return worst;
}

double deviation(const geom::NurbsSurface& a, const geom::NurbsSurface& b) {
    auto ea = geom::SurfaceEvaluator::create(a), eb = geom::SurfaceEvaluator::create(b);
    if (!ea || !eb) return INFINITY;
    double worst = 0;
    for (int i = 0; i <= 40; ++i)
        for (int j = 0; j <= 40; ++j) {
            const double u = ea->uMin() + (ea->uMax() - ea->uMin()) * i / 40, v = ea->vMin() + (ea->vMax() - ea->vMin()) * j / 40;
            worst = std::max(worst, length(ea->point(u, v) - eb->point(u, v)));
        }
    return worst;
}

/// The command replacing a node's spline definition: one undo step.
std::unique_ptr<Command> replaceDefinition(NodeId node, const std::string& name, const std::string& what,
                                           std::map<std::string, Value> properties) {
    auto macro = std::make_unique<MacroCommand>(what + " of '" + name + "'");
    for (auto& [key, value] : properties) macro->add(std::make_unique<SetPropertyCommand>(node, key, std::move(value)));
    return macro;
}

Result<RunOutput> runEdit(const std::string& id, const std::string& what, const Edit& edit, const ParameterValues& values, Context& context) {
    const bool toFile = values.has("output");
    if (values.has("input") && !toFile)
        return Result<RunOutput>::failure({parameterError("output", "is required with --input: the STEP or IGES file to write the edited shapes to", id)});
    auto source = splineSource(values, context, id, false);
    if (!source) return Result<RunOutput>::failureFrom(source);
    SplineShape edited = source->shape();
    RunOutput out;
    const std::map<std::string, std::string> fields{{"u", "u"}, {"t", "u"}, {"times", "times"}};
    if (edited.isCurve()) {
        auto curve = edit.curve(edited.curve(), values);
        if (!curve) return Result<RunOutput>::failure(asParameterErrors(curve.diagnostics(), id, fields));
        out.report["max_deviation_mm"] = deviation(edited.curve(), *curve);
        edited.geometry = *curve;
        if (auto ok = reportCurve(*curve, out); !ok) return Result<RunOutput>::failureFrom(ok);
    } else {
        const auto direction = values.getString("direction") == "v" ? geom::SurfaceDirection::V : geom::SurfaceDirection::U;
        auto surface = edit.surface(edited.surface(), direction, values);
        if (!surface) return Result<RunOutput>::failure(asParameterErrors(surface.diagnostics(), id, fields));
        out.report["max_deviation_mm"] = deviation(edited.surface(), *surface);
        edited.geometry = *surface;
        out.report["degree_u"] = static_cast<std::int64_t>(surface->degreeU);
        out.report["degree_v"] = static_cast<std::int64_t>(surface->degreeV);
        out.report["control_points_u"] = static_cast<std::int64_t>(surface->countU);
        out.report["control_points_v"] = static_cast<std::int64_t>(surface->countV);
        out.report["knots_u"] = static_cast<std::int64_t>(surface->knotsU.size());
        out.report["knots_v"] = static_cast<std::int64_t>(surface->knotsV.size());
    }
    out.report["kind"] = std::string(edited.isCurve() ? "curve" : "surface");
    out.report["name"] = edited.name;
    if (!context.progress(0.7, "writing")) return Result<RunOutput>::failure({cancelledDiagnostic(id)});
    if (toFile) {
        std::vector<SplineShape> shapes = source->shapes;
        shapes[source->index] = edited;
        const std::filesystem::path output = values.getString("output");
        if (auto ok = writeExchange(shapes, output); !ok) return Result<RunOutput>::failureFrom(ok);
        out.files.push_back(output);
        out.report["output"] = output.string();
    }
    if (source->node != kNoNode)
        out.command = replaceDefinition(source->node, edited.name, what,
                                        edited.isCurve() ? curveNodeProperties(edited.curve()) : surfaceNodeProperties(edited.surface()));
    return out;
}

std::vector<ParameterSpec> editParameters(std::vector<ParameterSpec> own) {
    auto specs = sourceParameters();
    specs.push_back(param::choice("direction", {"u", "v"}, "u").withHelp("surfaces: the parameter direction to edit"));
    for (auto& s : own) specs.push_back(std::move(s));
    specs.push_back(param::path("output", PathRole::Output).withExtensions(kExchangeExtensions).withShortName('o').makeOptional()
                        .withHelp("write the file's shapes (or the node's) with the edited one to this STEP or IGES file"));
    return specs;
}

std::unique_ptr<Algorithm> editAlgorithm(const std::string& id, const std::string& verb, const std::string& label, const std::string& summary,
                                         const std::string& example, std::vector<ParameterSpec> own, Edit edit) {
    AlgorithmInfo info{.id = id, .label = label, .summary = summary, .category = "Splines", .verb = verb, .positionals = {"input"},
                       .details = "Examples: isolab-cli " + example + " --scene s.json --node 3\n"
                                  "          isolab-cli " + example + " part.step --index 0 -o edited.step\n"
                                  "JSON keys: kind, name, max_deviation_mm, degree, control_points, knots, domain, length_mm, bounds, closed,\n"
                                  "rational (curves), degree_u, degree_v, control_points_u, control_points_v, knots_u, knots_v (surfaces),\n"
                                  "output, scene_changed."};
    return makeAlgorithm(std::move(info), editParameters(std::move(own)),
                         [id, label, edit = std::move(edit)](const ParameterValues& values, Context& context) {
                             return runEdit(id, label, edit, values, context);
                         });
}

/// n knots evenly inside every non-empty span of @p knots' domain.
std::vector<double> spanKnots(const std::vector<double>& knots, int degree, int n) {
    std::vector<double> inserted;
    const std::size_t last = knots.size() - static_cast<std::size_t>(degree) - 1;
    for (std::size_t i = static_cast<std::size_t>(degree); i < last; ++i) {
        const double a = knots[i], b = knots[i + 1];
        if (!(b > a)) continue;
        for (int k = 1; k <= n; ++k) inserted.push_back(a + (b - a) * k / (n + 1));
    }
    return inserted;
}

int timesOf(const ParameterValues& v, const char* name) { return static_cast<int>(v.getInt(name)); }

}  // namespace

std::unique_ptr<Algorithm> makeInsertKnotAlgorithm() {
    return editAlgorithm(
        "splines.insert-knot", "insert-knot", "Insert knot", "Inserts a knot into a curve or surface (the shape unchanged).", "insert-knot --u 0.5",
        {param::real("u").withHelp("the knot value, inside the domain (along --direction for surfaces)"),
         param::integer("times", 1).withRange(1, 32).withHelp("how many times (up to the degree, counting its present multiplicity)")},
        {[](const geom::NurbsCurve& c, const ParameterValues& v) { return geom::insertKnot(c, v.getDouble("u"), timesOf(v, "times")); },
         [](const geom::NurbsSurface& s, geom::SurfaceDirection d, const ParameterValues& v) {
             return geom::insertSurfaceKnot(s, d, v.getDouble("u"), timesOf(v, "times"));
         }});
}

std::unique_ptr<Algorithm> makeElevateAlgorithm() {
    return editAlgorithm(
        "splines.elevate-degree", "elevate-degree", "Elevate degree", "Raises the degree of a curve or surface (the shape unchanged).", "elevate-degree --by 1",
        {param::integer("by", 1).withRange(1, 16).withHelp("degrees to add")},
        {[](const geom::NurbsCurve& c, const ParameterValues& v) { return geom::elevateDegree(c, timesOf(v, "by")); },
         [](const geom::NurbsSurface& s, geom::SurfaceDirection d, const ParameterValues& v) { return geom::elevateSurfaceDegree(s, d, timesOf(v, "by")); }});
}

std::unique_ptr<Algorithm> makeRefineAlgorithm() {
    return editAlgorithm(
        "splines.refine", "refine-knots", "Refine knots", "Inserts knots evenly into every span of a curve or surface (the shape unchanged).",
        "refine-knots --per-span 2",
        {param::integer("per-span", 1).withRange(1, 64).withHelp("knots inserted into every knot span")},
        {[](const geom::NurbsCurve& c, const ParameterValues& v) { return geom::refineKnots(c, spanKnots(c.knots, c.degree, timesOf(v, "per-span"))); },
         [](const geom::NurbsSurface& s, geom::SurfaceDirection d, const ParameterValues& v) {
             const bool u = d == geom::SurfaceDirection::U;
             return geom::refineSurfaceKnots(s, d, spanKnots(u ? s.knotsU : s.knotsV, u ? s.degreeU : s.degreeV, timesOf(v, "per-span")));
         }});
}

}  // namespace isolab::splines
