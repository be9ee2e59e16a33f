// bench_raytrace_embree: Isolab's triangle BVH (MeshShape over MeshBvh: the binned-SAH tree collapsed
// to 8-wide nodes with AVX2 where the CPU has it, else 4-wide SSE2; leaves of 4-triangle packets,
// watertight float tests, t from Möller–Trumbore in double) against Embree 3 (RTC_BUILD_QUALITY_HIGH, rtcIntersect1/rtcOccluded1)
// on the same isosurface and the same rays, in one process. The surface is the synthetic CT torso
// (isolab-synth) through MC33; the default grid, 500×500×470, gives 2.1M triangles. Per run:
// primary rays from a pinhole camera, one per pixel, then one shadow ray to a point light from each
// hit (any hit: Isolab's MeshShape::occluded, Embree's rtcOccluded1), then one diffuse bounce ray
// from each hit (closest hit, a cosine-weighted direction about the surface normal: incoherent
// rays, the same list for both, made once from Isolab's primary hits); both tracers
// run on the same number of threads with the same dynamic 16×16 tiling. Prints JSON: the medians of
// the runs in Mrays/s for each, the ratio embree/isolab, build seconds, and how many pixels differ
// (hit against miss, or hit distances differing by more than 1e-4 relative; shadow verdicts).
//
//   bench_raytrace_embree [--case 2m|10m] [--dims X Y Z] [--split K] [--width W] [--height H] [--threads N] [--runs N]
//                         [--bvh-width 4|8]
//
// --bvh-width picks Isolab's node width (default: 8 where the CPU runs AVX2, else 4; 8 without AVX2
// runs 4); the JSON's isolab_bvh says which ran, with its node and packet counts. Under load the wall
// ratios move by ±15 %: for a steadier CPU-time ratio per pass, count perf samples per thread (each
// pass runs on its own 2 threads, Isolab's then Embree's; bench/README.md).
//
// --case 2m (default) is the 500×500×470 torso (2.1M triangles); --case 10m the 545×545×512 one with
// every triangle split into 4 at its edge midpoints (10M triangles, the same surface). --split K
// splits each triangle into K² (barycentric grid); --dims and --split after --case override it.
//
// Exit codes: 0 done, 1 a step failed, 2 bad arguments.

#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <iostream>
#include <limits>
#include <string>
#include <thread>
#include <ctime>
#include <vector>

#include <nlohmann/json.hpp>

#include "MeshShape.h"
#include "isolab/synth/Phantom.h"
#include "isolab/volume/MarchingCubes.h"

namespace rt = isolab::raytracer;
using isolab::geom::Point3;
using isolab::geom::Ray;
using isolab::geom::Vector3;
using Clock = std::chrono::steady_clock;

