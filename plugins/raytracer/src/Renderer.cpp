// Whitted ray tracing, the scene's object BVH and tiled multi-threaded rendering (oneTBB through
// geom::parallelFor; see Renderer.h).
#include "Renderer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <numbers>
#include <optional>
#include <thread>

#include "isolab/geom/Parallel.h"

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

Aabb RenderScene::boundedExtent() const {
    Aabb all;
    for (const auto& o : m_objects)
        if (const Aabb b = o.shape->bounds(); !b.empty() && b.finite()) all.extend(b);
    return all;
}

void RenderScene::prepare() {
    std::vector<const Material*> materials;
    for (Object& o : m_objects) {
        materials.clear();
        o.shape->collectMaterials(materials);
        materials.push_back(o.material ? o.material : &defaultMaterial);  // where a crossing has none
        o.opaque = std::all_of(materials.begin(), materials.end(), [](const Material* m) { return m->transmit <= 0; });
    }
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
    m_bvh.build(boxes, 1, false);  // an object costs far more than a box test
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
        if (m_objects[i].shape->occluded(ray, tMin)) return true;
    bool hit = false;
    double tMax = ray.tMax;
    m_bvh.traverse(ray, tMin, tMax, [&](std::uint32_t p, double&) {
        hit = m_objects[m_bounded[p]].shape->occluded(ray, tMin);
        return !hit;
    });
    return hit;
}

Rgb RenderScene::shadowTransmittance(const Ray& ray, double tMin, std::uint32_t* blocker) const {
    Rgb light{1, 1, 1};
    // Any hit for opaque surfaces; a transmitting first crossing lets the light through, filtered by
    // every crossing of that object along the segment (their order does not matter).
    auto pass = [&](const Object& o, Rgb& filtered) {
        if (o.opaque) return !o.shape->occluded(ray, tMin);  // any hit, no normal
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
            filtered = filtered * cm->transmittance();
        }
        return filtered.r > 0 || filtered.g > 0 || filtered.b > 0;
    };
    // A blocking object makes the answer 0 whatever else lies on the segment, so trying the cached
    // one first changes nothing but the time.
    if (blocker && *blocker < m_objects.size()) {
        Rgb unused{1, 1, 1};
        if (!pass(m_objects[*blocker], unused)) return {};
    }
    auto blockedBy = [&](std::uint32_t objectIndex) {
        if (pass(m_objects[objectIndex], light)) return false;
        if (blocker) *blocker = objectIndex;
        return true;
    };
    for (std::uint32_t i : m_unbounded)
        if (blockedBy(i)) return {};
    bool blocked = false;
    double tMax = ray.tMax;
    m_bvh.traverse(ray, tMin, tMax, [&](std::uint32_t p, double&) {
        blocked = blockedBy(m_bounded[p]);
        return !blocked;
    });
    return blocked ? Rgb{} : light;
}

namespace {

/// The camera's screen frame, computed once per render instead of once per ray.
struct CameraFrame {
    Point3 origin;
    Vector3 forward, right, up;
    double halfWidth = 0, halfHeight = 0, width = 1, height = 1;

    CameraFrame(const Camera& camera, int w, int h) : origin(camera.location), width(w), height(h) {
        forward = normalized(camera.lookAt - camera.location);
        // POV-Ray's convention: +x to the right, +y up, looking along +z (a left-handed screen frame);
        // the document scene's is right-handed (Camera::rightHanded: right = forward × up).
        right = camera.rightHanded ? normalized(cross(forward, camera.up)) : normalized(cross(camera.up, forward));
        up = camera.rightHanded ? cross(right, forward) : cross(forward, right);
        halfWidth = std::tan(0.5 * camera.angleDegrees * std::numbers::pi / 180);
        halfHeight = halfWidth * h / w;
    }
    Ray ray(double px, double py) const {
        const double sx = (2 * px / width - 1) * halfWidth;
        const double sy = (1 - 2 * py / height) * halfHeight;
        return {origin, normalized(forward + right * sx + up * sy)};
    }
};

}  // namespace

Ray primaryRay(const Camera& camera, int width, int height, double px, double py) {
    return CameraFrame(camera, width, height).ray(px, py);
}

namespace {

double epsilonAt(const Point3& p) { return 1e-7 * std::max({1.0, std::abs(p.x), std::abs(p.y), std::abs(p.z)}); }

Vector3 reflect(const Vector3& d, const Vector3& n) { return d - n * (2 * dot(d, n)); }

}  // namespace

