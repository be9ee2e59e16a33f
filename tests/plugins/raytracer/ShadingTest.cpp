// Whitted shading (course notes 1.1): Lambert's law on a diffuse sphere, Snell's law through a slab,
// total internal reflection, and sRGB output.
#include <catch2/catch.hpp>

#include <cmath>

#include "Primitives.h"
#include "Renderer.h"

using namespace isolab::raytracer;
using isolab::geom::Transform;

namespace {

std::shared_ptr<Material> matte(Rgb c, double ambient, double diffuse) {
    auto m = std::make_shared<Material>();
    m->colour = c;
    m->ambient = ambient;
    m->diffuse = diffuse;
    return m;
}

std::shared_ptr<Material> glass(double ior) {
    auto m = matte({1, 1, 1}, 0, 0);
    m->transmit = 1;
    m->ior = ior;
    return m;
}

}  // namespace

TEST_CASE("shading: a diffuse sphere's pixels follow Lambert's law", "[raytracer][shading]") {
    RenderScene scene;
    scene.camera = {{0, 0, -6}, {0, 0, 0}, {0, 1, 0}, 40};
    scene.lights.push_back({{10, 10, -10}, {1, 1, 1}});
    scene.add(std::make_shared<Sphere>(1), matte({0.8, 0.8, 0.8}, 0.1, 0.7));
    scene.prepare();
    const Sphere truth(1);
    int checked = 0;
    for (int y = 2; y < 32; y += 3)
        for (int x = 2; x < 32; x += 3) {
            const Ray r = primaryRay(scene.camera, 32, 32, x + 0.5, y + 0.5);
            std::uint64_t rays = 0;
            const Rgb c = trace(scene, r, 1, rays);
            std::vector<Crossing> h;
            truth.intersectAll(r, 0, h);
            if (h.empty()) {
                CHECK(c.r == 0);
                continue;
            }
            const Point3 p = r.at(h[0].t);
            const Vector3 n = p.fromOrigin();
            const double cosine = std::max(0.0, dot(n, normalized(scene.lights[0].position - p)));
            CHECK(c.r == Approx(0.8 * (0.1 + 0.7 * cosine)).margin(1e-9));
            ++checked;
        }
    CHECK(checked > 10);
}

TEST_CASE("shading: a ray through a glass slab is displaced as Snell's law predicts", "[raytracer][shading][refraction]") {
    const double theta = 30 * 3.14159265358979 / 180, ior = 1.5;
    const double thetaT = std::asin(std::sin(theta) / ior);
    // Slab 0 <= z <= 1; the ray leaves parallel to itself, shifted in x by tan θ − tan θt per unit thickness.
    const double xAtZ3 = 2 * std::tan(theta) + std::tan(thetaT) + 2 * std::tan(theta);
    for (const bool onShiftedPath : {true, false}) {
        RenderScene scene;
        scene.add(std::make_shared<Box>(Point3{-50, -50, 0}, Point3{50, 50, 1}), glass(ior));
        const double markerX = onShiftedPath ? xAtZ3 : 5 * std::tan(theta);
        scene.add(std::make_shared<Transformed>(std::make_shared<Sphere>(0.05), Transform::translate({markerX, 0, 3})),
                  matte({1, 0, 0}, 1, 0));
        scene.prepare();
        std::uint64_t rays = 0;
        const Rgb c = trace(scene, Ray{{0, 0, -2}, {std::sin(theta), 0, std::cos(theta)}}, 1, rays);
        CAPTURE(onShiftedPath);
        CHECK(c.r == Approx(onShiftedPath ? 1.0 : 0.0).margin(1e-12));
    }
}

TEST_CASE("shading: total internal reflection inside glass sends the ray back in", "[raytracer][shading][refraction]") {
    // From inside the slab at 60° incidence: sin 60° > 1/1.5, so the top face reflects the ray down.
    for (const double ior : {1.5, 1.0}) {
        RenderScene scene;
        scene.add(std::make_shared<Box>(Point3{-50, -50, 0}, Point3{50, 50, 1}), glass(ior));
        scene.add(std::make_shared<Transformed>(std::make_shared<Sphere>(0.05), Transform::translate({2 * 0.5 * std::tan(1.0471975511965976), 0, 0.5})),
                  matte({0, 1, 0}, 1, 0));
        scene.prepare();
        std::uint64_t rays = 0;
        const Rgb c = trace(scene, Ray{{0, 0, 0.5}, {std::sin(1.0471975511965976), 0, std::cos(1.0471975511965976)}}, 1, rays);
        CAPTURE(ior);
        CHECK(c.g == Approx(ior > 1.2 ? 1.0 : 0.0).margin(1e-12));  // ior 1: no TIR, the ray escapes
    }
}

