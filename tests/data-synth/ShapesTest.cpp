// data-synth: analytic measures of the shapes.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "isolab/synth/Shapes.h"

using namespace isolab;
using namespace isolab::synth;
using geom::kPi;

TEST_CASE("ellipsoidAreaMm2: the sphere special case is exact", "[synth][shapes]") {
    const double r = GENERATE(0.5, 1.0, 17.3, 250.0);
    CHECK(std::abs(ellipsoidAreaMm2(r, r, r) / (4 * kPi * r * r) - 1) < 1e-6);
    CHECK(std::abs(ellipsoidAreaMm2(r, r, r) / (4 * kPi * r * r) - 1) < 1e-12);
}

TEST_CASE("ellipsoidAreaMm2: agrees with closed forms", "[synth][shapes]") {
    // Spheroids: prolate 2πa²(1 + c·asin(e)/(a·e)), oblate 2πa²(1 + (1−e²)/e · atanh(e)).
    {
        const double a = 10, c = 50, e = std::sqrt(1 - a * a / (c * c));
        const double prolate = 2 * kPi * a * a * (1 + c / (a * e) * std::asin(e));
        CHECK(ellipsoidAreaMm2(a, a, c) == Approx(prolate).epsilon(1e-10));
    }
    {
        const double a = 40, c = 7, e = std::sqrt(1 - c * c / (a * a));
        const double oblate = 2 * kPi * a * a * (1 + (1 - e * e) / e * std::atanh(e));
        CHECK(ellipsoidAreaMm2(a, a, c) == Approx(oblate).epsilon(1e-10));
    }
    // Triaxial: Legendre's elliptic-integral form, any order of the axes.
    CHECK(ellipsoidAreaMm2(30, 20, 10) == Approx(ellipsoidAreaLegendreMm2(30, 20, 10)).epsilon(1e-10));
    CHECK(ellipsoidAreaMm2(10, 30, 20) == Approx(ellipsoidAreaLegendreMm2(30, 20, 10)).epsilon(1e-10));
    CHECK(ellipsoidAreaMm2(1, 3, 100) == Approx(ellipsoidAreaLegendreMm2(1, 3, 100)).epsilon(1e-9));
    // Knud Thomsen's approximation is within about 1.1 %: a sanity bound, not the reference.
    const double p = 1.6075, a = 30, b = 20, c = 10;
    const double thomsen = 4 * kPi * std::pow((std::pow(a * b, p) + std::pow(a * c, p) + std::pow(b * c, p)) / 3, 1 / p);
    CHECK(ellipsoidAreaMm2(a, b, c) == Approx(thomsen).epsilon(0.012));
}

TEST_CASE("torus and elliptic cylinder: closed forms", "[synth][shapes]") {
    CHECK(torusVolumeMm3(30, 10) == Approx(2 * kPi * kPi * 30 * 100));
    CHECK(torusAreaMm2(30, 10) == Approx(4 * kPi * kPi * 30 * 10));
    const Shape t = Shape::torus({1, 2, 3}, 30, 10);
    CHECK(t.volumeMm3() == Approx(torusVolumeMm3(30, 10)));
    CHECK(t.areaMm2() == Approx(torusAreaMm2(30, 10)));
    CHECK(ellipsePerimeterMm(5, 5) == Approx(2 * kPi * 5));
    CHECK(ellipsePerimeterMm(3, 0) == Approx(12));
    const Shape c = Shape::ellipticCylinder({}, 7, 7, 10);
    CHECK(c.volumeMm3() == Approx(kPi * 49 * 20));
    CHECK(c.areaMm2() == Approx(2 * kPi * 7 * 20 + 2 * kPi * 49));
}

TEST_CASE("capped torus: a full arc is a torus plus one ball", "[synth][shapes]") {
    // Half-angle π: the arc closes; its measures are the torus plus two half-balls.
    const Shape arc = Shape::cappedTorus({}, 30, 5, kPi * 0.5);
    CHECK(arc.volumeMm3() == Approx(0.25 * torusVolumeMm3(30, 5) * 2 + 4.0 / 3.0 * kPi * 125));
    // Monte Carlo volume and centroid of a quarter arc, against the closed forms.
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> ux(-36, 36), uy(-36, 36), uz(-6, 6);
    const Shape quarter = Shape::cappedTorus({}, 30, 5, kPi / 4);
    int64_t inside = 0, total = 400000;
    double ySum = 0;
    for (int64_t n = 0; n < total; ++n) {
        const geom::Vec3d p{ux(rng), uy(rng), uz(rng)};
        if (quarter.signedDistanceMm(p) < 0) {
            ++inside;
            ySum += p.y;
        }
    }
    const double mc = 72.0 * 72.0 * 12.0 * double(inside) / double(total);
    CHECK(mc == Approx(quarter.volumeMm3()).epsilon(0.02));
    CHECK(ySum / double(inside) == Approx(quarter.centroidMm().y).epsilon(0.01));
}

TEST_CASE("signed distances: zero on the surface, negative inside, exact where promised", "[synth][shapes]") {
    const Shape s = Shape::sphere({1, 2, 3}, 4);
    CHECK(s.signedDistanceMm({1, 2, 9}) == Approx(2));
    CHECK(s.signedDistanceMm({1, 2, 3}) == Approx(-4));
    const Shape e = Shape::ellipsoid({0, 0, 0}, {10, 5, 3}, rotationAboutZ(0.3));
    const geom::Vec3d onSurface = rotationAboutZ(0.3) * geom::Vec3d{10 * std::cos(0.7) * std::sin(1.1), 5 * std::sin(0.7) * std::sin(1.1), 3 * std::cos(1.1)};
    CHECK(std::abs(e.signedDistanceMm(onSurface)) < 1e-12);
    CHECK(e.signedDistanceMm({0, 0, 0}) < 0);
    CHECK(e.signedDistanceMm({0, 0, 3.5}) == Approx(0.5).epsilon(1e-9));  // exact along the axes
    const Shape t = Shape::torus({}, 20, 5);
    CHECK(t.signedDistanceMm({20, 0, 7}) == Approx(2));
    CHECK(t.signedDistanceMm({0, 0, 0}) == Approx(15));
    const Shape c = Shape::ellipticCylinder({}, 8, 4, 10);
    CHECK(c.signedDistanceMm({0, 0, 12}) == Approx(2));
    CHECK(c.signedDistanceMm({8, 0, 0}) == Approx(0).margin(1e-12));
    CHECK(c.signedDistanceMm({0, 0, 0}) == Approx(-4));
}

TEST_CASE("boundsMm: contains the solid", "[synth][shapes]") {
    const Shape shapes[] = {Shape::ellipsoid({1, 2, 3}, {10, 5, 3}, rotationAboutZ(0.7)), Shape::torus({0, 0, 5}, 20, 5),
                            Shape::cappedTorus({}, 30, 4, 1.0, rotationAboutZ(1.2)), Shape::ellipticCylinder({}, 8, 3, 6, rotationAboutZ(0.4))};
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-45, 45);
    for (const Shape& s : shapes) {
        geom::Vec3d lo, hi;
        s.boundsMm(lo, hi);
        for (int n = 0; n < 20000; ++n) {
            const geom::Vec3d p{u(rng), u(rng), u(rng)};
            if (s.signedDistanceMm(p) >= 0) continue;
            CHECK((p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z && p.z <= hi.z));
        }
    }
}
