// bench_raytrace_embree: Isolab's triangle BVH (MeshShape: binned SAH, front-to-back traversal,
// SSE2 two-child slab tests on float boxes, Möller–Trumbore in double) against Embree 3 (RTC_BUILD_QUALITY_HIGH, rtcIntersect1/rtcOccluded1)
// on the same isosurface and the same rays, in one process. The surface is the synthetic CT torso
// (isolab-synth) through MC33; the default grid, 500×500×470, gives 2.1M triangles. Per run:
// primary rays from a pinhole camera, one per pixel, then one shadow ray to a point light from each
// hit (any hit: Isolab's MeshShape::occluded, Embree's rtcOccluded1); both tracers
// run on the same number of threads with the same dynamic 16×16 tiling. Prints JSON: the medians of
// the runs in Mrays/s for each, the ratio embree/isolab, build seconds, and how many pixels differ
// (hit against miss, or hit distances differing by more than 1e-4 relative; shadow verdicts).
//
//   bench_raytrace_embree [--dims X Y Z] [--width W] [--height H] [--threads N] [--runs N]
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

/// Per pixel: the primary hit distance (inf: miss) and whether the light is blocked.
struct Frame {
    std::vector<double> t;
    std::vector<std::uint8_t> shadowed;
};

/// The process's CPU seconds (all threads): unlike wall time, not inflated when other programs on a
/// shared machine take the cores.
double cpuSeconds() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Timing {
    double primarySeconds = 0, shadowSeconds = 0;
    double primaryCpu = 0, shadowCpu = 0;
    std::uint64_t primaryRays = 0, shadowRays = 0;
};

}  // namespace

int main(int argc, char** argv) {
    int dims[3] = {500, 500, 470}, width = 1024, height = 768, threads = 2, runs = 3;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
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
        else return usage("unknown option " + arg + " (--dims, --width, --height, --threads, --runs)");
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
    const std::size_t triangleCount = mesh->triangleCount();

    // Isolab's BVH.
    auto t0 = Clock::now();
    const rt::MeshShape shape(*mesh);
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

    // One run of a tracer: the primary pass (firstHit(x, y): the camera ray's t, or kInf), then the
    // shadow pass (occluded(origin, direction, distance)), timed apart.
    auto runTracer = [&](Frame& frame, Timing& timing, const auto& firstHit, const auto& occluded) {
        frame.t.assign(pixels, kInf);
        frame.shadowed.assign(pixels, 0);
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
            });
    };
    auto runEmbree = [&](Frame& frame, Timing& timing) {
        runTracer(
            frame, timing,
            [&](int x, int y) {
                const Vector3 d = camera.direction(x, y);
                RTCIntersectContext context;
                rtcInitIntersectContext(&context);
                RTCRayHit rh{};
                rh.ray.org_x = static_cast<float>(camera.eye.x);
                rh.ray.org_y = static_cast<float>(camera.eye.y);
                rh.ray.org_z = static_cast<float>(camera.eye.z);
                rh.ray.dir_x = static_cast<float>(d.x);
                rh.ray.dir_y = static_cast<float>(d.y);
                rh.ray.dir_z = static_cast<float>(d.z);
                rh.ray.tnear = 0;
                rh.ray.tfar = std::numeric_limits<float>::infinity();
                rh.ray.mask = 0xFFFFFFFFu;
                rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                rtcIntersect1(scene, &context, &rh);
                return rh.hit.geomID != RTC_INVALID_GEOMETRY_ID ? static_cast<double>(rh.ray.tfar) : kInf;
            },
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
            });
    };

    // Alternate the tracers run by run, so load on a shared machine falls on both alike.
    Frame isolabFrame, embreeFrame;
    std::vector<double> isoPrimary, isoShadow, isoAll, embPrimary, embShadow, embAll, isoCpu, embCpu;
    Timing isoTiming, embTiming;
    for (int r = 0; r < runs; ++r) {
        runIsolab(isolabFrame, isoTiming);
        runEmbree(embreeFrame, embTiming);
        auto mrays = [](std::uint64_t rays, double seconds) { return seconds > 0 ? static_cast<double>(rays) / seconds * 1e-6 : 0.0; };
        isoPrimary.push_back(mrays(isoTiming.primaryRays, isoTiming.primarySeconds));
        isoShadow.push_back(mrays(isoTiming.shadowRays, isoTiming.shadowSeconds));
        isoAll.push_back(mrays(isoTiming.primaryRays + isoTiming.shadowRays, isoTiming.primarySeconds + isoTiming.shadowSeconds));
        embPrimary.push_back(mrays(embTiming.primaryRays, embTiming.primarySeconds));
        embShadow.push_back(mrays(embTiming.shadowRays, embTiming.shadowSeconds));
        embAll.push_back(mrays(embTiming.primaryRays + embTiming.shadowRays, embTiming.primarySeconds + embTiming.shadowSeconds));
        isoCpu.push_back(mrays(isoTiming.primaryRays + isoTiming.shadowRays, isoTiming.primaryCpu + isoTiming.shadowCpu));
        embCpu.push_back(mrays(embTiming.primaryRays + embTiming.shadowRays, embTiming.primaryCpu + embTiming.shadowCpu));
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
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);

    const double isoMedian = median(isoAll), embMedian = median(embAll);
    const nlohmann::json report{
        {"bench", "raytrace_embree"},
        {"peer", std::string("Embree ") + RTC_VERSION_STRING + " (RTC_BUILD_QUALITY_HIGH, rtcIntersect1 / rtcOccluded1)"},
        {"surface", "ctTorso phantom through MC33 at its suggested level"},
        {"dims", {dims[0], dims[1], dims[2]}},
        {"triangles", triangleCount},
        {"width", width},
        {"height", height},
        {"threads", threads},
        {"runs", runs},
        {"primary_rays", pixels},
        {"shadow_rays", isoTiming.shadowRays},
        {"build_seconds", {{"isolab", round3(isolabBuild)}, {"embree", round3(embreeBuild)}}},
        {"mrays_per_s_median",
         {{"isolab", {{"primary", round3(median(isoPrimary))}, {"shadow", round3(median(isoShadow))}, {"all", round3(isoMedian)}}},
          {"embree", {{"primary", round3(median(embPrimary))}, {"shadow", round3(median(embShadow))}, {"all", round3(embMedian)}}}}},
        {"ratio_embree_over_isolab",
         {{"primary", round3(median(embPrimary) / median(isoPrimary))},
          {"shadow", round3(median(embShadow) / median(isoShadow))},
          {"all", round3(embMedian / isoMedian)}}},
        {"mrays_per_cpu_s_median", {{"isolab", round3(median(isoCpu))}, {"embree", round3(median(embCpu))}}},
        {"cpu_ratio_embree_over_isolab", round3(median(embCpu) / median(isoCpu))},
        {"agreement",
         {{"pixels", pixels},
          {"isolab_hits", hits},
          {"hit_vs_miss", hitMismatch},
          {"distance_over_1e-4_relative", distanceMismatch},
          {"shadow_compared", shadowCompared},
          {"shadow_differs", shadowMismatch}}},
        {"timing", "wall seconds of each pass, rays over seconds; median of the runs, the tracers alternating; "
                   "mrays_per_cpu_s: over the process's CPU seconds (both threads), less sensitive to other load"}};
    std::cout << report.dump(2) << '\n';
    return 0;
}