namespace {

constexpr int kTile = 16;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kShadowNear = 1e-3;  // mm: the shadow ray's start past its hit point

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double round3(double v) { return std::round(v * 1000) / 1000; }

int usage(const std::string& message) {
    std::cout << nlohmann::json{{"error", message}}.dump() << '\n';
    return 2;
}

/// Runs body(x, y) for every pixel on @p threads threads, 16×16 tiles handed out dynamically.
void forEachPixel(int width, int height, int threads, const std::function<void(int, int)>& body) {
    const int tilesX = (width + kTile - 1) / kTile, tiles = tilesX * ((height + kTile - 1) / kTile);
    std::atomic<int> next{0};
    auto worker = [&] {
        for (int tile; (tile = next.fetch_add(1)) < tiles;) {
            const int x0 = (tile % tilesX) * kTile, y0 = (tile / tilesX) * kTile;
            for (int y = y0; y < std::min(y0 + kTile, height); ++y)
                for (int x = x0; x < std::min(x0 + kTile, width); ++x) body(x, y);
        }
    };
    std::vector<std::thread> pool;
    for (int i = 0; i < threads; ++i) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
}

struct Camera {
    Point3 eye;
    Vector3 forward, right, up;
    double halfWidth = 0, halfHeight = 0;
    int width = 0, height = 0;
    Vector3 direction(int x, int y) const {
        const double sx = (2 * (x + 0.5) / width - 1) * halfWidth, sy = (1 - 2 * (y + 0.5) / height) * halfHeight;
        return normalized(forward + right * sx + up * sy);
    }
};

/// Per pixel: the primary hit distance (inf: miss), whether the light is blocked, and the diffuse
/// bounce ray's hit distance.
struct Frame {
    std::vector<double> t;
    std::vector<std::uint8_t> shadowed;
    std::vector<double> bounceT;
};

/// One diffuse bounce ray (from a primary hit).
struct BounceRay {
    std::size_t pixel;
    Point3 origin;
    Vector3 direction;
};

/// A hash of @p i and @p salt to [0, 1) (SplitMix64's finaliser).
double unitHash(std::uint64_t i, std::uint64_t salt) {
    std::uint64_t z = i * 0x9e3779b97f4a7c15ULL + salt;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
}

/// A cosine-weighted direction about the unit normal @p n (Malley's method).
Vector3 cosineDirection(const Vector3& n, double u1, double u2) {
    const Vector3 a = std::abs(n.x) < 0.9 ? Vector3{1, 0, 0} : Vector3{0, 1, 0};
    const Vector3 t = normalized(cross(a, n)), b = cross(n, t);
    const double r = std::sqrt(u1), phi = 2 * M_PI * u2;
    return normalized(t * (r * std::cos(phi)) + b * (r * std::sin(phi)) + n * std::sqrt(std::max(0.0, 1 - u1)));
}

/// Each triangle split into k² by the barycentric grid of step 1/k (the same surface, k² as many
/// triangles); new vertices are not shared between triangles.
void splitTriangles(isolab::geom::TriangleMesh& mesh, int k) {
    if (k <= 1) return;
    std::vector<std::array<float, 3>> positions;
    std::vector<std::array<std::uint32_t, 3>> triangles;
    positions.reserve(mesh.triangles.size() * static_cast<std::size_t>((k + 1) * (k + 2) / 2));
    triangles.reserve(mesh.triangles.size() * static_cast<std::size_t>(k * k));
    for (const auto& tri : mesh.triangles) {
        const auto base = static_cast<std::uint32_t>(positions.size());
        const auto& a = mesh.positions[tri[0]];
        const auto& b = mesh.positions[tri[1]];
        const auto& c = mesh.positions[tri[2]];
        // Vertex (i, j): a + (b − a) i / k + (c − a) j / k, i + j <= k, row by row in j.
        auto index = [&](int i, int j) { return base + static_cast<std::uint32_t>(j * (k + 1) - j * (j - 1) / 2 + i); };
        for (int j = 0; j <= k; ++j)
            for (int i = 0; i + j <= k; ++i) {
                std::array<float, 3> p{};
                for (std::size_t d = 0; d < 3; ++d)
                    p[d] = static_cast<float>(a[d] + (static_cast<double>(b[d]) - a[d]) * i / k + (static_cast<double>(c[d]) - a[d]) * j / k);
                positions.push_back(p);
            }
        for (int j = 0; j < k; ++j)
            for (int i = 0; i + j < k; ++i) {
                triangles.push_back({index(i, j), index(i + 1, j), index(i, j + 1)});
                if (i + j + 1 < k) triangles.push_back({index(i + 1, j), index(i + 1, j + 1), index(i, j + 1)});
            }
    }
    mesh.positions = std::move(positions);
    mesh.triangles = std::move(triangles);
    mesh.normals.clear();
    mesh.cornerNormals.clear();
    mesh.colours.clear();
}

/// The process's CPU seconds (all threads): unlike wall time, not inflated when other programs on a
/// shared machine take the cores.
double cpuSeconds() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Timing {
    double primarySeconds = 0, shadowSeconds = 0, bounceSeconds = 0;
    double primaryCpu = 0, shadowCpu = 0, bounceCpu = 0;
    std::uint64_t primaryRays = 0, shadowRays = 0, bounceRays = 0;
};

/// The rates of the runs of one tracer, Mrays/s per pass.
struct Rates {
    std::vector<double> primary, shadow, bounce, all, cpu;
    static double mrays(std::uint64_t rays, double seconds) { return seconds > 0 ? static_cast<double>(rays) / seconds * 1e-6 : 0.0; }
    void add(const Timing& t) {
        primary.push_back(mrays(t.primaryRays, t.primarySeconds));
        shadow.push_back(mrays(t.shadowRays, t.shadowSeconds));
        bounce.push_back(mrays(t.bounceRays, t.bounceSeconds));
        const std::uint64_t rays = t.primaryRays + t.shadowRays + t.bounceRays;
        all.push_back(mrays(rays, t.primarySeconds + t.shadowSeconds + t.bounceSeconds));
        cpu.push_back(mrays(rays, t.primaryCpu + t.shadowCpu + t.bounceCpu));
    }
    nlohmann::json json() const {
        return {{"primary", round3(median(primary))}, {"shadow", round3(median(shadow))}, {"bounce", round3(median(bounce))}, {"all", round3(median(all))}};
    }
    static nlohmann::json ratio(const Rates& a, const Rates& b) {
        auto r = [](const std::vector<double>& x, const std::vector<double>& y) { return round3(median(x) / median(y)); };
        return {{"primary", r(a.primary, b.primary)}, {"shadow", r(a.shadow, b.shadow)}, {"bounce", r(a.bounce, b.bounce)}, {"all", r(a.all, b.all)}};
    }
};

}  // namespace