RayCounts& RayCounts::operator+=(const RayCounts& o) {
    primary += o.primary;
    reflected += o.reflected;
    refracted += o.refracted;
    shadow += o.shadow;
    saved += o.saved;
    return *this;
}

namespace {

/// The colour seen along @p ray (already counted by the caller), @p weight its share of the pixel
/// (POV-Ray's ray weight, for adaptive depth control).
Rgb shade(const RenderScene& scene, const Ray& ray, int depth, double weight, RayCounts& counts) {
    const auto hit = scene.intersect(ray, 0);
    if (!hit) return scene.background;
    const Material& m = hit->material ? *hit->material : scene.defaultMaterial;
    const Point3 p = ray.at(hit->t);
    const double eps = epsilonAt(p);
    const Vector3 d = normalized(ray.direction);
    const Vector3 outward = hit->normal.toVector();
    const Vector3 n = dot(outward, d) > 0 ? -outward : outward;  // face the viewer (hit from inside)

    Rgb local = m.colour * scene.ambientLight * m.ambient;
    Rgb highlights;  // POV-Ray 3.7 does not scale phong and specular by the surface's opacity
    // Per thread and light: the object that last blocked the light (POV-Ray's shadow cache).
    thread_local const RenderScene* cacheScene = nullptr;
    thread_local std::vector<std::uint32_t> blockers;
    if (cacheScene != &scene || blockers.size() != scene.lights.size()) {
        cacheScene = &scene;
        blockers.assign(scene.lights.size(), std::numeric_limits<std::uint32_t>::max());
    }
    for (std::size_t li = 0; li < scene.lights.size(); ++li) {
        const PointLight& light = scene.lights[li];
        const Vector3 toLight = light.position - p;
        const double distance = length(toLight);
        const Vector3 l = toLight / distance;
        const double nl = dot(n, l);
        if (nl <= 0) continue;
        ++counts.shadow;
        Ray shadow{p, l, distance};
        const Rgb arriving = light.colour * scene.shadowTransmittance(shadow, eps, &blockers[li]);
        if (arriving.r <= 0 && arriving.g <= 0 && arriving.b <= 0) continue;
        local += m.colour * arriving * (m.diffuse * nl);
        if (m.phong > 0) {
            const double rv = dot(reflect(-l, n), -d);  // Phong: the light's mirror direction vs the eye
            if (rv > 0) highlights += arriving * (m.phong * std::pow(rv, m.phongSize));
        }
        if (m.specular > 0) {  // Blinn: the half-way vector of light and eye vs the normal
            const Vector3 h = l - d;
            const double hLength = length(h);
            const double nh = hLength > 0 ? dot(n, h) / hLength : 0;
            if (nh > 0) highlights += arriving * (m.specular * std::pow(nh, 1 / m.roughness));
        }
    }
    Rgb result = local * (1 - m.transmit) + highlights;
    if (depth >= scene.maxTraceLevel) return result;
    // A secondary ray of weight @p w, counted in @p kind; under POV-Ray's ADC bailout it is black.
    auto secondary = [&](const Ray& next, double w, std::uint64_t& kind) {
        if (w < scene.adcBailout) {
            ++counts.saved;
            return Rgb{};
        }
        ++kind;
        return shade(scene, next, depth + 1, w, counts);
    };
    bool totalInternalReflection = false;
    if (m.transmit > 0) {
        // Snell (course notes 1.1): η = η₁/η₂, entering when the ray opposes the outward normal.
        const bool entering = dot(outward, d) < 0;
        const double eta = entering ? 1 / m.ior : m.ior;
        const double cosI = -dot(n, d);
        const double k = 1 - eta * eta * (1 - cosI * cosI);
        const Rgb transmittance = m.transmittance();
        // POV-Ray weighs the transmitted ray by the filter colour's largest channel, TIR included.
        const double w = weight * std::max({std::abs(transmittance.r), std::abs(transmittance.g), std::abs(transmittance.b)});
        if (k < 0) {  // total internal reflection: POV-Ray adds the reflected ray unfiltered and no finish reflection
            totalInternalReflection = true;
            result += secondary({p + n * eps, reflect(d, n)}, w, counts.reflected);
        } else {
            const Vector3 t = d * eta + n * (eta * cosI - std::sqrt(k));
            result += secondary({p - n * eps, normalized(t)}, w, counts.refracted) * transmittance;
        }
    }
    if (m.reflection > 0 && !totalInternalReflection)
        result += secondary({p + n * eps, reflect(d, n)}, weight * m.reflection, counts.reflected) * m.reflection;
    return result;
}

}  // namespace

