// bench_raytrace_nurbs: a sphere and a torus ray-cast three ways on one thread: exactly as NURBS
// surfaces (NurbsShape: libgeom's nurbsSphere / nurbsTorus), as the analytic primitives (Sphere, the
// Torus quartic) and as fine tessellations (geom::tessellateSurface at a chordal bound, MeshShape).
// The rays are a camera's: a W x W grid through a 35° view of the shape (about 60 % hit). Prints
// JSON: per shape and way, the build seconds, the median rays/s of the runs, the hit count, and the
// ratios to the primitive; the NURBS rows add the patch and leaf counts and how many rays needed
// refinement (Newton failing from a leaf's centre).
//
//   bench_raytrace_nurbs [--size W] [--runs N] [--tolerance MM] [--flatness F] [--max-depth D] [--no-mesh]
//
// --no-mesh leaves the tessellation out (its build dominates a profile of the NURBS path).
// Defaults: W = 512, 5 runs, tessellation tolerance 1e-4 of the shape's size, NurbsShapeOptions'
// flatness and depth.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "MeshShape.h"
#include "NurbsShape.h"
#include "Primitives.h"
#include "isolab/geom/NurbsShapes.h"
#include "isolab/geom/SplineTessellate.h"

namespace geom = isolab::geom;
namespace rt = isolab::raytracer;
using Clock = std::chrono::steady_clock;

namespace {

double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

/// A pinhole camera at @p eye looking at the origin, 35° across, W x W rays.
std::vector<rt::Ray> cameraRays(const rt::Point3& eye, int size) {
    const rt::Vector3 forward = geom::normalized(rt::Point3{0, 0, 0} - eye);
    const rt::Vector3 right = geom::normalized(cross(forward, geom::anyPerpendicular(forward)));
    const rt::Vector3 up = cross(right, forward);
    const double half = std::tan(35.0 * geom::kPi / 360);
    std::vector<rt::Ray> rays;
    rays.reserve(static_cast<std::size_t>(size) * size);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const double sx = (2 * (x + 0.5) / size - 1) * half, sy = (1 - 2 * (y + 0.5) / size) * half;
            rays.push_back({eye, geom::normalized(forward + right * sx + up * sy)});
        }
    return rays;
}

struct Timing {
    double raysPerSecond = 0;
    std::size_t hits = 0;
};

Timing time(const rt::Shape& shape, const std::vector<rt::Ray>& rays, int runs) {
    std::vector<double> rates;
    Timing out;
    for (int r = 0; r < runs; ++r) {
        std::size_t hits = 0;
        const auto t0 = Clock::now();
        for (const rt::Ray& ray : rays) hits += shape.intersectFirst(ray, 0).has_value();
        rates.push_back(static_cast<double>(rays.size()) / seconds(t0, Clock::now()));
        out.hits = hits;
    }
    std::sort(rates.begin(), rates.end());
    out.raysPerSecond = rates[rates.size() / 2];
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    int size = 512, runs = 5;
    double tolerance = 1e-4;
    bool withMesh = true;
    rt::NurbsShapeOptions shapeOptions;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--no-mesh") { withMesh = false; continue; }
        if (i + 1 >= argc) { std::cerr << "missing value after " << a << "\n"; return 2; }
        if (a == "--size") size = std::atoi(argv[++i]);
        else if (a == "--runs") runs = std::atoi(argv[++i]);
        else if (a == "--tolerance") tolerance = std::atof(argv[++i]);
        else if (a == "--flatness") shapeOptions.flatness = std::atof(argv[++i]);
        else if (a == "--max-depth") shapeOptions.maxDepth = std::atoi(argv[++i]);
        else { std::cerr << "unknown option " << a << "\n"; return 2; }
    }
    if (size < 1 || runs < 1 || !(tolerance > 0)) { std::cerr << "bad arguments\n"; return 2; }

    struct Case {
        std::string name;
        isolab::Result<geom::NurbsSurface> surface;
        rt::ShapePtr primitive;
        double extent;
        rt::Point3 eye;
    };
    std::vector<Case> cases;
    cases.push_back({"sphere", geom::nurbsSphere({0, 0, 0}, 1), std::make_shared<rt::Sphere>(1.0), 1.0, {0.3, -3.2, 1.1}});
    cases.push_back({"torus", geom::nurbsTorus({0, 0, 0}, {0, 0, 1}, 1.0, 0.35), std::make_shared<rt::Torus>(1.0, 0.35), 1.35, {0.4, -3.4, 2.6}});
    nlohmann::json report;
    report["rays_per_run"] = size * size;
    report["runs"] = runs;
    report["threads"] = 1;
    report["flatness"] = shapeOptions.flatness;
    report["max_depth"] = shapeOptions.maxDepth;
    for (Case& c : cases) {
        if (!c.surface) { std::cerr << c.name << ": " << c.surface.errorText() << "\n"; return 1; }
        const auto rays = cameraRays(c.eye, size);
        auto t0 = Clock::now();
        auto nurbs = rt::NurbsShape::create(*c.surface, c.name, shapeOptions);
        if (!nurbs) { std::cerr << nurbs.errorText() << "\n"; return 1; }
        const double nurbsBuild = seconds(t0, Clock::now());
        const Timing primitive = time(*c.primitive, rays, runs);
        const std::uint64_t refinedBefore = rt::NurbsShape::refinements();
        const Timing exact = time(**nurbs, rays, runs);
        const double refinedPerRun = static_cast<double>(rt::NurbsShape::refinements() - refinedBefore) / runs;
        nlohmann::json& j = report[c.name];
        j["primitive"] = {{"rays_per_s", primitive.raysPerSecond}, {"hits", primitive.hits}};
        j["nurbs"] = {{"rays_per_s", exact.raysPerSecond}, {"hits", exact.hits}, {"build_s", nurbsBuild}, {"patches", (*nurbs)->patchCount()},
                      {"leaves", (*nurbs)->leafCount()}, {"refinements_per_run", refinedPerRun},
                      {"ratio_to_primitive", exact.raysPerSecond / primitive.raysPerSecond}};
        if (!withMesh) continue;
        t0 = Clock::now();
        geom::SurfaceTessellationOptions options;
        options.chordalToleranceMm = tolerance * c.extent;
        auto tess = geom::tessellateSurface(*c.surface, options);
        if (!tess) { std::cerr << tess.errorText() << "\n"; return 1; }
        const rt::MeshShape mesh(tess->mesh);
        const double meshBuild = seconds(t0, Clock::now());
        const Timing tessellated = time(mesh, rays, runs);
        j["mesh"] = {{"rays_per_s", tessellated.raysPerSecond}, {"hits", tessellated.hits}, {"build_s", meshBuild},
                     {"triangles", mesh.triangleCount()}, {"chordal_tolerance", options.chordalToleranceMm},
                     {"ratio_to_primitive", tessellated.raysPerSecond / primitive.raysPerSecond}};
        j["nurbs_over_mesh"] = exact.raysPerSecond / tessellated.raysPerSecond;
    }
    std::cout << report.dump(2) << "\n";
    return 0;
}