TEST_CASE("shading: shadow rays, the depth limit and linear to sRGB", "[raytracer][shading]") {
    RenderScene scene;
    scene.lights.push_back({{0, 10, 0}, {1, 1, 1}});
    scene.add(std::make_shared<Plane>(Vector3{0, 1, 0}, 0), matte({1, 1, 1}, 0, 1));
    scene.add(std::make_shared<Transformed>(std::make_shared<Sphere>(1), Transform::translate({0, 5, 0})), matte({1, 1, 1}, 0, 1));
    scene.prepare();
    std::uint64_t rays = 0;
    CHECK(trace(scene, Ray{{0, 1, -3}, normalized(Vector3{0, -1, 3})}, 1, rays).r == 0);  // under the sphere: shadowed
    CHECK(trace(scene, Ray{{4, 1, -3}, normalized(Vector3{0, -1, 3})}, 1, rays).r > 0.5);
    CHECK(linearToSrgb8(0) == 0);
    CHECK(linearToSrgb8(1) == 255);
    CHECK(linearToSrgb8(0.5) == 188);
    CHECK(linearToSrgb8(2) == 255);
}

TEST_CASE("shading: shadow rays pass through transmitting objects, attenuated at each crossing", "[raytracer][shading][shadow]") {
    // A floor point lit from straight above through a slab: the shadow ray crosses the slab's two
    // faces, each passing colour × filter + (transmit − filter) of the light (POV-Ray's model).
    auto slabMaterial = [](Rgb colour, double filter, double transmit) {
        auto m = matte(colour, 0, 0.5);
        m->transmit = filter + transmit;
        m->filter = filter;
        return m;
    };
    const Ray eye{{0, 1, -1}, normalized(Vector3{0, -1, 1})};  // meets the floor at the origin, N·L = 1
    auto litFloor = [&](std::shared_ptr<Material> slab) {
        RenderScene scene;
        scene.lights.push_back({{0, 10, 0}, {1, 1, 1}});
        scene.add(std::make_shared<Plane>(Vector3{0, 1, 0}, 0), matte({1, 1, 1}, 0, 0.8));
        scene.add(std::make_shared<Box>(Point3{-5, 4, -5}, Point3{5, 5, 5}), std::move(slab));
        scene.prepare();
        std::uint64_t rays = 0;
        return trace(scene, eye, 1, rays);
    };
    struct Case {
        const char* name;
        Rgb colour;
        double filter, transmit;
        Rgb expected;  // the floor's diffuse 0.8 times the light passed at both faces
    };
    const Case cases[] = {
        {"transmit 0.5: a quarter of the light arrives", {0.2, 0.4, 0.6}, 0, 0.5, {0.8 * 0.5 * 0.5, 0.8 * 0.5 * 0.5, 0.8 * 0.5 * 0.5}},
        {"filter 0.5: the light is tinted by the slab's colour", {1, 0.5, 0}, 0.5, 0, {0.8 * 0.5 * 0.5, 0.8 * 0.25 * 0.25, 0.0}},
        {"filter 0.25 + transmit 0.25", {1, 0.5, 0}, 0.25, 0.25, {0.8 * 0.5 * 0.5, 0.8 * 0.375 * 0.375, 0.8 * 0.25 * 0.25}},
    };
    for (const Case& k : cases) {
        DYNAMIC_SECTION(k.name) {
            const Rgb c = litFloor(slabMaterial(k.colour, k.filter, k.transmit));
            CHECK(c.r == Approx(k.expected.r).margin(1e-12));
            CHECK(c.g == Approx(k.expected.g).margin(1e-12));
            CHECK(c.b == Approx(k.expected.b).margin(1e-12));
        }
    }
    SECTION("an opaque slab blocks the light") {
        CHECK(litFloor(slabMaterial({1, 1, 1}, 0, 0)).r == 0);
    }
}