int main(int argc, char** argv) {
    int dims[3] = {500, 500, 470}, width = 1024, height = 768, threads = 2, runs = 3, split = 1, bvhWidth = 0;
    std::string caseName = "2m";
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--case") {
            if (i + 1 >= argc) return usage("missing value after --case");
            caseName = argv[++i];
            if (caseName == "2m") {
                dims[0] = 500, dims[1] = 500, dims[2] = 470, split = 1;
            } else if (caseName == "10m") {
                dims[0] = 545, dims[1] = 545, dims[2] = 512, split = 2;
            } else {
                return usage("--case must be 2m or 10m");
            }
            continue;
        }
        const int values = arg == "--dims" ? 3 : 1;
        if (i + values >= argc) return usage("missing value after " + arg);
        int number[3] = {0, 0, 0};
        for (int k = 0; k < values; ++k) {
            try {
                number[k] = std::stoi(argv[++i]);
            } catch (const std::exception&) {
                return usage(std::string("not a number: ") + argv[i]);
            }
            if (number[k] <= 0) return usage(arg + " must be > 0");
        }
        if (arg == "--dims") std::copy(number, number + 3, dims);
        else if (arg == "--width") width = number[0];
        else if (arg == "--height") height = number[0];
        else if (arg == "--threads") threads = number[0];
        else if (arg == "--runs") runs = number[0];
        else if (arg == "--split") split = number[0];
        else if (arg == "--bvh-width") bvhWidth = number[0];
        else return usage("unknown option " + arg + " (--case, --dims, --split, --width, --height, --threads, --runs, --bvh-width)");
    }

    // The isosurface.
    isolab::synth::PhantomOptions phantomOptions;
    phantomOptions.dims = {dims[0], dims[1], dims[2]};
    auto phantom = isolab::synth::ctTorso(phantomOptions);
    if (!phantom) {
        std::cout << nlohmann::json{{"error", "phantom: " + phantom.errorText()}}.dump() << '\n';
        return 1;
    }
    isolab::volume::IsoOptions isoOptions;
    isoOptions.level = phantom->suggestedLevel;
    isoOptions.threads = threads;
    isoOptions.normals = false;
    auto mesh = isolab::volume::extractIsosurface(phantom->volume, isoOptions);
    if (!mesh) {
        std::cout << nlohmann::json{{"error", "isosurface: " + mesh.errorText()}}.dump() << '\n';
        return 1;
    }
    splitTriangles(*mesh, split);
    const std::size_t triangleCount = mesh->triangleCount();

    // Isolab's BVH.
    auto t0 = Clock::now();
    if (bvhWidth != 0 && bvhWidth != 4 && bvhWidth != 8) return usage("--bvh-width must be 4 or 8");
    const rt::MeshShape shape(*mesh, bvhWidth);
    const double isolabBuild = std::chrono::duration<double>(Clock::now() - t0).count();

    // Embree's, from the same vertices and triangles.
    RTCDevice device = rtcNewDevice(("threads=" + std::to_string(threads)).c_str());
    if (!device) {
        std::cout << nlohmann::json{{"error", "rtcNewDevice failed"}}.dump() << '\n';
        return 1;
    }
    t0 = Clock::now();
    RTCScene scene = rtcNewScene(device);
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_HIGH);
    auto* vertices = static_cast<float*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh->vertexCount()));
    auto* indices = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), triangleCount));
    for (std::size_t v = 0; v < mesh->vertexCount(); ++v)
        for (int k = 0; k < 3; ++k) vertices[3 * v + k] = mesh->positions[v][static_cast<std::size_t>(k)];
    for (std::size_t f = 0; f < triangleCount; ++f)
        for (int k = 0; k < 3; ++k) indices[3 * f + k] = mesh->triangles[f][static_cast<std::size_t>(k)];
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene, geometry);
    rtcReleaseGeometry(geometry);
    rtcCommitScene(scene);
    const double embreeBuild = std::chrono::duration<double>(Clock::now() - t0).count();
    if (rtcGetDeviceError(device) != RTC_ERROR_NONE) {
        std::cout << nlohmann::json{{"error", "embree scene build failed"}}.dump() << '\n';
        return 1;
    }

    // A camera in front of the torso (anterior, −y in LPS), looking at the centre of its bounds; the
    // light above and to the side of the camera.
    const rt::Aabb bounds = shape.bounds();
    const Point3 centre = bounds.centre();
    const Vector3 size = bounds.max - bounds.min;
    const double extent = std::max({size.x, size.y, size.z});
    Camera camera;
    camera.width = width;
    camera.height = height;
    camera.eye = centre + Vector3{0.25 * extent, -1.4 * extent, 0.2 * extent};
    camera.forward = normalized(centre - camera.eye);
    camera.right = normalized(cross(camera.forward, Vector3{0, 0, 1}));
    camera.up = cross(camera.right, camera.forward);
    camera.halfWidth = std::tan(0.5 * 40 * M_PI / 180);
    camera.halfHeight = camera.halfWidth * height / width;
    const Point3 light = centre + Vector3{-0.8 * extent, -1.2 * extent, 1.0 * extent};

    const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    auto index = [&](int x, int y) { return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x); };
    auto shadowRay = [&](int x, int y, double t, Point3& origin, Vector3& direction, double& distance) {
        origin = camera.eye + camera.direction(x, y) * t;
        const Vector3 toLight = light - origin;
        distance = length(toLight);
        direction = toLight / distance;
    };

    // The diffuse bounce rays, made once from Isolab's primary hits (their normals) so both tracers
    // trace the same rays: one per hit pixel, about the normal on the camera's side.
    std::vector<BounceRay> bounces;
    std::vector<std::int64_t> bounceOf(pixels, -1);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const Vector3 d = camera.direction(x, y);
            const auto hit = shape.intersectFirst(Ray{camera.eye, d}, 0);
            if (!hit) continue;
            Vector3 n = normalized(hit->normal.toVector());
            if (dot(n, d) > 0) n = -n;
            const std::size_t i = index(x, y);
            bounceOf[i] = static_cast<std::int64_t>(bounces.size());
            bounces.push_back({i, camera.eye + d * hit->t, cosineDirection(n, unitHash(i, 1), unitHash(i, 2))});
        }

    // One run of a tracer: the primary pass (firstHit(x, y): the camera ray's t, or kInf), the
    // shadow pass (occluded(origin, direction, distance)) and the bounce pass (closest(origin,
    // direction): t or kInf), timed apart.
    auto runTracer = [&](Frame& frame, Timing& timing, const auto& firstHit, const auto& occluded, const auto& closest) {
        frame.t.assign(pixels, kInf);
        frame.shadowed.assign(pixels, 0);
        frame.bounceT.assign(pixels, kInf);
        auto start = Clock::now();
        double cpu = cpuSeconds();
        forEachPixel(width, height, threads, [&](int x, int y) { frame.t[index(x, y)] = firstHit(x, y); });
        timing.primarySeconds = std::chrono::duration<double>(Clock::now() - start).count();
        timing.primaryCpu = cpuSeconds() - cpu;
        timing.primaryRays = pixels;
        std::atomic<std::uint64_t> shadowRays{0};
        start = Clock::now();
        cpu = cpuSeconds();
        forEachPixel(width, height, threads, [&](int x, int y) {
            const double t = frame.t[index(x, y)];
            if (!(t < kInf)) return;
            Point3 origin;
            Vector3 direction;
            double distance = 0;
            shadowRay(x, y, t, origin, direction, distance);
            frame.shadowed[index(x, y)] = occluded(origin, direction, distance);
            shadowRays.fetch_add(1, std::memory_order_relaxed);
        });
        timing.shadowSeconds = std::chrono::duration<double>(Clock::now() - start).count();
        timing.shadowCpu = cpuSeconds() - cpu;
        timing.shadowRays = shadowRays.load();
        start = Clock::now();
        cpu = cpuSeconds();
        forEachPixel(width, height, threads, [&](int x, int y) {
            const std::size_t i = index(x, y);
            if (bounceOf[i] < 0) return;
            const BounceRay& b = bounces[static_cast<std::size_t>(bounceOf[i])];
            frame.bounceT[i] = closest(b.origin, b.direction);
        });
        timing.bounceSeconds = std::chrono::duration<double>(Clock::now() - start).count();
        timing.bounceCpu = cpuSeconds() - cpu;
        timing.bounceRays = bounces.size();
    };
    auto runIsolab = [&](Frame& frame, Timing& timing) {
        runTracer(
            frame, timing,
            [&](int x, int y) {
                const auto hit = shape.intersectFirst(Ray{camera.eye, camera.direction(x, y)}, 0);
                return hit ? hit->t : kInf;
            },
            [&](const Point3& origin, const Vector3& direction, double distance) {
                return shape.occluded(Ray{origin, direction, distance}, kShadowNear);
            },
            [&](const Point3& origin, const Vector3& direction) {
                const auto hit = shape.intersectFirst(Ray{origin, direction}, kShadowNear);
                return hit ? hit->t : kInf;
            });
    };
    // Embree's closest hit beyond tNear: t, or kInf.
    auto embreeClosest = [&](const Point3& origin, const Vector3& d, double tNear) {
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        RTCRayHit rh{};
        rh.ray.org_x = static_cast<float>(origin.x);
        rh.ray.org_y = static_cast<float>(origin.y);
        rh.ray.org_z = static_cast<float>(origin.z);
        rh.ray.dir_x = static_cast<float>(d.x);
        rh.ray.dir_y = static_cast<float>(d.y);
        rh.ray.dir_z = static_cast<float>(d.z);
        rh.ray.tnear = static_cast<float>(tNear);
        rh.ray.tfar = std::numeric_limits<float>::infinity();
        rh.ray.mask = 0xFFFFFFFFu;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(scene, &context, &rh);
        return rh.hit.geomID != RTC_INVALID_GEOMETRY_ID ? static_cast<double>(rh.ray.tfar) : kInf;
    };
    auto runEmbree = [&](Frame& frame, Timing& timing) {
        runTracer(
            frame, timing,
            [&](int x, int y) { return embreeClosest(camera.eye, camera.direction(x, y), 0); },
            [&](const Point3& origin, const Vector3& direction, double distance) {
                RTCIntersectContext context;
                rtcInitIntersectContext(&context);
                RTCRay ray{};
                ray.org_x = static_cast<float>(origin.x);
                ray.org_y = static_cast<float>(origin.y);
                ray.org_z = static_cast<float>(origin.z);
                ray.dir_x = static_cast<float>(direction.x);
                ray.dir_y = static_cast<float>(direction.y);
                ray.dir_z = static_cast<float>(direction.z);
                ray.tnear = static_cast<float>(kShadowNear);
                ray.tfar = static_cast<float>(distance);
                ray.mask = 0xFFFFFFFFu;
                rtcOccluded1(scene, &context, &ray);
                return ray.tfar < 0;  // set to −inf when occluded
            },
            [&](const Point3& origin, const Vector3& direction) { return embreeClosest(origin, direction, kShadowNear); });
    };

    // Alternate the tracers run by run, so load on a shared machine falls on both alike.
    Frame isolabFrame, embreeFrame;
    Rates isoRates, embRates;
    Timing isoTiming, embTiming;
    for (int r = 0; r < runs; ++r) {
        runIsolab(isolabFrame, isoTiming);
        runEmbree(embreeFrame, embTiming);
        isoRates.add(isoTiming);
        embRates.add(embTiming);
    }

    // Agreement: hit against miss, or hit distances more than 1e-4 apart relative; shadow verdicts
    // compared where both hit at the same distance.
    std::size_t hits = 0, hitMismatch = 0, distanceMismatch = 0, shadowCompared = 0, shadowMismatch = 0;
    for (std::size_t i = 0; i < pixels; ++i) {
        const double a = isolabFrame.t[i], b = embreeFrame.t[i];
        const bool ha = a < kInf, hb = b < kInf;
        hits += ha;
        if (ha != hb) {
            ++hitMismatch;
            continue;
        }
        if (!ha) continue;
        if (std::abs(a - b) > 1e-4 * std::max(a, b)) {
            ++distanceMismatch;
            continue;
        }
        ++shadowCompared;
        shadowMismatch += isolabFrame.shadowed[i] != embreeFrame.shadowed[i];
    }
    std::size_t bounceHitMismatch = 0, bounceDistanceMismatch = 0;
    for (const BounceRay& bounce : bounces) {
        const double a = isolabFrame.bounceT[bounce.pixel], b = embreeFrame.bounceT[bounce.pixel];
        if ((a < kInf) != (b < kInf)) ++bounceHitMismatch;
        else if (a < kInf && std::abs(a - b) > 1e-4 * std::max(a, b)) ++bounceDistanceMismatch;
    }
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);

    const nlohmann::json report{
        {"bench", "raytrace_embree"},
        {"peer", std::string("Embree ") + RTC_VERSION_STRING + " (RTC_BUILD_QUALITY_HIGH, rtcIntersect1 / rtcOccluded1)"},
        {"case", caseName},
        {"surface", split > 1 ? "ctTorso phantom through MC33 at its suggested level, each triangle split into " +
                                    std::to_string(split * split)
                              : std::string("ctTorso phantom through MC33 at its suggested level")},
        {"dims", {dims[0], dims[1], dims[2]}},
        {"triangles", triangleCount},
        {"width", width},
        {"height", height},
        {"threads", threads},
        {"runs", runs},
        {"primary_rays", pixels},
        {"shadow_rays", isoTiming.shadowRays},
        {"bounce_rays", isoTiming.bounceRays},
        {"isolab_bvh",
         {{"width", shape.bvh().width()},
          {"nodes", shape.bvh().nodeCount()},
          {"packets", shape.bvh().packetCount()},
          {"triangles_per_packet", round3(static_cast<double>(triangleCount) / static_cast<double>(std::max<std::size_t>(1, shape.bvh().packetCount())))}}},
        {"build_seconds", {{"isolab", round3(isolabBuild)}, {"embree", round3(embreeBuild)}, {"ratio_isolab_over_embree", round3(isolabBuild / embreeBuild)}}},
        {"mrays_per_s_median", {{"isolab", isoRates.json()}, {"embree", embRates.json()}}},
        {"ratio_embree_over_isolab", Rates::ratio(embRates, isoRates)},
        {"mrays_per_cpu_s_median", {{"isolab", round3(median(isoRates.cpu))}, {"embree", round3(median(embRates.cpu))}}},
        {"cpu_ratio_embree_over_isolab", round3(median(embRates.cpu) / median(isoRates.cpu))},
        {"agreement",
         {{"pixels", pixels},
          {"isolab_hits", hits},
          {"hit_vs_miss", hitMismatch},
          {"distance_over_1e-4_relative", distanceMismatch},
          {"shadow_compared", shadowCompared},
          {"shadow_differs", shadowMismatch},
          {"bounce_hit_vs_miss", bounceHitMismatch},
          {"bounce_distance_over_1e-4_relative", bounceDistanceMismatch}}},
        {"timing", "wall seconds of each pass, rays over seconds; median of the runs, the tracers alternating; all: "
                   "the three passes together; build seconds apart (not in any rate); mrays_per_cpu_s: over the "
                   "process's CPU seconds (both threads), less sensitive to other load"}};
    std::cout << report.dump(2) << '\n';

    return 0;
}
