// Golden files: regeneration and comparison (Golden.h).
//
// Tolerances (defaults of Tolerances; tests/data/README.md gives the reasoning to users):
//  - mesh: same vertex and triangle counts; every vertex within 1e-3 mm (max-norm) of its golden
//    vertex, matched by position, so a reordering (thread count) is no difference; the same
//    oriented triangles. Float32 coordinates of a ±30 mm phantom are exact to 2e-6 mm, so 1e-3 mm
//    is 500× rounding, and a thousandth of the smallest voxel edge (1 mm): any change of the
//    algorithm (interpolation, case table, geometry) moves vertices by a good part of a voxel.
//  - image: a pixel differs when one of its channels is off by more than 1 level (8-bit sRGB: the
//    same linear value rounded the other way). At most 0.25 % of the pixels may differ (48 of a
//    160×120 image), each by at most 64 levels: what one of the 2×2 antialiasing samples of a
//    pixel flipping across a silhouette or shadow edge does at full contrast (255 / 4). A shading
//    change alters whole regions; a moved object or camera, whole edges.
//  - json (scene, session): the same structure, keys, strings, booleans and integers; other numbers
//    within 1e-9 relative (they are printed to read back exactly, so 0 is expected).
//  - volume: the same dims, type and geometry (1e-6 mm); voxels off by at most 1 stored unit (a
//    rounding of the same analytic value) on at most 0.1 % of the voxels.
#include "Golden.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "MeshCompare.h"
#include "PngImage.h"
#include "RunProcess.h"
#include "isolab/geom/MeshIO.h"
#include "isolab/geom/MeshMetrics.h"
#include "isolab/volume/VolumeIO.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace isolab::golden {

Status writeSessionStep(const std::vector<std::string>& args);  // GoldenSession.cpp

namespace {

std::string format(const char* fmt, double value) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, fmt, value);
    return buffer;
}

std::string readText(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

std::string substitute(std::string arg, const std::map<std::string, std::string>& names) {
    for (const auto& [key, value] : names)
        for (std::size_t at = arg.find(key); at != std::string::npos; at = arg.find(key, at + value.size())) arg.replace(at, key.size(), value);
    return arg;
}

std::string commandLine(const std::vector<std::string>& argv) {
    std::string s;
    for (const auto& a : argv) s += (s.empty() ? "" : " ") + a;
    return s;
}

/// The largest distance from a vertex of @p from to the nearest vertex of @p to (mm), by a uniform
/// grid searched in growing shells around the query's cell.
double directedVertexHausdorff(const geom::TriangleMesh& from, const geom::TriangleMesh& to) {
    if (from.positions.empty() || to.positions.empty()) return from.positions.empty() ? 0 : std::numeric_limits<double>::infinity();
    const auto box = geom::bounds(to);
    const geom::Vec3d extent = box.max - box.min;
    const double cell = std::max(1e-6, std::cbrt(std::max(extent.x, 1e-3) * std::max(extent.y, 1e-3) * std::max(extent.z, 1e-3) /
                                                 static_cast<double>(to.positions.size())) * 2);
    const auto cellOf = [&](double v, double lo) { return static_cast<int64_t>(std::floor((v - lo) / cell)); };
    std::map<std::array<int64_t, 3>, std::vector<uint32_t>> grid;
    for (uint32_t v = 0; v < to.positions.size(); ++v) {
        const auto& p = to.positions[v];
        grid[{cellOf(p[0], box.min.x), cellOf(p[1], box.min.y), cellOf(p[2], box.min.z)}].push_back(v);
    }
    const int64_t span = std::max({cellOf(box.max.x, box.min.x), cellOf(box.max.y, box.min.y), cellOf(box.max.z, box.min.z)}) + 1;
    double worst = 0;
    for (const auto& p : from.positions) {
        const std::array<int64_t, 3> c{cellOf(p[0], box.min.x), cellOf(p[1], box.min.y), cellOf(p[2], box.min.z)};
        const int64_t outside = std::max({int64_t{0}, -c[0], -c[1], -c[2], c[0] - span, c[1] - span, c[2] - span});
        double best = std::numeric_limits<double>::infinity();
        for (int64_t r = 0; r <= outside + span + 1; ++r) {
            for (int64_t dz = -r; dz <= r; ++dz)
                for (int64_t dy = -r; dy <= r; ++dy)
                    for (int64_t dx = -r; dx <= r; ++dx) {
                        if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) != r) continue;
                        const auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
                        if (it == grid.end()) continue;
                        for (uint32_t v : it->second) {
                            const auto& q = to.positions[v];
                            const double d = std::hypot(double(p[0]) - q[0], double(p[1]) - q[1], double(p[2]) - q[2]);
                            best = std::min(best, d);
                        }
                    }
            if (best <= static_cast<double>(r) * cell) break;  // every unvisited cell is at least r cells away
        }
        worst = std::max(worst, best);
    }
    return worst;
}

