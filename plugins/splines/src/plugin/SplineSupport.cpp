// The splines plugin's shared pieces (SplineSupport.h).
#include "SplineSupport.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "isolab/geom/MeshMetrics.h"
#include "isolab/geom/NurbsEval.h"
#include "isolab/geom/SplineQuery.h"
#include "isolab/plugin/IO.h"
#include "isolab/plugin/Json.h"
#include "isolab/plugin/SceneQuery.h"
#include "isolab/spec/MeshOutput.h"

namespace isolab::splines {

using plugin::Value;

OutputKind outputKind(const std::filesystem::path& path) {
    if (path.empty()) return OutputKind::None;
    const std::string ext = plugin::lowerExtension(path);
    if (ext == ".step" || ext == ".stp") return OutputKind::Step;
    if (ext == ".igs" || ext == ".iges") return OutputKind::Iges;
    return OutputKind::Mesh;
}

std::vector<geom::Point3> pointsFromList(const std::vector<double>& flat) {
    std::vector<geom::Point3> points;
    points.reserve(flat.size() / 3);
    for (std::size_t i = 0; i + 2 < flat.size(); i += 3) points.push_back({flat[i], flat[i + 1], flat[i + 2]});
    return points;
}

std::vector<double> listFromPoints(const std::vector<geom::Point3>& points) {
    std::vector<double> flat;
    flat.reserve(points.size() * 3);
    for (const auto& p : points) flat.insert(flat.end(), {p.x, p.y, p.z});
    return flat;
}

std::vector<Diagnostic> asParameterErrors(const std::vector<Diagnostic>& diagnostics, const std::string& algorithmId,
                                          const std::map<std::string, std::string>& options) {
    std::vector<Diagnostic> out;
    for (const Diagnostic& d : diagnostics) {
        if (d.severity != Severity::Error) {
            out.push_back(d);
            continue;
        }
        // The field is the message's first word: "knots: ...", "weights[2]: ...".
        const std::size_t end = d.message.find_first_of(":[ ");
        const std::string field = d.message.substr(0, end);
        const auto it = options.find(field);
        if (it == options.end()) {
            out.push_back({Severity::Error, d.message, algorithmId});
            continue;
        }
        out.push_back(plugin::parameterError(it->second, "is not valid: " + d.message, algorithmId));
    }
    return out;
}

std::map<std::string, Value> curveNodeProperties(const geom::NurbsCurve& curve) { return plugin::curveProperties(curve); }

std::map<std::string, Value> surfaceNodeProperties(const geom::NurbsSurface& surface) { return plugin::surfaceProperties(surface); }

void recordRun(std::map<std::string, Value>& properties, const std::string& algorithmId, const plugin::ParameterValues& values) {
    nlohmann::json parameters = nlohmann::json::object();
    for (const auto& [name, value] : values.all())
        if (name != "output" && name != "add-to-scene") parameters[name] = plugin::valueToJson(value);
    properties["algorithm"] = algorithmId;
    properties["parameters"] = parameters.dump();
}

std::vector<double> boundsOf(const std::vector<geom::Point3>& points) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    std::vector<double> b{inf, inf, inf, -inf, -inf, -inf};
    for (const auto& p : points)
        for (int k = 0; k < 3; ++k) {
            b[static_cast<std::size_t>(k)] = std::min(b[static_cast<std::size_t>(k)], p[k]);
            b[static_cast<std::size_t>(k + 3)] = std::max(b[static_cast<std::size_t>(k + 3)], p[k]);
        }
    return b;
}

namespace {

/// The diagonal of the control points' box: the curve's size, for relative tolerances.
double sizeOf(const std::vector<geom::Point3>& points) {
    const auto b = boundsOf(points);
    return std::hypot(b[3] - b[0], b[4] - b[1], b[5] - b[2]);
}

std::vector<geom::Point3> meshPoints(const geom::TriangleMesh& mesh) {
    std::vector<geom::Point3> points;
    points.reserve(mesh.positions.size());
    for (const auto& p : mesh.positions) points.push_back({p[0], p[1], p[2]});
    return points;
}

}  // namespace

bool curveIsClosed(const geom::NurbsCurve& curve) {
    auto evaluator = geom::CurveEvaluator::create(curve);
    if (!evaluator) return false;
    const double gap = length(evaluator->point(evaluator->uMax()) - evaluator->point(evaluator->uMin()));
    return gap <= 1e-9 * std::max(1.0, sizeOf(curve.points));
}