// POV-Ray 3.7's shading rules that tests/plugins/raytracer/povray found Isolab missing, checked here against the
// analytic value of single rays: highlights on transparent surfaces are not dimmed by transmit,
// specular is Blinn's (N·H)^(1/roughness), and total internal reflection adds the reflected ray
// unfiltered in place of the finish reflection.

TEST_CASE("pov shading: phong highlights on a transmitting surface are not scaled by transmit", "[raytracer][shading][pov]") {
    // A clear sphere (transmit 0.9, ior 1: rays go straight on) with only a phong term, the light at
    // the eye, a black background. Along the axis R·V = 1 at both surfaces: the front adds 0.7; the
    // back, lit through the front (× 0.9), adds 0.7 × 0.9, seen through the front (× 0.9).
    RenderScene scene;
    scene.lights.push_back({{0, 0, -10}, {1, 1, 1}});
    auto glass = matte({1, 1, 1}, 0, 0);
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
    auto m = matte({0.2, 0.4, 0.6}, 0.1, 0.6);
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
    auto glass = matte({1, 1, 1}, 0, 0);
    glass->transmit = 0.5;
    glass->reflection = 0.3;
    glass->ior = 1.5;
    scene.add(std::make_shared<Box>(Point3{-50, -50, 0}, Point3{50, 50, 1}), glass);
    const double angle = 1.0471975511965976;
    scene.add(std::make_shared<Transformed>(std::make_shared<Sphere>(0.05), Transform::translate({2 * 0.5 * std::tan(angle), 0, 0.5})),
              matte({0, 1, 0}, 1, 0));
    scene.prepare();
    std::uint64_t rays = 0;
    const Rgb c = trace(scene, Ray{{0, 0, 0.5}, {std::sin(angle), 0, std::cos(angle)}}, 1, rays);
    CHECK(c.g == Approx(1.0).margin(1e-12));
    CHECK(c.r == Approx(0.0).margin(1e-12));
}

TEST_CASE("pov shading: rays are counted by kind, and adaptive depth control stops rays of weight under adc_bailout", "[raytracer][shading][pov]") {
    // Two facing mirrors (reflection ρ) with a lit floor-less gap: a ray between them bounces until
    // the depth limit, its weight ρ^k after k bounces. With ρ = 0.5 and bailout 1/255, POV-Ray traces
    // bounces while 0.5^k >= 1/255, i.e. k <= 7, and the 8th is saved.
    auto mirrorScene = [](double bailout) {
        RenderScene scene;
        scene.maxTraceLevel = 20;
        scene.adcBailout = bailout;
        scene.lights.push_back({{0, 0, 0}, {1, 1, 1}});
        auto mirror = matte({1, 1, 1}, 0.1, 0.5);
        mirror->reflection = 0.5;
        scene.add(std::make_shared<Box>(Point3{-10, -10, -2}, Point3{10, 10, -1}), mirror);
        scene.add(std::make_shared<Box>(Point3{-10, -10, 1}, Point3{10, 10, 2}), mirror);
        scene.prepare();
        return scene;
    };
    const Ray ray{{0, 0, 0}, {0, 0, 1}};
    RayCounts full, bailed;
    const Rgb all = trace(mirrorScene(0), ray, 1, full);
    const Rgb cut = trace(mirrorScene(1.0 / 255), ray, 1, bailed);
    CHECK(full.primary == 1);
    CHECK(full.reflected == 19);  // depth 1 (the camera ray) to the limit 20
    CHECK(full.refracted == 0);
    CHECK(full.shadow == 20);     // every hit faces the light at the origin
    CHECK(full.saved == 0);
    CHECK(bailed.reflected == 7);
    CHECK(bailed.shadow == 8);
    CHECK(bailed.saved == 1);
    std::uint64_t rays = 0;
    (void)trace(mirrorScene(0), ray, 1, rays);
    CHECK(rays == full.total());
    // What the cut-off ray would add is its weight 0.5^8 times its radiance: each hit's own light
    // (ambient 0.1 + diffuse 0.5 · N·L 1) plus half the next one's, at most 0.6 / (1 − 0.5).
    CHECK(all.r - cut.r > 0);
    CHECK(all.r - cut.r <= std::pow(0.5, 8) * 1.2 + 1e-12);
}