double relative(double fresh, double golden) { return golden == 0 ? fresh - golden : fresh / golden - 1; }

/// Walks two JSON values side by side, counting values and differences.
struct JsonWalk {
    double relativeTolerance = 0;
    std::size_t values = 0, differences = 0;
    double largestRelative = 0;
    std::string first;  // "pointer: golden != fresh"

    void differ(const std::string& pointer, const json& a, const json& b) {
        if (differences++ == 0) first = (pointer.empty() ? "/" : pointer) + ": " + a.dump() + " != " + b.dump();
    }
    void walk(const json& a, const json& b, const std::string& pointer) {
        if (a.is_object() && b.is_object()) {
            std::set<std::string> keys;
            for (const auto& [k, v] : a.items()) keys.insert(k);
            for (const auto& [k, v] : b.items()) keys.insert(k);
            for (const auto& k : keys) {
                const std::string at = pointer + "/" + k;
                if (!a.contains(k) || !b.contains(k)) differ(at, a.value(k, json()), b.value(k, json()));
                else walk(a[k], b[k], at);
            }
            return;
        }
        if (a.is_array() && b.is_array()) {
            if (a.size() != b.size()) return differ(pointer + " (length)", a.size(), b.size());
            for (std::size_t i = 0; i < a.size(); ++i) walk(a[i], b[i], pointer + "/" + std::to_string(i));
            return;
        }
        ++values;
        if (a.is_number() && b.is_number() && !(a.is_number_integer() && b.is_number_integer())) {
            const double x = a.get<double>(), y = b.get<double>();
            const double r = std::abs(x - y) / std::max({1.0, std::abs(x), std::abs(y)});
            largestRelative = std::max(largestRelative, r);
            if (!(r <= relativeTolerance)) differ(pointer, a, b);
        } else if (a != b) {
            differ(pointer, a, b);
        }
    }
};

}  // namespace

Result<std::vector<Entry>> readManifest(const fs::path& path) {
    using R = Result<std::vector<Entry>>;
    json manifest;
    try {
        manifest = json::parse(readText(path));
    } catch (const json::exception& e) {
        return R::failure(std::string("not JSON: ") + e.what(), path.string());
    }
    if (manifest.value("format", "") != "isolab-golden" || manifest.value("version", 0) != 1)
        return R::failure("not an isolab-golden manifest of version 1", path.string());
    std::vector<Entry> entries;
    try {
        for (const auto& e : manifest.at("files")) {
            Entry entry;
            entry.file = e.at("file").get<std::string>();
            entry.kind = e.at("kind").get<std::string>();
            entry.about = e.value("about", "");
            entry.steps = e.at("steps").get<std::vector<std::vector<std::string>>>();
            static const std::set<std::string> kinds{"mesh", "image", "json", "session", "volume"};
            if (!kinds.count(entry.kind)) return R::failure("unknown kind '" + entry.kind + "' of " + entry.file, path.string());
            if (entry.steps.empty() || std::any_of(entry.steps.begin(), entry.steps.end(), [](const auto& s) { return s.empty(); }))
                return R::failure(entry.file + ": every entry needs steps, each a non-empty argv", path.string());
            if (e.contains("tolerances")) {
                const json& t = e["tolerances"];
                auto& tol = entry.tolerances;
                tol.vertexMm = t.value("vertex_mm", tol.vertexMm);
                tol.pixelLevels = t.value("pixel_levels", tol.pixelLevels);
                tol.outlierShare = t.value("outlier_share", tol.outlierShare);
                tol.outlierMaxLevels = t.value("outlier_max_levels", tol.outlierMaxLevels);
                tol.jsonRelative = t.value("json_relative", tol.jsonRelative);
                tol.voxelUnits = t.value("voxel_units", tol.voxelUnits);
                tol.voxelShare = t.value("voxel_share", tol.voxelShare);
            }
            entries.push_back(std::move(entry));
        }
    } catch (const json::exception& e) {
        return R::failure(std::string("bad manifest: ") + e.what(), path.string());
    }
    return entries;
}

