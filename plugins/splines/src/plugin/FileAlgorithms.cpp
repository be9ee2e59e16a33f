// The file verbs of the splines plugin: tessellate (every surface of a STEP or IGES file into one
// mesh within a chordal bound), convert-splines (STEP <-> IGES) and evaluate (points, derivatives
// and curvatures of a file's or a node's spline: the headless way to check one).
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "SplineAlgorithms.h"
#include "SplineSource.h"
#include "SplineSupport.h"
#include "isolab/geom/AtomicFile.h"
#include "isolab/geom/NurbsEval.h"
#include "isolab/geom/SplineQuery.h"
#include "isolab/plugin/Json.h"
#include "isolab/spec/MeshOutput.h"

namespace isolab::splines {

using namespace plugin;
using nlohmann::json;

namespace {

ParameterSpec exchangeInput() {
    return param::path("input", PathRole::Input).withExtensions(kExchangeExtensions).withHelp("a STEP (.step, .stp) or IGES (.igs, .iges) file");
}

// --- tessellate ------------------------------------------------------------------------------

const std::string kTessellate = "splines.tessellate";

json pointJson(const geom::Point3& p) { return json::array({p.x, p.y, p.z}); }
json vectorJson(const geom::Vector3& v) { return json::array({v.x, v.y, v.z}); }

Result<RunOutput> runTessellate(const ParameterValues& values, Context& context) {
    const std::filesystem::path input = values.getString("input"), output = values.getString("output");
    auto shapes = readExchange(input);
    if (!shapes) return Result<RunOutput>::failureFrom(shapes);
    geom::TriangleMesh mesh;
    json surfaces = json::array();
    double bound = 0;
    std::int64_t curves = 0;
    for (std::size_t i = 0; i < shapes->size(); ++i) {
        const SplineShape& shape = (*shapes)[i];
        if (shape.isCurve()) {
            ++curves;
            continue;
        }
        if (!context.progress(0.1 + 0.7 * double(i) / double(shapes->size()), "tessellating"))
            return Result<RunOutput>::failure({cancelledDiagnostic(kTessellate)});
        auto piece = geom::tessellateSurface(shape.surface(), {.chordalToleranceMm = values.getDouble("tolerance"), .threads = 0});
        if (!piece) return Result<RunOutput>::failure("surface " + std::to_string(i) + " '" + shape.name + "': " + piece.errorText(), input.string());
        const auto offset = static_cast<std::uint32_t>(mesh.positions.size());
        std::vector<geom::Point3> points;
        for (const auto& p : piece->mesh.positions) points.push_back({p[0], p[1], p[2]});
        mesh.positions.insert(mesh.positions.end(), piece->mesh.positions.begin(), piece->mesh.positions.end());
        const bool normals = !piece->mesh.normals.empty() && (offset == 0 || mesh.normals.size() == offset);
        if (normals) mesh.normals.insert(mesh.normals.end(), piece->mesh.normals.begin(), piece->mesh.normals.end());
        else mesh.normals.clear();
        for (auto t : piece->mesh.triangles) mesh.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
        bound = std::max(bound, piece->errorBoundMm);
        surfaces.push_back({{"index", i}, {"name", shape.name}, {"bounds", boundsOf(points)}, {"triangles", piece->mesh.triangleCount()},
                            {"error_bound_mm", piece->errorBoundMm}, {"grid", {piece->gridU, piece->gridV}}});
    }
    if (surfaces.empty()) return Result<RunOutput>::failure("holds no surface to tessellate (" + std::to_string(curves) + " curves)", input.string());
    RunOutput out;
    if (auto ok = spec::writeAndReport(mesh, output, context, out); !ok) return Result<RunOutput>::failureFrom(ok);
    out.report["surfaces"] = static_cast<std::int64_t>(surfaces.size());
    out.report["curves_skipped"] = curves;
    out.report["error_bound_mm"] = bound;
    json report = reportToJson(out.report);
    report["per_surface"] = surfaces;
    context.setReportJson(report.dump());
    return out;
}

AlgorithmInfo tessellateInfo() {
    return {.id = kTessellate, .label = "Tessellate STEP/IGES", .summary = "Tessellates every surface of a STEP or IGES file into one mesh within a chordal bound.",
            .category = "Splines", .verb = "tessellate", .positionals = {"input"},
            .details = "Example: isolab-cli tessellate part.step --tolerance 0.01 -o part.ply\n"
                       "JSON keys: output, surfaces, curves_skipped, vertices, triangles, area_mm2, volume_mm3, watertight, boundary_edges,\n"
                       "error_bound_mm, per_surface [{index, name, bounds, triangles, error_bound_mm, grid}]."};
}

// --- convert-splines ---------------------------------------------------------------------------

const std::string kConvert = "splines.convert";

Result<RunOutput> runConvert(const ParameterValues& values, Context& context) {
    const std::filesystem::path input = values.getString("input"), output = values.getString("output");
    auto shapes = readExchange(input);
    if (!shapes) return Result<RunOutput>::failureFrom(shapes);
    for (const Diagnostic& d : shapes.diagnostics())
        if (d.severity == Severity::Warning) context.warn(d.message, d.location);
    if (!context.progress(0.5, "writing")) return Result<RunOutput>::failure({cancelledDiagnostic(kConvert)});
    if (auto ok = writeExchange(*shapes, output); !ok) return Result<RunOutput>::failureFrom(ok);
    RunOutput out;
    std::int64_t curves = 0;
    for (const auto& s : *shapes) curves += s.isCurve() ? 1 : 0;
    out.report["curves"] = curves;
    out.report["surfaces"] = static_cast<std::int64_t>(shapes->size()) - curves;
    out.report["output"] = output.string();
    out.files.push_back(output);
    return out;
}

AlgorithmInfo convertInfo() {
    return {.id = kConvert, .label = "Convert STEP/IGES", .summary = "Converts the curves and surfaces of a STEP file to IGES, or of an IGES file to STEP.",
            .category = "Splines", .verb = "convert-splines", .positionals = {"input"},
            .details = "Example: isolab-cli convert-splines part.igs -o part.step\nJSON keys: curves, surfaces, output."};
}

// --- evaluate ----------------------------------------------------------------------------------

const std::string kEvaluate = "splines.evaluate";

/// The parameters to evaluate at: given (each inside the domain) or 5 spread over it.
Result<std::vector<double>> parametersOf(const ParameterValues& values, const std::string& option, double lo, double hi) {
    std::vector<double> t;
    if (values.has(option)) t = values.getList(option);
    if (t.empty())
        for (int k = 0; k <= 4; ++k) t.push_back(lo + (hi - lo) * k / 4);
    for (double x : t)
        if (!(x >= lo && x <= hi))
            return Result<std::vector<double>>::failure({parameterError(option, "value " + std::to_string(x) + " lies outside the domain [" +
                                                                                    std::to_string(lo) + ", " + std::to_string(hi) + "]", kEvaluate)});
    return t;
}

Result<RunOutput> runEvaluate(const ParameterValues& values, Context& context) {
    auto source = splineSource(values, context, kEvaluate, true);
    if (!source) return Result<RunOutput>::failureFrom(source);
    const SplineShape& shape = source->shape();
    json report{{"name", shape.name}, {"kind", shape.isCurve() ? "curve" : "surface"}};
    json points = json::array();
    if (shape.isCurve()) {
        const geom::NurbsCurve& c = shape.curve();
        auto ev = geom::CurveEvaluator::create(c);
        if (!ev) return Result<RunOutput>::failureFrom(ev);
        auto us = parametersOf(values, "u", ev->uMin(), ev->uMax());
        if (!us) return Result<RunOutput>::failureFrom(us);
        if (values.has("v") && !values.getList("v").empty()) return Result<RunOutput>::failure({parameterError("v", "applies to surfaces, not to a curve", kEvaluate)});
        for (double u : *us) {
            const geom::CurvePoint p = ev->derivatives(u);
            auto k = geom::curveCurvature(c, u);
            points.push_back({{"u", u}, {"point", pointJson(p.point)}, {"derivative", vectorJson(p.first)}, {"second_derivative", vectorJson(p.second)},
                              {"curvature", k ? *k : 0.0}});
        }
        report["domain"] = {ev->uMin(), ev->uMax()};
    } else {
        const geom::NurbsSurface& s = shape.surface();
        auto ev = geom::SurfaceEvaluator::create(s);
        if (!ev) return Result<RunOutput>::failureFrom(ev);
        auto us = parametersOf(values, "u", ev->uMin(), ev->uMax());
        if (!us) return Result<RunOutput>::failureFrom(us);
        auto vs = parametersOf(values, "v", ev->vMin(), ev->vMax());
        if (!vs) return Result<RunOutput>::failureFrom(vs);
        for (double u : *us)
            for (double v : *vs) {
                const geom::SurfacePoint p = ev->pointAndPartials(u, v);
                auto k = geom::surfaceCurvature(s, u, v);
                points.push_back({{"u", u}, {"v", v}, {"point", pointJson(p.point)}, {"du", vectorJson(p.du)}, {"dv", vectorJson(p.dv)},
                                  {"normal", vectorJson(ev->normal(u, v))}, {"gaussian_curvature", k ? k->gaussian : 0.0},
                                  {"mean_curvature", k ? k->mean : 0.0}});
            }
        report["domain"] = {ev->uMin(), ev->uMax(), ev->vMin(), ev->vMax()};
    }
    report["points"] = points;
    RunOutput out;
    out.report["name"] = shape.name;
    out.report["kind"] = report["kind"].get<std::string>();
    out.report["evaluated"] = static_cast<std::int64_t>(points.size());
    if (values.has("output")) {
        const std::filesystem::path output = values.getString("output");
        AtomicFile file(output);
        if (auto ok = file.open(); !ok) return Result<RunOutput>::failureFrom(ok);
        const std::string text = report.dump(2) + "\n";
        file.write(text.data(), text.size());
        if (auto ok = file.commit(); !ok) return Result<RunOutput>::failureFrom(ok);
        out.files.push_back(output);
        out.report["output"] = output.string();
        report["output"] = output.string();
    }
    context.setReportJson(report.dump());
    return out;
}

std::vector<ParameterSpec> evaluateParameters() {
    auto specs = sourceParameters();
    specs.push_back(param::doubleList("u").makeOptional().withHelp("parameters along u (default: 5 spread over the domain)"));
    specs.push_back(param::doubleList("v").makeOptional().withHelp("surfaces: parameters along v; every (u, v) pair of the two lists"));
    specs.push_back(param::path("output", PathRole::Output).withExtensions({".json"}).withShortName('o').makeOptional()
                        .withHelp("also write the JSON report to this file"));
    return specs;
}

AlgorithmInfo evaluateInfo() {
    return {.id = kEvaluate, .label = "Evaluate spline", .summary = "Evaluates a curve or surface of a STEP/IGES file or of a scene node: points, derivatives, curvature.",
            .category = "Splines", .verb = "evaluate", .positionals = {"input"},
            .details = "Examples: isolab-cli evaluate part.step --index 0 --u 0,0.5,1\n"
                       "          isolab-cli evaluate --scene s.json --node 3 --u 0.25 --v 0.5\n"
                       "JSON keys: name, kind, domain, points [{u, point, derivative, second_derivative, curvature} for curves,\n"
                       "{u, v, point, du, dv, normal, gaussian_curvature, mean_curvature} for surfaces], output."};
}

}  // namespace

std::unique_ptr<Algorithm> makeTessellateAlgorithm() {
    return makeAlgorithm(tessellateInfo(),
                         {exchangeInput(),
                          param::path("output", PathRole::Output).withExtensions(kMeshExtensions).withShortName('o').withHelp("the mesh (PLY, STL, OBJ, OFF)"),
                          param::real("tolerance", 0.01).withRange(1e-6, 100).withUnits("mm").withHelp("chordal bound of every surface's tessellation")},
                         runTessellate);
}

std::unique_ptr<Algorithm> makeConvertAlgorithm() {
    return makeAlgorithm(convertInfo(),
                         {exchangeInput(), param::path("output", PathRole::Output).withExtensions(kExchangeExtensions).withShortName('o')
                                               .withHelp("the STEP or IGES file to write (atomically)")},
                         runConvert);
}

std::unique_ptr<Algorithm> makeEvaluateAlgorithm() { return makeAlgorithm(evaluateInfo(), evaluateParameters(), runEvaluate); }

}  // namespace isolab::splines