Rgb trace(const RenderScene& scene, const Ray& ray, int depth, RayCounts& counts) {
    ++counts.primary;
    return shade(scene, ray, depth, 1.0, counts);
}

Rgb trace(const RenderScene& scene, const Ray& ray, int depth, std::uint64_t& rays) {
    RayCounts counts;
    const Rgb c = trace(scene, ray, depth, counts);
    rays += counts.total();
    return c;
}

std::uint8_t linearToSrgb8(double v) {
    v = std::clamp(v, 0.0, 1.0);
    const double s = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
    return static_cast<std::uint8_t>(std::lround(s * 255));
}

geom::PngImage toSrgb8(const Image& image) {
    geom::PngImage out;
    out.width = image.width;
    out.height = image.height;
    out.channels = 3;
    out.pixels.reserve(image.pixels.size() * 3);
    for (const Rgb& p : image.pixels) out.pixels.insert(out.pixels.end(), {linearToSrgb8(p.r), linearToSrgb8(p.g), linearToSrgb8(p.b)});
    return out;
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

/// POV-Ray's colour distance for antialiasing: Σ |Δ| over the channels of the clamped colours.
double colourDistance(const Rgb& a, const Rgb& b) {
    auto c = [](double v) { return std::clamp(v, 0.0, 1.0); };
    return std::abs(c(a.r) - c(b.r)) + std::abs(c(a.g) - c(b.g)) + std::abs(c(a.b) - c(b.b));
}

/// Adaptive antialiasing: the corner samples on the tiles' edges (the rows y = 16k and the columns
/// x = 16k, and the image's last row and column), each traced by the first tile that needs it and
/// read by its neighbour, so every corner of the image is traced once (16×16 tiles that traced their
/// own 17×17 corners cast 13% more camera rays). A tile's inner corners are its own.
class EdgeCorners {
public:
    EdgeCorners(int width, int height, int tilesX, int tilesY)
        : m_width(width), m_height(height), m_rows(static_cast<std::size_t>(tilesY + 1) * static_cast<std::size_t>(width + 1)),
          m_columns(static_cast<std::size_t>(tilesX + 1) * static_cast<std::size_t>(height + 1)),
          m_slots(std::make_unique<Slot[]>(m_rows + m_columns)) {}

    /// The colour at corner (x, y), computed by @p trace unless a tile already did (or is doing) it;
    /// inner corners of a tile (not on an edge) are traced every time.
    template <class Trace>
    Rgb at(int x, int y, const Trace& trace) {
        Slot* slot = find(x, y);
        if (!slot) return trace();
        std::uint8_t state = slot->state.load(std::memory_order_acquire);
        if (state == kEmpty && slot->state.compare_exchange_strong(state, kTracing, std::memory_order_acq_rel)) {
            slot->colour = trace();
            slot->state.store(kReady, std::memory_order_release);
            return slot->colour;
        }
        // Another tile is tracing it (one ray's time): wait rather than cast it twice.
        while (slot->state.load(std::memory_order_acquire) != kReady) std::this_thread::yield();
        return slot->colour;
    }

private:
    static constexpr std::uint8_t kEmpty = 0, kTracing = 1, kReady = 2;
    struct Slot {
        std::atomic<std::uint8_t> state{kEmpty};
        Rgb colour;
    };
    Slot* find(int x, int y) {
        auto edge = [](int v, int last) { return v == last ? (last + kTile - 1) / kTile : (v % kTile == 0 ? v / kTile : -1); };
        if (const int row = edge(y, m_height); row >= 0)
            return &m_slots[static_cast<std::size_t>(row) * static_cast<std::size_t>(m_width + 1) + static_cast<std::size_t>(x)];
        if (const int column = edge(x, m_width); column >= 0)
            return &m_slots[m_rows + static_cast<std::size_t>(column) * static_cast<std::size_t>(m_height + 1) + static_cast<std::size_t>(y)];
        return nullptr;
    }
    int m_width, m_height;
    std::size_t m_rows, m_columns;
    std::unique_ptr<Slot[]> m_slots;
};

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
    std::mutex tileMutex;  // serialises options.onTile
    std::mutex countsMutex;
    RayCounts totalCounts;

    const CameraFrame frame(scene.camera, options.width, options.height);
    const bool adaptive = options.adaptive && n > 1;
    std::optional<EdgeCorners> edgeCorners;
    if (adaptive) edgeCorners.emplace(options.width, options.height, tilesX, tilesY);
    std::atomic<std::uint64_t> totalSupersampled{0};

    // Tiles [first, last), one chunk of geom::parallelFor (oneTBB) on one thread.
    auto renderTiles = [&](std::int64_t first, std::int64_t last) {
        RayCounts counts;
        std::uint64_t supersampled = 0;
        std::vector<Rgb> corners;  // adaptive: the (tile + 1)² corner samples of one tile
        // Stratified: one jittered sample in each of the N×N sub-squares.
        auto supersample = [&](int x, int y) {
            SplitMix rng{(static_cast<std::uint64_t>(y) << 32) ^ static_cast<std::uint64_t>(x)};
            Rgb sum;
            for (int sy = 0; sy < n; ++sy)
                for (int sx = 0; sx < n; ++sx) {
                    const double px = x + (sx + rng.next()) / n, py = y + (sy + rng.next()) / n;
                    sum += trace(scene, frame.ray(px, py), 1, counts);
                }
            ++supersampled;
            return sum * (1.0 / (n * n));
        };
        for (auto tile = static_cast<int>(first); tile < static_cast<int>(last); ++tile) {
            const int x0 = (tile % tilesX) * kTile, y0 = (tile / tilesX) * kTile;
            const int x1 = std::min(x0 + kTile, options.width), y1 = std::min(y0 + kTile, options.height);
            auto pixel = [&](int x, int y) -> Rgb& {
                return image.pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(options.width) + static_cast<std::size_t>(x)];
            };
            if (adaptive) {
                const int cw = x1 - x0 + 1;
                corners.resize(static_cast<std::size_t>(cw) * static_cast<std::size_t>(y1 - y0 + 1));
                for (int y = y0; y <= y1; ++y)
                    for (int x = x0; x <= x1; ++x)
                        corners[static_cast<std::size_t>((y - y0) * cw + (x - x0))] =
                            edgeCorners->at(x, y, [&] { return trace(scene, frame.ray(x, y), 1, counts); });
                for (int y = y0; y < y1; ++y)
                    for (int x = x0; x < x1; ++x) {
                        const Rgb* c0 = &corners[static_cast<std::size_t>((y - y0) * cw + (x - x0))];
                        const Rgb* c1 = c0 + cw;
                        const Rgb quad[4] = {c0[0], c0[1], c1[0], c1[1]};
                        double spread = 0;
                        for (int i = 0; i < 4; ++i)
                            for (int j = i + 1; j < 4; ++j) spread = std::max(spread, colourDistance(quad[i], quad[j]));
                        pixel(x, y) = spread > options.adaptiveThreshold ? supersample(x, y)
                                                                          : (quad[0] + quad[1] + quad[2] + quad[3]) * 0.25;
                    }
            } else {
                for (int y = y0; y < y1; ++y)
                    for (int x = x0; x < x1; ++x) {
                        if (n == 1) {
                            pixel(x, y) = trace(scene, frame.ray(x + 0.5, y + 0.5), 1, counts);
                        } else {
                            pixel(x, y) = supersample(x, y);
                        }
                    }
            }
            if (options.onTile) {
                const std::lock_guard lock(tileMutex);
                options.onTile(image, x0, y0, std::min(x0 + kTile, options.width), std::min(y0 + kTile, options.height));
            }
        }
        {
            const std::lock_guard lock(countsMutex);
            totalCounts += counts;
        }
        totalSupersampled.fetch_add(supersampled);
        return true;
    };

    // A tile a task; progress after each tile the calling thread finishes, cancel between tiles.
    geom::ParallelOptions parallel;
    parallel.threads = options.threads;
    parallel.progress = options.progress;
    const bool finished = geom::parallelFor(tiles, renderTiles, parallel);
    if (options.progress && finished) options.progress(1.0);
    stats.counts = totalCounts;
    stats.rays = totalCounts.total();
    stats.primaryRays = totalCounts.primary;
    stats.supersampledPixels = totalSupersampled.load();
    stats.cancelled = !finished;
    stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return image;
}

}  // namespace isolab::raytracer