Status regenerate(const Entry& entry, const Folders& folders, const Programs& programs) {
    const fs::path work = folders.work / entry.file;
    std::error_code ec;
    fs::create_directories(work, ec);
    fs::create_directories(folders.out, ec);
    const std::map<std::string, std::string> names{{"{out}", (folders.out / entry.file).string()},
                                                   {"{new}", folders.out.string()},
                                                   {"{work}", work.string()},
                                                   {"{data}", folders.data.string()}};
    for (const auto& step : entry.steps) {
        std::vector<std::string> args;
        for (std::size_t i = 1; i < step.size(); ++i) args.push_back(substitute(step[i], names));
        const std::string& program = step[0];
        const std::string where = entry.file + ": " + program + " " + commandLine(args);
        if (program == "copy") {
            if (args.size() != 2) return Status::failure("copy needs SRC DST", where);
            fs::create_directories(fs::path(args[1]).parent_path(), ec);
            fs::copy_file(args[0], args[1], fs::copy_options::overwrite_existing, ec);
            if (ec) return Status::failure(ec.message(), where);
        } else if (program == "session") {
            if (auto s = writeSessionStep(args); !s) return Status::failure(s.errorText(), where);
        } else if (program == "isolab-synth" || program == "isolab-cli") {
            const auto run = test::runProcess(program == "isolab-cli" ? programs.cli : programs.synth, args,
                                              {{"ISOLAB_PLUGIN_PATH", programs.pluginDir}});
            if (run.status != 0) return Status::failure("exit status " + std::to_string(run.status) + ": " + run.err, where);
        } else {
            return Status::failure("unknown program '" + program + "'", where);
        }
    }
    if (!fs::exists(folders.out / entry.file)) return Status::failure("the steps did not write " + entry.file, entry.file);
    return Ok{};
}

Comparison compareMeshes(const fs::path& golden, const fs::path& fresh, const Tolerances& tolerances) {
    auto a = geom::readMesh(golden);
    auto b = geom::readMesh(fresh);
    if (!a || !b) return {false, "unreadable: " + (!a ? a.errorText() : b.errorText())};
    const auto counts = [](const geom::TriangleMesh& m) { return std::to_string(m.vertexCount()) + " V, " + std::to_string(m.triangleCount()) + " F"; };
    std::string summary = counts(*a) + (a->vertexCount() == b->vertexCount() && a->triangleCount() == b->triangleCount() ? " (same)" : " vs " + counts(*b));
    const double hausdorff = std::max(directedVertexHausdorff(*a, *b), directedVertexHausdorff(*b, *a));
    const auto difference = test::compareMeshes(*a, *b, tolerances.vertexMm);
    summary += "; vertex Hausdorff " + format("%.3g", hausdorff) + " mm (tolerance " + format("%g", tolerances.vertexMm) + ")";
    summary += "; unmatched vertices " + std::to_string(difference.unmatchedVertices) + ", differing triangles " +
               std::to_string(difference.differentTriangles);
    summary += "; volume " + format("%+.2e", relative(geom::enclosedVolumeMm3(*b), geom::enclosedVolumeMm3(*a))) + ", area " +
               format("%+.2e", relative(geom::surfaceAreaMm2(*b), geom::surfaceAreaMm2(*a))) + " relative";
    return {difference.identical(), summary};
}

Comparison compareImages(const fs::path& golden, const fs::path& fresh, const Tolerances& tolerances) {
    test::PngImage a, b;
    std::string error;
    if (!test::readPngImage(golden, a, error) || !test::readPngImage(fresh, b, error)) return {false, "unreadable: " + error};
    if (a.width != b.width || a.height != b.height)
        return {false, "size " + std::to_string(a.width) + "x" + std::to_string(a.height) + " vs " + std::to_string(b.width) + "x" +
                           std::to_string(b.height)};
    int largest = 0;
    std::size_t differing = 0;
    double sum = 0;
    const std::size_t pixels = static_cast<std::size_t>(a.width) * a.height;
    for (std::size_t i = 0; i < pixels; ++i) {
        int d = 0;
        for (int c = 0; c < 4; ++c) d = std::max(d, std::abs(int(a.rgba[i * 4 + c]) - int(b.rgba[i * 4 + c])));
        largest = std::max(largest, d);
        sum += d;
        if (d > tolerances.pixelLevels) ++differing;
    }
    const auto allowed = static_cast<std::size_t>(std::floor(tolerances.outlierShare * static_cast<double>(pixels)));
    const bool match = differing <= allowed && (differing == 0 || largest <= tolerances.outlierMaxLevels);
    return {match, std::to_string(a.width) + "x" + std::to_string(a.height) + "; max difference " + std::to_string(largest) +
                       " levels; pixels off by more than " + std::to_string(tolerances.pixelLevels) + ": " + std::to_string(differing) +
                       " (at most " + std::to_string(allowed) + ", each <= " + std::to_string(tolerances.outlierMaxLevels) + "); mean " +
                       format("%.4f", sum / static_cast<double>(pixels))};
}

