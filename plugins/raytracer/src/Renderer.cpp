// Whitted ray tracing, the scene's object BVH and tiled multi-threaded rendering (see Renderer.h).
#include "Renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <numbers>
#include <thread>

namespace isolab::raytracer {

void RenderScene::add(ShapePtr shape, std::shared_ptr<const Material> material) {
    const Material* m = keep(std::move(material));
    m_objects.push_back({std::move(shape), m});  // null: the default material, resolved in trace()
}

const Material* RenderScene::keep(std::shared_ptr<const Material> material) {
    if (!material) return nullptr;
    m_materials.push_back(std::move(material));
    return m_materials.back().get();
}

void RenderScene::prepare() {
    std::vector<Aabb> boxes;
    m_bounded.clear();
    m_unbounded.clear();
    for (std::uint32_t i = 0; i < m_objects.size(); ++i) {
        const Aabb b = m_objects[i].shape->bounds();
        if (b.empty()) continue;
        if (b.finite()) {
            boxes.push_back(b);
            m_bounded.push_back(i);
        } else {
            m_unbounded.push_back(i);
        }
    }
    m_bvh.build(boxes, 2);
}

std::optional<Crossing> RenderScene::intersect(const Ray& ray, double tMin) const {
    std::optional<Crossing> best;
    Ray r = ray;
    const Object* bestObject = nullptr;
    auto test = [&](std::uint32_t objectIndex) {
        const Object& o = m_objects[objectIndex];
        if (auto c = o.shape->intersectFirst(r, tMin)) {
            r.tMax = c->t;
            best = c;
            bestObject = &o;
        }
    };
    for (std::uint32_t i : m_unbounded) test(i);
    double tMax = r.tMax;
    m_bvh.traverse(ray, tMin, tMax, [&](std::uint32_t p, double& tFar) {
        r.tMax = tFar;
        test(m_bounded[p]);
        tFar = r.tMax;
        return true;
    });
    if (best && !best->material) best->material = bestObject->material;
    return best;
}

bool RenderScene::occluded(const Ray& ray, double tMin) const {
    for (std::uint32_t i : m_unbounded)
        if (m_objects[i].shape->intersectFirst(ray, tMin)) return true;
    bool hit = false;
    double tMax = ray.tMax;
    m_bvh.traverse(ray, tMin, tMax, [&](std::uint32_t p, double&) {
        hit = m_objects[m_bounded[p]].shape->intersectFirst(ray, tMin).has_value();
        return !hit;
    });
    return hit;
}

Rgb RenderScene::shadowTransmittance(const Ray& ray, double tMin) const {
    Rgb light{1, 1, 1};
    // Any hit for opaque surfaces; a transmitting first crossing lets the light through, filtered by
    // every crossing of that object along the segment (their order does not matter).
    auto pass = [&](const Object& o) {
        const auto first = o.shape->intersectFirst(ray, tMin);
        if (!first) return true;
        const Material* m = first->material ? first->material : o.material;
        if (!m) m = &defaultMaterial;
        if (m->transmit <= 0) return false;
        ScratchCrossings scratch;
        std::vector<Crossing>& crossings = *scratch;
        o.shape->intersectAll(ray, tMin, crossings);
        for (const Crossing& c : crossings) {
            const Material* cm = c.material ? c.material : o.material;
            if (!cm) cm = &defaultMaterial;
            if (cm->transmit <= 0) return false;
            light = light * cm->transmittance();
        }
        return light.r > 0 || light.g > 0 || light.b > 0;
    };
    for (std::uint32_t i : m_unbounded)
        if (!pass(m_objects[i])) return {};
    bool blocked = false;
    double tMax = ray.tMax;
    m_bvh.traverse(ray, tMin, tMax, [&](std::uint32_t p, double&) {
        blocked = !pass(m_objects[m_bounded[p]]);
        return !blocked;
    });
    return blocked ? Rgb{} : light;
}

Ray primaryRay(const Camera& camera, int width, int height, double px, double py) {
    const Vector3 forward = normalized(camera.lookAt - camera.location);
    // POV-Ray's convention: +x to the right, +y up, looking along +z (a left-handed screen frame).
    const Vector3 right = normalized(cross(camera.up, forward));
    const Vector3 up = cross(forward, right);
    const double halfWidth = std::tan(0.5 * camera.angleDegrees * std::numbers::pi / 180);
    const double halfHeight = halfWidth * height / width;
    const double sx = (2 * px / width - 1) * halfWidth;
    const double sy = (1 - 2 * py / height) * halfHeight;
    return {camera.location, normalized(forward + right * sx + up * sy)};
}

namespace {

double epsilonAt(const Point3& p) { return 1e-7 * std::max({1.0, std::abs(p.x), std::abs(p.y), std::abs(p.z)}); }

Vector3 reflect(const Vector3& d, const Vector3& n) { return d - n * (2 * dot(d, n)); }

}  // namespace

Rgb trace(const RenderScene& scene, const Ray& ray, int depth, std::uint64_t& rays) {
    ++rays;
    const auto hit = scene.intersect(ray, 0);
    if (!hit) return scene.background;
    const Material& m = hit->material ? *hit->material : scene.defaultMaterial;
    const Point3 p = ray.at(hit->t);
    const double eps = epsilonAt(p);
    const Vector3 d = normalized(ray.direction);
    const Vector3 outward = hit->normal.toVector();
    const Vector3 n = dot(outward, d) > 0 ? -outward : outward;  // face the viewer (hit from inside)

    Rgb local = m.colour * scene.ambientLight * m.ambient;
    for (const PointLight& light : scene.lights) {
        const Vector3 toLight = light.position - p;
        const double distance = length(toLight);
        const Vector3 l = toLight / distance;
        const double nl = dot(n, l);
        if (nl <= 0) continue;
        ++rays;
        Ray shadow{p, l, distance};
        const Rgb arriving = light.colour * scene.shadowTransmittance(shadow, eps);
        if (arriving.r <= 0 && arriving.g <= 0 && arriving.b <= 0) continue;
        local += m.colour * arriving * (m.diffuse * nl);
        if (m.phong > 0) {
            const double rv = dot(reflect(-l, n), -d);  // Phong: the light's mirror direction vs the eye
            if (rv > 0) local += arriving * (m.phong * std::pow(rv, m.phongSize));
        }
    }
    Rgb result = local * (1 - m.transmit);
    if (depth >= scene.maxTraceLevel) return result;
    if (m.reflection > 0) result += trace(scene, {p + n * eps, reflect(d, n)}, depth + 1, rays) * m.reflection;
    if (m.transmit > 0) {
        const Rgb transmittance = m.transmittance();
        // Snell (course notes 1.1): η = η₁/η₂, entering when the ray opposes the outward normal.
        const bool entering = dot(outward, d) < 0;
        const double eta = entering ? 1 / m.ior : m.ior;
        const double cosI = -dot(n, d);
        const double k = 1 - eta * eta * (1 - cosI * cosI);
        if (k < 0) {  // total internal reflection: the transmitted energy is reflected
            result += trace(scene, {p + n * eps, reflect(d, n)}, depth + 1, rays) * transmittance;
        } else {
            const Vector3 t = d * eta + n * (eta * cosI - std::sqrt(k));
            result += trace(scene, {p - n * eps, normalized(t)}, depth + 1, rays) * transmittance;
        }
    }
    return result;
}

std::uint8_t linearToSrgb8(double v) {
    v = std::clamp(v, 0.0, 1.0);
    const double s = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
    return static_cast<std::uint8_t>(std::lround(s * 255));
}

namespace {

/// SplitMix64 (Steele et al. 2014): a deterministic per-pixel jitter stream.
struct SplitMix {
    std::uint64_t state;
    double next() {
        std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        z ^= z >> 31;
        return static_cast<double>(z >> 11) * 0x1.0p-53;
    }
};

constexpr int kTile = 16;

}  // namespace

Image render(const RenderScene& scene, const RenderOptions& options, RenderStats& stats) {
    const auto start = std::chrono::steady_clock::now();
    Image image;
    image.width = options.width;
    image.height = options.height;
    image.pixels.assign(static_cast<std::size_t>(options.width) * static_cast<std::size_t>(options.height), {});
    const int tilesX = (options.width + kTile - 1) / kTile, tilesY = (options.height + kTile - 1) / kTile;
    const int tiles = tilesX * tilesY;
    const int n = std::max(1, options.samplesPerAxis);
    std::atomic<int> nextTile{0}, doneTiles{0};
    std::atomic<bool> cancel{false};
    std::atomic<std::uint64_t> totalRays{0};
    std::mutex doneMutex;
    std::condition_variable doneSignal;  // wakes the progress loop at once when the last tile ends
    std::mutex tileMutex;                // serialises options.onTile

    auto worker = [&] {
        std::uint64_t rays = 0;
        for (int tile; !cancel.load(std::memory_order_relaxed) && (tile = nextTile.fetch_add(1)) < tiles;) {
            const int x0 = (tile % tilesX) * kTile, y0 = (tile / tilesX) * kTile;
            for (int y = y0; y < std::min(y0 + kTile, options.height); ++y)
                for (int x = x0; x < std::min(x0 + kTile, options.width); ++x) {
                    Rgb sum;
                    if (n == 1) {
                        sum = trace(scene, primaryRay(scene.camera, options.width, options.height, x + 0.5, y + 0.5), 1, rays);
                    } else {
                        // Stratified: one jittered sample in each of the N×N sub-squares.
                        SplitMix rng{(static_cast<std::uint64_t>(y) << 32) ^ static_cast<std::uint64_t>(x)};
                        for (int sy = 0; sy < n; ++sy)
                            for (int sx = 0; sx < n; ++sx) {
                                const double px = x + (sx + rng.next()) / n, py = y + (sy + rng.next()) / n;
                                sum += trace(scene, primaryRay(scene.camera, options.width, options.height, px, py), 1, rays);
                            }
                        sum = sum * (1.0 / (n * n));
                    }
                    image.pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(options.width) + static_cast<std::size_t>(x)] = sum;
                }
            if (options.onTile) {
                const std::lock_guard lock(tileMutex);
                options.onTile(image, x0, y0, std::min(x0 + kTile, options.width), std::min(y0 + kTile, options.height));
            }
            if (doneTiles.fetch_add(1) + 1 == tiles) {
                const std::lock_guard lock(doneMutex);
                doneSignal.notify_all();
            }
        }
        totalRays.fetch_add(rays);
    };

    const unsigned hardware = std::max(1u, std::thread::hardware_concurrency());
    const int threadCount = std::clamp(options.threads > 0 ? options.threads : static_cast<int>(hardware), 1, std::max(1, tiles));
    std::vector<std::thread> threads;
    for (int i = 0; i < threadCount; ++i) threads.emplace_back(worker);
    while (doneTiles.load() < tiles && !cancel.load()) {
        if (options.progress && !options.progress(static_cast<double>(doneTiles.load()) / tiles)) cancel.store(true);
        std::unique_lock lock(doneMutex);
        doneSignal.wait_for(lock, std::chrono::milliseconds(20), [&] { return doneTiles.load() >= tiles; });
        if (nextTile.load() >= tiles && doneTiles.load() >= tiles) break;
    }
    for (auto& t : threads) t.join();
    if (options.progress && !cancel.load()) options.progress(1.0);
    stats.rays = totalRays.load();
    stats.cancelled = cancel.load();
    stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return image;
}

}  // namespace isolab::raytracer