Status reportCurve(const geom::NurbsCurve& curve, plugin::RunOutput& out) {
    auto lengthMm = geom::arcLength(curve);
    if (!lengthMm) return Status::failureFrom(lengthMm);
    auto polyline = geom::tessellateCurve(curve, 1e-7 * std::max(1e-3, sizeOf(curve.points)));
    if (!polyline) return Status::failureFrom(polyline);
    out.report["degree"] = static_cast<std::int64_t>(curve.degree);
    out.report["control_points"] = static_cast<std::int64_t>(curve.points.size());
    out.report["knots"] = static_cast<std::int64_t>(curve.knots.size());
    out.report["domain"] = std::vector<double>{curve.uMin(), curve.uMax()};
    out.report["length_mm"] = *lengthMm;
    out.report["bounds"] = boundsOf(polyline->points);
    out.report["closed"] = curveIsClosed(curve);
    out.report["rational"] = curve.rational();
    return Ok{};
}

namespace {

/// A closed surface whose Su x Sv points inwards (a revolved profile running the other way) turned
/// outward: u reversed exactly (knots mirrored, rows of the net reversed), the mesh's winding and
/// normals with it.
void orientOutward(geom::NurbsSurface& surface, geom::TriangleMesh& mesh) {
    if (!geom::analyseTopology(mesh).watertight() || geom::enclosedVolumeMm3(mesh) >= 0) return;
    const double a = surface.knotsU.front(), b = surface.knotsU.back();
    std::reverse(surface.knotsU.begin(), surface.knotsU.end());
    for (double& k : surface.knotsU) k = a + b - k;
    const auto row = static_cast<std::size_t>(surface.countV);
    for (int i = 0, j = surface.countU - 1; i < j; ++i, --j)
        for (std::size_t k = 0; k < row; ++k) {
            std::swap(surface.points[static_cast<std::size_t>(i) * row + k], surface.points[static_cast<std::size_t>(j) * row + k]);
            std::swap(surface.weights[static_cast<std::size_t>(i) * row + k], surface.weights[static_cast<std::size_t>(j) * row + k]);
        }
    for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
    for (auto& n : mesh.normals)
        for (float& c : n) c = -c;
    for (auto& corners : mesh.cornerNormals) {
        std::swap(corners[1], corners[2]);
        for (auto& n : corners)
            for (float& c : n) c = -c;
    }
}

}  // namespace

Result<geom::SurfaceTessellation> tessellateAndReport(geom::NurbsSurface& surface, double toleranceMm,
                                                      const std::filesystem::path& meshOutput, plugin::Context& context,
                                                      plugin::RunOutput& out) {
    using R = Result<geom::SurfaceTessellation>;
    auto tessellation = geom::tessellateSurface(surface, {.chordalToleranceMm = toleranceMm, .threads = 0});
    if (!tessellation) return tessellation;
    orientOutward(surface, tessellation->mesh);
    if (!context.progress(0.6, "writing")) return R::failure({plugin::cancelledDiagnostic("splines")});
    if (auto ok = spec::writeAndReport(tessellation->mesh, meshOutput, context, out); !ok) return R::failureFrom(ok);
    const geom::MeshTopology topology = geom::analyseTopology(tessellation->mesh);
    if (!topology.watertight()) out.report.erase("volume_mm3");
    out.report["manifold"] = topology.manifold();
    out.report["error_bound_mm"] = tessellation->errorBoundMm;
    out.report["grid"] = std::vector<double>{double(tessellation->gridU), double(tessellation->gridV)};
    out.report["degree_u"] = static_cast<std::int64_t>(surface.degreeU);
    out.report["degree_v"] = static_cast<std::int64_t>(surface.degreeV);
    out.report["control_points_u"] = static_cast<std::int64_t>(surface.countU);
    out.report["control_points_v"] = static_cast<std::int64_t>(surface.countV);
    out.report["rational"] = surface.rational();
    out.report["bounds"] = boundsOf(meshPoints(tessellation->mesh));
    return tessellation;
}

Result<std::vector<SplineShape>> readExchange(const std::filesystem::path& path) {
    return outputKind(path) == OutputKind::Iges ? readIges(path) : readStep(path);
}

Status writeExchange(const std::vector<SplineShape>& shapes, const std::filesystem::path& path) {
    return outputKind(path) == OutputKind::Iges ? writeIges(shapes, path) : writeStep(shapes, path);
}

}  // namespace isolab::splines