Comparison compareJson(const fs::path& golden, const fs::path& fresh, const Tolerances& tolerances) {
    json a, b;
    try {
        a = json::parse(readText(golden));
        b = json::parse(readText(fresh));
    } catch (const json::exception& e) {
        return {false, std::string("not JSON: ") + e.what()};
    }
    JsonWalk walk;
    walk.relativeTolerance = tolerances.jsonRelative;
    walk.walk(a, b, "");
    std::string summary = std::to_string(walk.values) + " values; differing " + std::to_string(walk.differences) +
                          "; largest relative number difference " + format("%.3g", walk.largestRelative) + " (tolerance " +
                          format("%g", tolerances.jsonRelative) + ")";
    if (!walk.first.empty()) summary += "; first " + walk.first.substr(0, 160);
    return {walk.differences == 0, summary};
}

Comparison compareVolumes(const fs::path& golden, const fs::path& fresh, const Tolerances& tolerances) {
    auto a = volume::readVolume(golden);
    auto b = volume::readVolume(fresh);
    if (!a || !b) return {false, "unreadable: " + (!a ? a.errorText() : b.errorText())};
    const auto& va = a->volume;
    const auto& vb = b->volume;
    if (va.dims() != vb.dims() || va.scalarType() != vb.scalarType()) return {false, "dims or scalar type differ"};
    const auto& ga = va.geometry;
    const auto& gb = vb.geometry;
    double geometry = geom::norm(ga.originMm - gb.originMm);
    for (int i = 0; i < 3; ++i) geometry = std::max(geometry, std::abs(ga.spacingMm[std::size_t(i)] - gb.spacingMm[std::size_t(i)]));
    for (std::size_t i = 0; i < 9; ++i) geometry = std::max(geometry, std::abs(ga.direction.a[i] - gb.direction.a[i]));
    const bool slicesEqual = ga.slicePositionsMm.size() == gb.slicePositionsMm.size();
    double largest = 0;
    std::size_t differing = 0;
    const auto& d = va.dims();
    for (int64_t k = 0; k < d[2]; ++k)
        for (int64_t j = 0; j < d[1]; ++j)
            for (int64_t i = 0; i < d[0]; ++i) {
                const double diff = std::abs(va.value(i, j, k) - vb.value(i, j, k));
                largest = std::max(largest, diff);
                if (diff > 0) ++differing;
            }
    const auto allowed = static_cast<std::size_t>(std::floor(tolerances.voxelShare * static_cast<double>(va.voxelCount())));
    const bool match = geometry <= 1e-6 && slicesEqual && largest <= tolerances.voxelUnits && differing <= allowed;
    return {match, std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]) + " " +
                       volume::scalarTypeName(va.scalarType()) + "; geometry difference " + format("%.3g", geometry) +
                       " mm; voxels differing " + std::to_string(differing) + " (at most " + std::to_string(allowed) + "), max " +
                       format("%g", largest) + " (at most " + std::to_string(tolerances.voxelUnits) + ")"};
}

Comparison compare(const Entry& entry, const fs::path& golden, const fs::path& fresh) {
    if (!fs::exists(golden)) return {false, "no golden file " + golden.string()};
    if (entry.kind == "mesh") return compareMeshes(golden, fresh, entry.tolerances);
    if (entry.kind == "image") return compareImages(golden, fresh, entry.tolerances);
    if (entry.kind == "volume") return compareVolumes(golden, fresh, entry.tolerances);
    return compareJson(golden, fresh, entry.tolerances);  // json, session
}

std::vector<std::string> unlistedFiles(const fs::path& data, const std::vector<Entry>& entries) {
    std::set<std::string> listed{"README.md", "golden.json"};
    for (const auto& e : entries) listed.insert(e.file);
    std::vector<std::string> unlisted;
    for (const auto& item : fs::recursive_directory_iterator(data)) {
        if (!item.is_regular_file()) continue;
        const std::string name = fs::relative(item.path(), data).generic_string();
        if (name.rfind("scenes/", 0) == 0 || listed.count(name)) continue;
        unlisted.push_back(name);
    }
    std::sort(unlisted.begin(), unlisted.end());
    return unlisted;
}

}  // namespace isolab::golden
