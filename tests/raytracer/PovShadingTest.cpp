// POV-Ray 3.7's shading rules that tests/povray found Isolab missing, checked here against the
// analytic value of single rays: highlights on transparent surfaces are not dimmed by transmit,
// specular is Blinn's (N·H)^(1/roughness), and total internal reflection adds the reflected ray
// unfiltered in place of the finish reflection.
#include <catch2/catch.hpp>

#include <cmath>

#include "Primitives.h"
#include "Renderer.h"

using namespace isolab::raytracer;
using isolab::geom::Transform;

namespace {

std::shared_ptr<Material> material(Rgb colour, double ambient, double diffuse) {
    auto m = std::make_shared<Material>();
    m->colour = colour;
    m->ambient = ambient;
    m->diffuse = diffuse;
    return m;
}

}  // namespace

TEST_CASE("pov shading: phong highlights on a transmitting surface are not scaled by transmit", "[raytracer][shading][pov]") {
    // A clear sphere (transmit 0.9, ior 1: rays go straight on) with only a phong term, the light at
    // the eye, a black background. Along the axis R·V = 1 at both surfaces: the front adds 0.7; the
    // back, lit through the front (× 0.9), adds 0.7 × 0.9, seen through the front (× 0.9).
    RenderScene scene;
    scene.lights.push_back({{0, 0, -10}, {1, 1, 1}});
    auto glass = material({1, 1, 1}, 0, 0);
    glass->transmit = 0.9;
    glass->phong = 0.7;
    scene.add(std::make_shared<Sphere>(1), glass);
    scene.prepare();
    std::uint64_t rays = 0;
    const Rgb c = trace(scene, Ray{{0, 0, -10}, {0, 0, 1}}, 1, rays);
    CHECK(c.r == Approx(0.7 + 0.9 * (0.7 * 0.9)).margin(1e-9));
    CHECK(c.g == Approx(c.r).margin(1e-12));
}

TEST_CASE("pov shading: specular is Blinn's (N·H)^(1/roughness) in the light's colour", "[raytracer][shading][pov]") {
    RenderScene scene;
    const Point3 lightAt{3, 4, -6};
    scene.lights.push_back({lightAt, {1, 0.5, 0.25}});
    auto m = material({0.2, 0.4, 0.6}, 0.1, 0.6);
    m->specular = 0.8;
    m->roughness = 0.1;
    scene.add(std::make_shared<Sphere>(1), m);
    scene.prepare();
    const Point3 eye{0, 0, -5};
    for (const Vector3 aim : {Vector3{0, 0, 1}, Vector3{0.1, 0.12, 1}, Vector3{0.15, 0.05, 1}}) {
        const Ray ray{eye, normalized(aim)};
        std::uint64_t rays = 0;
        const Rgb c = trace(scene, ray, 1, rays);
        // The analytic hit on the unit sphere and the half-way vector of light and eye.
        const Vector3 d = normalized(aim), o = eye.fromOrigin();
        const double b = dot(o, d), t = -b - std::sqrt(b * b - (dot(o, o) - 1));
        const Point3 p = ray.at(t);
        const Vector3 n = p.fromOrigin(), l = normalized(lightAt - p), h = normalized(l - d);
        const double nl = dot(n, l), highlight = 0.8 * std::pow(dot(n, h), 10);
        REQUIRE(nl > 0);
        CAPTURE(aim.x, aim.y);
        CHECK(c.r == Approx(0.2 * (0.1 + 0.6 * nl * 1) + highlight * 1).margin(1e-9));
        CHECK(c.g == Approx(0.4 * (0.1 + 0.6 * nl * 0.5) + highlight * 0.5).margin(1e-9));
        CHECK(c.b == Approx(0.6 * (0.1 + 0.6 * nl * 0.25) + highlight * 0.25).margin(1e-9));
    }
}

TEST_CASE("pov shading: total internal reflection adds the reflected ray unfiltered and skips the finish reflection", "[raytracer][shading][pov]") {
    // From inside a slab (ior 1.5) at 60°: sin 60° > 1/1.5, so the top face reflects the ray down to a
    // green marker. POV-Ray: colour = local × (1 − transmit) + the reflected ray, with neither the
    // transmittance (0.5) nor the finish reflection (0.3) applied.
    RenderScene scene;
    auto glass = material({1, 1, 1}, 0, 0);
    glass->transmit = 0.5;
    glass->reflection = 0.3;
    glass->ior = 1.5;
    scene.add(std::make_shared<Box>(Point3{-50, -50, 0}, Point3{50, 50, 1}), glass);
    const double angle = 1.0471975511965976;
    scene.add(std::make_shared<Transformed>(std::make_shared<Sphere>(0.05), Transform::translate({2 * 0.5 * std::tan(angle), 0, 0.5})),
              material({0, 1, 0}, 1, 0));
    scene.prepare();
    std::uint64_t rays = 0;
    const Rgb c = trace(scene, Ray{{0, 0, 0.5}, {std::sin(angle), 0, std::cos(angle)}}, 1, rays);
    CHECK(c.g == Approx(1.0).margin(1e-12));
    CHECK(c.r == Approx(0.0).margin(1e-12));
}
