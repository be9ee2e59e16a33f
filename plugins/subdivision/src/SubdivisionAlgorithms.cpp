// subdivision.surface and subdivision.curve: parameter tables at the top, then the runs.
#include "SubdivisionAlgorithms.h"

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "isolab/geom/AtomicFile.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/geom/PolygonMesh.h"
#include "isolab/geom/Subdivision.h"
#include "isolab/geom/SubdivisionCurve.h"
#include "isolab/plugin/SceneQuery.h"
#include "isolab/spec/MeshOutput.h"
#include "isolab/volume/MemoryBudget.h"

namespace isolab::subdivision {

using namespace plugin;

namespace {

constexpr const char* kSurfaceId = "subdivision.surface";
constexpr const char* kCurveId = "subdivision.curve";
const std::vector<std::string> kMeshExtensions{".ply", ".stl", ".obj", ".off"};

ParameterSpec memoryParameter() {
    return param::text("max-memory")
        .withLabel("Memory budget")
        .makeOptional()
        .withHelp("memory budget, e.g. 2G or 512M (default: available physical memory); a refinement whose estimate exceeds it is refused");
}

std::vector<ParameterSpec> surfaceParameters() {
    return {
        param::path("input", PathRole::Input).withExtensions(kMeshExtensions).makeOptional()
            .withHelp("the control cage, a mesh file read with its faces as they are (quads stay quads); or give --node"),
        param::nodeRef("node").makeOptional()
            .withHelp("a node with a mesh (primitive, isosurface, import) as the cage, in scene coordinates (--scene DOC.json on the command line)"),
        param::choice("scheme", {"catmull-clark", "loop", "doo-sabin", "butterfly", "sqrt3"}, "catmull-clark")
            .withHelp("Catmull-Clark (any polygons), Loop (triangles), Doo-Sabin (any polygons), butterfly (triangles, interpolating), sqrt3 (triangles)"),
        param::integer("levels", 2).withRange(0, 12).withHelp("refinement steps (0: the cage itself)"),
        param::doubleList("creases").makeOptional().withListShape(3)
            .withHelp("a,b,sharpness,...: the cage edge between vertices a and b is a crease; sharpness 10 or more: sharp at every level, "
                      "s in (0, 10): sharp for floor(s) levels, then blended to smooth (Catmull-Clark and Loop)"),
        param::doubleList("corners").makeOptional().withListShape(2)
            .withHelp("v,sharpness,...: cage vertex v is a corner with that sharpness (Catmull-Clark and Loop)"),
        param::choice("boundary", {"edge-only", "edge-and-corner"}, "edge-only")
            .withHelp("boundary interpolation as OpenSubdiv's: edge-and-corner also pins boundary vertices of valence 2"),
        param::boolean("join-triangles", true)
            .withHelp("Catmull-Clark and Doo-Sabin on an all-triangle cage: first join coplanar triangle pairs into the quads they were (a box primitive's faces)"),
        param::boolean("limit", false).withHelp("move the result's vertices onto the limit surface, with limit normals (Catmull-Clark and Loop)"),
        param::integer("regular-levels").makeOptional().withRange(0, 12)
            .withHelp("adaptive Catmull-Clark: refine regular regions (away from extraordinary vertices, creases, corners and "
                      "boundaries) only this many levels, the rest to --levels; transition faces get the finer edge points (no T-junctions)"),
        memoryParameter(),
        param::path("output", PathRole::Output).withExtensions(kMeshExtensions).withShortName('o').makeOptional()
            .withHelp("where to write the result (OBJ, OFF and PLY keep its quads, STL is triangulated; written atomically)"),
        param::boolean("add-to-scene", false).withHelp("also add the result to the document as a mesh node (the panel's preview)"),
    };
}

std::vector<ParameterSpec> curveParameters() {
    return {
        param::doubleList("points", std::vector<double>{0, 0, 0, 10, 0, 10, 20, 0, 0, 30, 0, 10}).withListShape(3).withUnits("mm")
            .withHelp("the control polygon x,y,z,... (or give --node)"),
        param::nodeRef("node").makeOptional().withHelp("a curve node: its control points in scene coordinates, closed as the node is"),
        param::boolean("closed", false).withHelp("a closed polygon (the last point joins the first); taken from the node with --node"),
        param::choice("scheme", {"chaikin", "cubic-bspline", "four-point", "pascal", "mask"}, "cubic-bspline")
            .withHelp("Chaikin (1/4 (1,3,3,1)), the cubic B-spline rule (1/8 (1,4,6,4,1)), the four-point interpolating scheme, "
                      "a row of Pascal's triangle (--degree), or --mask"),
        param::integer("levels", 3).withRange(0, 24).withHelp("refinement steps"),
        param::real("tension", 1.0 / 16).withRange(0, geom::kFourPointMaxTension, false, true).withHelp("the four-point scheme's w"),
        param::integer("degree", 2).withRange(1, 16).withHelp("pascal: the B-spline degree whose mask is row degree + 1 over 2^degree"),
        param::doubleList("mask").makeOptional().withHelp("mask: the coefficients alpha of equation (115), alpha_first ... (even and odd parts each summing to 1)"),
        param::integer("mask-first", 0).withRange(-64, 64).withHelp("mask: the index of the first coefficient"),
        param::boolean("limit", false).withHelp("report the limit points instead (closed form: chaikin and cubic-bspline)"),
        param::integer("max-points", 10000000).withRange(1, 1000000000).withHelp("refuse results with more points"),
        param::path("output", PathRole::Output).withExtensions({".json"}).withShortName('o').makeOptional()
            .withHelp("also write the refined points as JSON ({\"closed\": ..., \"points\": [[x, y, z], ...]}, written atomically)"),
        param::boolean("add-to-scene", false).withHelp("also add the refined polygon to the document as a polyline curve node"),
    };
}

Result<std::size_t> budgetOf(const ParameterValues& values, const std::string& owner) {
    volume::MemoryBudget budget;
    if (values.has("max-memory")) {
        auto bytes = volume::parseMemorySize(values.getString("max-memory"));
        if (!bytes) return Result<std::size_t>::failure({parameterError("max-memory", bytes.errorText(), owner)});
        budget.bytes = *bytes;
    }
    return static_cast<std::size_t>(budget.limit());
}

/// An index given as a number: a non-negative integer below @p count.
Result<std::uint32_t> indexOf(double value, std::size_t count, const std::string& field, const std::string& owner) {
    if (!(value >= 0) || value != std::floor(value) || value >= static_cast<double>(count))
        return Result<std::uint32_t>::failure(
            {parameterError(field, "vertex " + std::to_string(value) + " is not a vertex of the cage (0 to " + std::to_string(count - 1) + ")", owner)});
    return static_cast<std::uint32_t>(value);
}

/// The cage from --input or --node, and its name.
struct Cage {
    geom::PolygonMesh mesh;
    std::string name;
    NodeId node = kNoNode;  ///< the scene node it came from
};
Result<Cage> cageOf(const ParameterValues& values, Context& context, const std::string& owner) {
    using R = Result<Cage>;
    const bool hasInput = values.has("input"), hasNode = values.has("node");
    if (hasInput == hasNode)
        return R::failure({parameterError(hasInput ? "node" : "input", hasInput ? "and --input exclude each other: give one"
                                                                                : "is required (a mesh file), or --node with --scene", owner)});
    if (hasInput) {
        const std::filesystem::path path = values.getString("input");
        auto read = geom::readPolygonMesh(path);
        if (!read) return R::failureFrom(read);
        for (const auto& d : read.diagnostics()) context.warn(d.message, d.location);
        return Cage{std::move(*read), path.stem().string(), kNoNode};
    }
    const Scene* scene = context.scene();
    if (!scene) return R::failure({parameterError("node", "needs a document (--scene DOC.json on the command line)", owner)});
    const NodeId id = values.getNodeRef("node").id;
    const Node* node = scene->find(id);
    if (!node) return R::failure({parameterError("node", "there is no node " + std::to_string(id), owner)});
    if (!node->mesh || node->mesh->triangleCount() == 0)
        return R::failure({parameterError("node", describeNode(*node) + " has no mesh to subdivide", owner)});
    auto world = worldMesh(*scene, id);
    if (!world) return R::failureFrom(world);
    return Cage{geom::polygonMeshFromTriangles(*world), node->name, id};
}

Result<RunOutput> runSurface(const ParameterValues& values, Context& context) {
    using R = Result<RunOutput>;
    const std::string id = kSurfaceId;
    const bool toFile = values.has("output"), toScene = values.getBool("add-to-scene");
    if (!toFile && !toScene) return R::failure("nothing to do: give an output file (-o OUT.obj) or --add-to-scene", id);
    auto scheme = geom::schemeFromName(values.getString("scheme"));
    if (!scheme) return R::failure({parameterError("scheme", scheme.errorText(), id)});
    auto budget = budgetOf(values, id);
    if (!budget) return R::failureFrom(budget);
    auto cage = cageOf(values, context, id);
    if (!cage) return R::failureFrom(cage);
    const geom::PolygonMesh mesh = geom::subdivisionCage(std::move(cage->mesh), *scheme, values.getBool("join-triangles"));

    geom::SubdivisionOptions options;
    options.levels = static_cast<int>(values.getInt("levels"));
    const std::vector<double> creases = values.has("creases") ? values.getList("creases") : std::vector<double>{};
    for (std::size_t i = 0; i + 2 < creases.size(); i += 3) {
        auto a = indexOf(creases[i], mesh.vertexCount(), "creases", id);
        auto b = indexOf(creases[i + 1], mesh.vertexCount(), "creases", id);
        if (!a) return R::failureFrom(a);
        if (!b) return R::failureFrom(b);
        options.creases.push_back({*a, *b, creases[i + 2]});
    }
    const std::vector<double> corners = values.has("corners") ? values.getList("corners") : std::vector<double>{};
    for (std::size_t i = 0; i + 1 < corners.size(); i += 2) {
        auto v = indexOf(corners[i], mesh.vertexCount(), "corners", id);
        if (!v) return R::failureFrom(v);
        options.corners.push_back({*v, corners[i + 1]});
    }
    options.boundary = values.getString("boundary") == "edge-and-corner" ? geom::BoundaryInterpolation::EdgeAndCorner
                                                                         : geom::BoundaryInterpolation::EdgeOnly;
    options.memoryBudgetBytes = *budget;
    options.progress = [&context](int done, int levels) { return context.progress(0.1 + 0.6 * done / std::max(levels, 1), "refining"); };
    const bool limit = values.getBool("limit");
    if (limit && *scheme != geom::SubdivisionScheme::CatmullClark && *scheme != geom::SubdivisionScheme::Loop)
        return R::failure({parameterError("limit", "limit positions exist in closed form for catmull-clark and loop only", id)});
    if (limit && (!options.creases.empty() || !options.corners.empty()))
        return R::failure({parameterError("limit", "cannot be combined with creases or corners (the refined mesh's limit would lose them); "
                                                   "refine more levels instead", id)});
    const bool adaptive = values.has("regular-levels");
    if (adaptive && *scheme != geom::SubdivisionScheme::CatmullClark)
        return R::failure({parameterError("regular-levels", "adaptive refinement is for catmull-clark only", id)});
    if (adaptive && values.getInt("regular-levels") > options.levels)
        return R::failure({parameterError("regular-levels", "must not exceed --levels (" + std::to_string(options.levels) + ")", id)});
    if (adaptive && limit) return R::failure({parameterError("limit", "cannot be combined with --regular-levels", id)});
    auto estimate = geom::estimateSubdivision(mesh, *scheme, options.levels);
    if (!estimate) return R::failureFrom(estimate);
    if (!context.progress(0.1, "refining")) return R::failure({cancelledDiagnostic(id)});
    auto refined = adaptive ? geom::subdivideAdaptive(mesh, options, static_cast<int>(values.getInt("regular-levels")))
                            : geom::subdivide(mesh, *scheme, options);
    if (!refined) {
        if (context.cancelled()) return R::failure({cancelledDiagnostic(id)});
        return R::failureFrom(refined);
    }
    for (const auto& d : refined.diagnostics()) context.warn(d.message, d.location);
    geom::PolygonMesh result = std::move(*refined);
    geom::TriangleMesh triangles;
    if (limit) {
        geom::SubdivisionOptions plain;
        plain.boundary = options.boundary;
        auto surface = geom::limitSurface(result, *scheme, plain);
        if (!surface) return R::failureFrom(surface);
        result.points = surface->positions;
        triangles = geom::triangulatePolygonMesh(result);
        for (std::size_t v = 0; v < triangles.normals.size(); ++v) {
            const auto& n = surface->normals[v];
            triangles.normals[v] = {static_cast<float>(n.x), static_cast<float>(n.y), static_cast<float>(n.z)};
        }
    } else {
        triangles = geom::triangulatePolygonMesh(result);
    }
    if (!context.progress(0.8, "writing")) return R::failure({cancelledDiagnostic(id)});

    RunOutput out;
    if (toFile) {
        const std::filesystem::path output = values.getString("output");
        if (auto ok = geom::writePolygonMesh(result, output); !ok) return R::failureFrom(ok);
        out.files.push_back(output);
        out.report["output"] = output.string();
    }
    if (auto ok = spec::writeAndReport(triangles, {}, context, out); !ok) return R::failureFrom(ok);
    std::int64_t quads = 0;
    for (std::size_t f = 0; f < result.faceCount(); ++f) quads += result.faceSize(f) == 4 ? 1 : 0;
    out.report["scheme"] = std::string(geom::schemeName(*scheme));
    out.report["levels"] = static_cast<std::int64_t>(options.levels);
    out.report["cage_vertices"] = static_cast<std::int64_t>(mesh.vertexCount());
    out.report["cage_faces"] = static_cast<std::int64_t>(mesh.faceCount());
    out.report["faces"] = static_cast<std::int64_t>(result.faceCount());
    out.report["quads"] = quads;
    out.report["estimate_mib"] = static_cast<double>(estimate->bytes) / (1024.0 * 1024.0);
    out.report["limit"] = limit;
    out.report["adaptive"] = adaptive;
    if (toScene) {
        auto add = spec::addMeshNode(std::move(triangles), cage->name + " (" + geom::schemeName(*scheme) + " " + std::to_string(options.levels) + ")", id);
        if (cage->node == kNoNode) out.command = std::move(add);
        else {
            // The smooth result takes the cage node's place in the view: the cage is hidden (the
            // app draws it as an overlay over the result), as CSG hides its operands.
            auto macro = std::make_unique<MacroCommand>("Subdivide '" + cage->name + "'");
            macro->add(std::move(add));
            macro->add(std::make_unique<SetPropertyCommand>(cage->node, "visible", Value(false)));
            out.command = std::move(macro);
        }
    }
    context.progress(1.0, "done");
    return out;
}

Result<RunOutput> runCurve(const ParameterValues& values, Context& context) {
    using R = Result<RunOutput>;
    const std::string id = kCurveId;
    std::vector<geom::Point3> points;
    bool closed = values.getBool("closed");
    std::string name = "subdivided polygon";
    if (values.has("node")) {
        const Scene* scene = context.scene();
        if (!scene) return R::failure({parameterError("node", "needs a document (--scene DOC.json on the command line)", id)});
        const NodeId node = values.getNodeRef("node").id;
        auto curve = worldCurve(*scene, node);
        if (!curve) return R::failure({parameterError("node", curve.errorText(), id)});
        points = curve->curve.points;
        closed = curve->closed;
        // A closed curve's NURBS form repeats its first points: the polygon is the node's own.
        const Node& n = scene->node(node);
        auto flat = listProperty(n, "points");
        if (flat && flat->size() / 3 < points.size()) points.resize(flat->size() / 3);
        name = n.name + " (subdivided)";
    } else {
        const auto& flat = values.getList("points");
        for (std::size_t i = 0; i + 2 < flat.size(); i += 3) points.emplace_back(flat[i], flat[i + 1], flat[i + 2]);
    }
    geom::CurveSubdivisionOptions options;
    options.closed = closed;
    options.levels = static_cast<int>(values.getInt("levels"));
    options.tension = values.getDouble("tension");
    options.maxPoints = static_cast<std::size_t>(values.getInt("max-points"));
    const std::string& scheme = values.getString("scheme");
    if (scheme == "chaikin") options.scheme = geom::CurveScheme::Chaikin;
    else if (scheme == "cubic-bspline") options.scheme = geom::CurveScheme::CubicBSpline;
    else if (scheme == "four-point") options.scheme = geom::CurveScheme::FourPoint;
    else {
        options.scheme = geom::CurveScheme::Mask;
        if (scheme == "pascal") {
            options.mask = geom::pascalMask(static_cast<int>(values.getInt("degree")));
        } else {
            if (!values.has("mask")) return R::failure({parameterError("mask", "is required with --scheme mask", id)});
            options.mask.alpha = values.getList("mask");
            options.mask.first = static_cast<int>(values.getInt("mask-first"));
            if (auto ok = geom::checkCurveMask(options.mask); !ok) return R::failure({parameterError("mask", ok.errorText(), id)});
        }
    }
    std::vector<geom::Point3> refined;
    if (values.getBool("limit")) {
        auto limit = geom::curveLimit(points, options);
        if (!limit) return R::failure({parameterError("limit", limit.errorText(), id)});
        refined = std::move(limit->positions);
    } else {
        auto made = geom::subdivideCurve(points, options);
        if (!made) return R::failureFrom(made);
        refined = std::move(*made);
    }
    RunOutput out;
    std::vector<double> flat;
    flat.reserve(refined.size() * 3);
    for (const auto& p : refined) flat.insert(flat.end(), {p.x, p.y, p.z});
    out.report["scheme"] = scheme;
    out.report["levels"] = static_cast<std::int64_t>(options.levels);
    out.report["closed"] = closed;
    out.report["input_points"] = static_cast<std::int64_t>(points.size());
    out.report["point_count"] = static_cast<std::int64_t>(refined.size());
    out.report["points"] = flat;
    if (values.has("output")) {
        nlohmann::json file{{"closed", closed}, {"scheme", scheme}, {"levels", options.levels}, {"points", nlohmann::json::array()}};
        for (const auto& q : refined) file["points"].push_back({q.x, q.y, q.z});
        const std::filesystem::path output = values.getString("output");
        AtomicFile atomic(output);
        if (auto ok = atomic.open(); !ok) return R::failureFrom(ok);
        const std::string text = file.dump(1) + "\n";
        atomic.write(text.data(), text.size());
        if (auto ok = atomic.commit(); !ok) return R::failureFrom(ok);
        out.files.push_back(output);
        out.report["output"] = output.string();
    }
    if (values.getBool("add-to-scene"))
        out.command = std::make_unique<AddNodeCommand>(
            singleNode("curve", name, {{"kind", std::string("polyline")}, {"points", flat}, {"closed", closed}}));
    return out;
}

}  // namespace

std::unique_ptr<Algorithm> makeSurfaceAlgorithm() {
    return makeAlgorithm(AlgorithmInfo{.id = kSurfaceId, .label = "Subdivision surface",
                                       .summary = "Refines a polygon mesh by Catmull-Clark, Loop, Doo-Sabin, butterfly or sqrt(3), with creases, corners and limit positions.",
                                       .category = "Subdivision", .verb = "subdivide", .positionals = {"input"},
                                       .details = "Examples: isolab-cli subdivide cage.obj --levels 3 -o smooth.obj\n"
                              "          isolab-cli subdivide cube.off --creases 0,1,10,1,3,2.5 -o creased.ply\n"
                              "          isolab-cli subdivide --scene s.json --node 3 --scheme loop --add-to-scene\n"
                              "          isolab-cli subdivide cage.obj --levels 5 --regular-levels 2 -o adaptive.obj\n"
                              "JSON keys: scheme, levels, cage_vertices, cage_faces, vertices, faces, quads, triangles, estimate_mib, limit, adaptive,\n"
                                                  "volume_mm3, area_mm2, watertight, boundary_edges, output, scene_changed."},
                         surfaceParameters(), runSurface);
}

std::unique_ptr<Algorithm> makeCurveAlgorithm() {
    return makeAlgorithm(AlgorithmInfo{.id = kCurveId, .label = "Subdivision curve",
                                       .summary = "Refines a control polygon by Chaikin, the cubic B-spline rule, the four-point scheme or a mask (course notes 7.1).",
                                       .category = "Subdivision", .verb = "subdivide-curve", .positionals = {},
                                       .details = "Examples: isolab-cli subdivide-curve --points 0,0,0,1,1,0,2,0,0 --scheme chaikin --levels 4\n"
                              "          isolab-cli subdivide-curve --scheme mask --mask 0.125,0.5,0.75,0.5,0.125 --mask-first -2 --points ...\n"
                                                  "JSON keys: scheme, levels, closed, input_points, point_count, points, output, scene_changed."},
                         curveParameters(), runCurve);
}

}  // namespace isolab::subdivision
