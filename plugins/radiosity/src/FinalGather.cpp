// The final-gather renderer of a radiosity solution (FinalGather.h).
#include "FinalGather.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <numbers>

#include "DocumentScene.h"
#include "FormFactors.h"
#include "Renderer.h"
#include "isolab/geom/Parallel.h"

namespace isolab::radiosity {

namespace {

constexpr int kTile = 32;

/// A per-pixel stream of uniform numbers (FormFactors.h's SplitMix64).
struct Random {
    std::uint64_t state;
    double next() { return detail::uniform01(state); }
};

struct Shader {
    const Model& model;
    const Visibility& visibility;
    const Solution& solution;
    std::vector<std::array<Rgb, 3>> corners;  ///< displayed radiosity per element corner
    std::vector<std::uint32_t> emitters;      ///< elements that emit
    int emitterSamples = 1;
    int gatherSide = 8;

    Rgb reflectedAt(const Visibility::Hit& hit) const {
        const auto& c = corners[hit.element];
        const Rgb b = c[0] * (1 - hit.u - hit.v) + c[1] * hit.u + c[2] * hit.v;
        return b - model.emission(hit.element);
    }

    Rgb shade(const geom::Ray& ray, Random& random, std::uint64_t& rays, bool& hitSomething) const {
        ++rays;
        const auto hit = visibility.intersect(ray, 0);
        if (!hit) return {};
        hitSomething = true;
        const Element& e = model.elements[hit->element];
        if (dot(e.normal, ray.direction) >= 0) return {};  // the back of a one-sided surface
        const Point3 x = ray.at(hit->t);
        const Vector3& n = e.normal;
        Rgb h = directIrradiance(model, visibility, x, n);
        rays += model.sources.size();
        for (std::uint32_t j : emitters) {
            if (j == hit->element) continue;
            const double f = pointToTriangleRayCast(x, n, model.triangle(j), emitterSamples, &visibility,
                                                    static_cast<std::uint64_t>(random.next() * 0x1.0p53));
            h += model.emission(j) * f;
            rays += static_cast<std::uint64_t>(emitterSamples);
        }
        // Cosine-weighted stratified hemisphere rays (Malley's method) for the indirect term.
        const Vector3 t = anyPerpendicular(n), s = cross(n, t);
        Rgb gathered;
        for (int a = 0; a < gatherSide; ++a)
            for (int b = 0; b < gatherSide; ++b) {
                const double u1 = (a + random.next()) / gatherSide, u2 = (b + random.next()) / gatherSide;
                const double r = std::sqrt(u1), phi = 2 * std::numbers::pi * u2;
                const Vector3 d = t * (r * std::cos(phi)) + s * (r * std::sin(phi)) + n * std::sqrt(std::max(0.0, 1 - u1));
                ++rays;
                const auto y = visibility.intersect({x, d}, 1e-6 + 1e-9 * visibility.sceneSize());
                if (!y || y->element == hit->element) continue;
                if (dot(model.elements[y->element].normal, d) >= 0) continue;  // its back: dark
                gathered += reflectedAt(*y);
            }
        h += gathered / static_cast<double>(gatherSide * gatherSide);
        return model.emission(hit->element) + model.reflectance(hit->element) * h;
    }
};

}  // namespace

Result<GatherImage> renderFinalGather(const Model& model, const Visibility& visibility, const Solution& solution,
                                      const plugin::RenderView& view, const GatherOptions& options) {
    using R = Result<GatherImage>;
    if (options.width < 1 || options.height < 1) return R::failure("the image needs at least one pixel");
    auto camera = raytracer::cameraForView(view, options.width, options.height);
    if (!camera) return R::failureFrom(camera);
    Shader shader{model, visibility, solution, cornerRadiosity(model, solution), {}, 1, 1};
    for (std::uint32_t e = 0; e < model.size(); ++e)
        if (model.emission(e).maxComponent() > 0) shader.emitters.push_back(e);
    shader.emitterSamples = std::max(1, 64 / std::max<int>(1, static_cast<int>(shader.emitters.size())));
    shader.gatherSide = std::max(1, static_cast<int>(std::lround(std::sqrt(std::max(1, options.gatherRays)))));

    GatherImage image;
    image.width = options.width;
    image.height = options.height;
    image.rgba.assign(static_cast<std::size_t>(options.width) * static_cast<std::size_t>(options.height) * 4, 0);
    const int tilesX = (options.width + kTile - 1) / kTile, tilesY = (options.height + kTile - 1) / kTile;
    const int aa = std::max(1, options.samplesPerAxis);
    std::atomic<std::uint64_t> rays{0};
    std::mutex tileMutex;
    const bool done = geom::parallelFor(static_cast<std::int64_t>(tilesX) * tilesY, [&](std::int64_t begin, std::int64_t end) {
        std::vector<std::uint8_t> tile;
        for (std::int64_t index = begin; index < end; ++index) {
            const int x0 = static_cast<int>(index % tilesX) * kTile, y0 = static_cast<int>(index / tilesX) * kTile;
            const int x1 = std::min(options.width, x0 + kTile), y1 = std::min(options.height, y0 + kTile);
            std::uint64_t tileRays = 0;
            tile.assign(static_cast<std::size_t>((x1 - x0) * (y1 - y0) * 4), 0);
            for (int y = y0; y < y1; ++y)
                for (int x = x0; x < x1; ++x) {
                    Random random{(static_cast<std::uint64_t>(y) << 32) ^ static_cast<std::uint64_t>(x) ^ 0x5bd1e995ull};
                    Rgb sum;
                    bool hitSomething = false;
                    for (int sy = 0; sy < aa; ++sy)
                        for (int sx = 0; sx < aa; ++sx) {
                            const double px = x + (aa == 1 ? 0.5 : (sx + random.next()) / aa);
                            const double py = y + (aa == 1 ? 0.5 : (sy + random.next()) / aa);
                            bool hit = false;
                            const Rgb l = shader.shade(raytracer::primaryRay(*camera, options.width, options.height, px, py), random, tileRays, hit);
                            sum += hit ? options.tone.apply(l) : options.background;
                            hitSomething = hitSomething || hit;
                        }
                    sum = sum / static_cast<double>(aa * aa);
                    const std::size_t o = (static_cast<std::size_t>(y) * static_cast<std::size_t>(options.width) + static_cast<std::size_t>(x)) * 4;
                    const std::size_t t = (static_cast<std::size_t>(y - y0) * static_cast<std::size_t>(x1 - x0) + static_cast<std::size_t>(x - x0)) * 4;
                    const std::uint8_t px[4] = {raytracer::linearToSrgb8(sum.r), raytracer::linearToSrgb8(sum.g), raytracer::linearToSrgb8(sum.b),
                                                static_cast<std::uint8_t>(hitSomething ? 255 : 0)};
                    std::copy(px, px + 4, image.rgba.begin() + static_cast<std::ptrdiff_t>(o));
                    std::copy(px, px + 4, tile.begin() + static_cast<std::ptrdiff_t>(t));
                }
            rays += tileRays;
            if (options.onTile) {
                std::lock_guard lock(tileMutex);
                options.onTile({x0, y0, x1 - x0, y1 - y0, tile.data()});
            }
        }
        return true;
    }, {.threads = options.threads, .grain = 1, .progress = options.progress});
    image.rays = rays.load();
    image.cancelled = !done;
    return image;
}

}  // namespace isolab::radiosity
